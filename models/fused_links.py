"""Welded links of a URDF fused into one body, in the description's text.

Drake 1.51 gives every link its own mobilized body, welded or not, and its
multibody algorithms cost in proportion to them: JVRC-1's 32 arm, neck,
waist and finger joints welded at the posture still leave 43 welded bodies,
which make its plant 1.5 times the built-in humanoid's per simulated second.
So before parsing, each link reached through a weld (a ``fixed`` joint, or,
with ``other_joints: weld``, a joint that is not a leg joint, at its posture
angle) is fused into its parent link: the parent takes the child's inertia
(``combine_inertials``), its visuals and its child joints, each re-posed by
the weld's transform, and the weld and the child link go. The dynamics are
the same rigid bodies, fewer of them.

A link stays a body of its own when it, or its parent, is named in the
robot file (floating base, trunk, IMU, sole and F/T sensor frames), so that
every body zmpwalk names keeps its own inertia (the trunk CoM error and the
payload are about the trunk link alone) and its frames. The built-in
humanoid's welds are all of that kind, so it is unchanged.

SDFormat descriptions are parsed unfused.
"""

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from zmpwalk.models.robot_file import SIDES, RobotFile

MOVABLE = ("revolute", "continuous", "prismatic")


def _floats(text, default):
    return np.array([float(v) for v in (text or default).split()])


def _origin(element) -> RigidTransform:
    """X_PC of an element's ``<origin xyz rpy>`` (identity if none)."""
    origin = element.find("origin")
    if origin is None:
        return RigidTransform()
    rpy = _floats(origin.get("rpy"), "0 0 0")
    return RigidTransform(RollPitchYaw(rpy), _floats(origin.get("xyz"), "0 0 0"))


def _set_origin(element, X: RigidTransform):
    origin = element.find("origin")
    if origin is None:
        origin = element.makeelement("origin", {})
        element.insert(0, origin)
    origin.set("xyz", " ".join(repr(float(v)) for v in X.translation()))
    rpy = RollPitchYaw(X.rotation()).vector()
    origin.set("rpy", " ".join(repr(float(v)) for v in rpy))


def _weld_transform(joint, q) -> RigidTransform:
    """X_PC of ``joint`` held at ``q`` (rad or m): its origin, then the
    motion about (along) its axis."""
    element = joint.find("axis")
    axis = _floats(None if element is None else element.get("xyz"), "1 0 0")
    axis = axis / np.linalg.norm(axis)
    if joint.get("type") == "prismatic":
        motion = RigidTransform(q * axis)
    else:
        motion = RigidTransform(RotationMatrix(AngleAxis(q, axis)))
    return _origin(joint) @ motion


def _inertial_parts(link):
    """(mass kg, p_LCm (3,), I_Cm_L (3, 3) about the CoM in the link frame)
    of a link's ``<inertial>``, or None for a massless link."""
    inertial = link.find("inertial")
    if inertial is None or inertial.find("mass") is None:
        return None
    mass = float(inertial.find("mass").get("value"))
    X_LI = _origin(inertial)
    e = inertial.find("inertia")
    get = (lambda k: float(e.get(k, 0.0))) if e is not None else (lambda k: 0.0)
    I_I = np.array(
        [
            [get("ixx"), get("ixy"), get("ixz")],
            [get("ixy"), get("iyy"), get("iyz")],
            [get("ixz"), get("iyz"), get("izz")],
        ]
    )
    R = X_LI.rotation().matrix()
    return mass, X_LI.translation(), R @ I_I @ R.T


def combine_inertials(parts):
    """(mass, p_Cm, I_Cm) of rigid parts given as (mass, p_Cm_i, I_Cm_i) in
    one frame: the masses add, the CoM is their weighted mean and each
    part's central inertia moves to it by the parallel-axis theorem,
    I_i + m_i (|d|^2 E - d d^T) with d the part's CoM from the composite's."""
    mass = sum(m for m, _, _ in parts)
    p = sum(m * c for m, c, _ in parts) / mass
    inertia = np.zeros((3, 3))
    for m, c, I_c in parts:
        d = c - p
        inertia += I_c + m * (d @ d * np.eye(3) - np.outer(d, d))
    return mass, p, inertia


def _set_inertial(link, mass, p, inertia):
    old = link.find("inertial")
    if old is not None:
        link.remove(old)
    inertial = link.makeelement("inertial", {})
    link.insert(0, inertial)
    _set_origin(inertial, RigidTransform(p))
    inertial.append(inertial.makeelement("mass", {"value": repr(float(mass))}))
    keys = (("ixx", 0, 0), ("ixy", 0, 1), ("ixz", 0, 2), ("iyy", 1, 1))
    keys += (("iyz", 1, 2), ("izz", 2, 2))
    values = {k: repr(float(inertia[i, j])) for k, i, j in keys}
    inertial.append(inertial.makeelement("inertia", values))


def _named_links(robot: RobotFile) -> set:
    names = {robot.floating_base, robot.trunk, robot.imu_frame}
    for side in SIDES:
        leg = robot.leg(side)
        names |= {leg.sole_frame, leg.ft_sensor_frame}
    return names - {""}


def _fuse(root, links, joint, X_PC):
    """Fuses the child link of ``joint`` (welded at X_PC) into its parent."""
    parent = links[joint.find("parent").get("link")]
    child = links.pop(joint.find("child").get("link"))
    parts = [_inertial_parts(parent), _inertial_parts(child)]
    if parts[1] is not None:
        m, p, inertia = parts[1]
        R = X_PC.rotation().matrix()
        parts[1] = (m, X_PC @ p, R @ inertia @ R.T)
        parts = [part for part in parts if part is not None]
        _set_inertial(parent, *combine_inertials(parts))
    for visual in child.findall("visual"):
        _set_origin(visual, X_PC @ _origin(visual))
        if visual.get("name"):
            visual.set("name", f"{child.get('name')}_{visual.get('name')}")
        parent.append(visual)
    for other in root.findall("joint"):
        if other.find("parent").get("link") == child.get("name"):
            other.find("parent").set("link", parent.get("name"))
            _set_origin(other, X_PC @ _origin(other))
    root.remove(joint)
    root.remove(child)


def fuse_welded_links(root, robot: RobotFile) -> list:
    """Fuses, in the URDF element tree ``root``, every link reached through
    a weld into its parent (module docstring). Returns the names of the
    fused joints that had degrees of freedom (welded at their posture)."""
    legs = {name for side in SIDES for name in robot.leg(side).joint_names()}
    weld_others = robot.other_joints == "weld"
    named = _named_links(robot)
    links = {link.get("name"): link for link in root.findall("link")}
    fused = []
    for joint in list(root.findall("joint")):
        kind, name = joint.get("type"), joint.get("name")
        movable = kind in MOVABLE and weld_others and name not in legs
        if kind != "fixed" and not movable:
            continue
        ends = (joint.find("parent").get("link"), joint.find("child").get("link"))
        if named & set(ends) or not all(e in links for e in ends):
            continue
        q = float(robot.posture.joints.get(name, 0.0)) if movable else 0.0
        _fuse(root, links, joint, _weld_transform(joint, q))
        if movable:
            fused.append(name)
    for transmission in list(root.findall("transmission")):
        joints = {j.get("name") for j in transmission.iter("joint")}
        if joints & set(fused):
            root.remove(transmission)
    return fused
