"""The ZMP and the ground normal forces from the plant's contact results: the
ground truth the F/T estimate (systems/sensors/ft_zmp.py) is checked
against. ``ContactZmp`` computes it in a diagram; the walks compute it after
the run from logged forces (``ZmpFromBaseContactWrench`` below).

The ground reaction on the robot is summed over its contacts with the world:
its normal force F_z and its moment N about O = (0, 0, z_ground). On the flat
ground z = z_ground the ZMP is the point where N has no horizontal part:

    zmp_x = -N_y / F_z,    zmp_y = N_x / F_z.

A point pair's ``contact_force()`` is the force on its body B, flipped when B
is the world. A hydroelastic contact's ``F_Ac_W()`` is the spatial force on
the body of geometry M at the surface centroid, flipped when M belongs to the
world; which side is the robot is read from the geometry ids, not from the
sign of the force.

``ZmpFromBaseContactWrench`` gets the same ZMP with no Python in the
simulation, from the log of the plant's generalized contact forces. For a
robot on a floating base B (a QuaternionFloatingJoint, velocities
[w_WB_W; v_WBo_W]) the six of the base are the wrench of all its contacts
[tau_Bo_W; f_W], moment about Bo, whatever contact model made them; the
moment about O is N = tau_Bo + (p_WBo - p_WO) x f. A discrete plant's
sampled output ports hold the forces of its last step, taken at the
configuration that step started from, where the base was at p_WBo - h v_WBo
(its update is q_n = q_(n-1) + h v_n, exact for the base's translation):
with that point the moment matches the contact results' to 1e-14 N m.
``ZmpFromPlanarBaseContactForces`` does the same for planar10's base, a
``PlanarJoint`` in the world x-z plane whose three generalized forces are
[f_x, f_z; the moment about -y], at the trunk's origin.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

from zmpwalk.models.contact import GROUND_HEIGHT
from zmpwalk.systems.sensors.cached_outputs import DeclareCachedVectorOutputs

# N: ContactZmp's zmp is valid when the total ground normal force exceeds
# this; below, the robot is taken as off the ground and N / F_z as undefined.
# About 1 % of either robot's weight (planar10 377 N, the humanoid 569 N): it
# rejects a graze, never a foot that carries the robot. Which feet count in a
# support polygon is another question, answered by LOADED_FOOT_FORCE.
CONTACT_ZMP_MIN_FORCE = 5.0


class _ContactZmp:
    """ContactZmp's cache: what its output ports copy out."""

    def __init__(self, num_feet):
        self.zmp = np.zeros(2)  # m, [x, y] in world
        self.valid = np.zeros(1)  # [1.0] or [0.0]
        self.normal_force = np.zeros(1)  # N, total F_z on the robot
        self.foot_normal_forces = np.zeros(num_feet)  # N, F_z on each foot


class ContactZmp(LeafSystem):
    """The ZMP, the total normal force and the per-foot normal forces of the
    robot's contacts with the world (flat ground; module docstring).

    Stateless (direct feedthrough): it computes from the contact results when
    a consumer evaluates it. When the total normal force is not above
    ``min_force``, zmp_valid is 0 and zmp is [0, 0] (never NaN).

    .. pydrake_system::

        name: ContactZmp
        input_ports:
        - contact_results
        output_ports:
        - zmp
        - zmp_valid
        - normal_force
        - foot_normal_forces

    zmp: [x, y] in world, m. zmp_valid: [1.0] or [0.0]. normal_force: [F_z],
    the total ground normal force on the robot, N. foot_normal_forces: the
    ground normal force on each of ``feet``, in their order, N.

    Args:
        plant: the finalized MultibodyPlant (read in the constructor only).
        feet: the robot's foot (or sole) bodies that carry its contact
            geometry.
        min_force: N, total normal force above which zmp is valid.
        ground_height: m, z of the flat ground in world.
    """

    def __init__(
        self,
        plant,
        feet,
        min_force=CONTACT_ZMP_MIN_FORCE,
        ground_height=GROUND_HEIGHT,
    ):
        super().__init__()
        self._world = plant.world_body().index()
        self._ground_geometries = set(
            plant.GetCollisionGeometriesForBody(plant.world_body())
        )
        self._foot_slot = {int(foot.index()): i for i, foot in enumerate(feet)}
        self._geometry_slot = {
            geometry: i
            for i, foot in enumerate(feet)
            for geometry in plant.GetCollisionGeometriesForBody(foot)
        }
        self._min_force = float(min_force)
        self._z_ground = float(ground_height)
        self._contact_results_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults())
        )
        num_feet = len(feet)
        (
            self._zmp_port,
            self._valid_port,
            self._force_port,
            self._foot_forces_port,
        ) = DeclareCachedVectorOutputs(
            self,
            "contact_zmp",
            lambda: _ContactZmp(num_feet),
            self._calc,
            [
                ("zmp", 2, lambda r: r.zmp),
                ("zmp_valid", 1, lambda r: r.valid),
                ("normal_force", 1, lambda r: r.normal_force),
                ("foot_normal_forces", num_feet, lambda r: r.foot_normal_forces),
            ],
        )

    def get_contact_results_input_port(self):
        return self._contact_results_port

    def get_zmp_output_port(self):
        return self._zmp_port

    def get_zmp_valid_output_port(self):
        return self._valid_port

    def get_normal_force_output_port(self):
        return self._force_port

    def get_foot_normal_forces_output_port(self):
        return self._foot_forces_port

    def _calc(self, context, value):
        results = self._contact_results_port.Eval(context)
        result = value.get_mutable_value()
        foot_forces = result.foot_normal_forces
        foot_forces[:] = 0.0
        z0 = self._z_ground
        f_z = N_x = N_y = 0.0
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            if info.bodyB_index() == self._world:
                sign, robot_body = -1.0, int(info.bodyA_index())
            elif info.bodyA_index() == self._world:
                sign, robot_body = 1.0, int(info.bodyB_index())
            else:
                continue  # the robot touching itself: internal
            # Python floats: numpy on 3-vectors costs more than the sums.
            fx, fy, fz = info.contact_force().tolist()
            fx, fy, fz = sign * fx, sign * fy, sign * fz
            x, y, z = info.contact_point().tolist()
            f_z += fz
            N_x += y * fz - (z - z0) * fy
            N_y += (z - z0) * fx - x * fz
            slot = self._foot_slot.get(robot_body)
            if slot is not None:
                foot_forces[slot] += fz
        for i in range(results.num_hydroelastic_contacts()):
            info = results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            if surface.id_M() in self._ground_geometries:
                sign, robot_geometry = -1.0, surface.id_N()
            elif surface.id_N() in self._ground_geometries:
                sign, robot_geometry = 1.0, surface.id_M()
            else:
                continue
            F_Ac_W = info.F_Ac_W()
            fx, fy, fz = sign * F_Ac_W.translational()
            tx, ty, _ = sign * F_Ac_W.rotational()
            x, y, z = surface.centroid()
            f_z += fz
            N_x += tx + y * fz - (z - z0) * fy
            N_y += ty + (z - z0) * fx - x * fz
            slot = self._geometry_slot.get(robot_geometry)
            if slot is not None:
                foot_forces[slot] += fz
        result.normal_force[0] = f_z
        if f_z > self._min_force:
            result.zmp[0], result.zmp[1], result.valid[0] = -N_y / f_z, N_x / f_z, 1.0
        else:
            result.zmp[0], result.zmp[1], result.valid[0] = 0.0, 0.0, 0.0


def ZmpFromBaseContactWrench(
    wrench, p_WBo, min_force=CONTACT_ZMP_MIN_FORCE, ground_height=GROUND_HEIGHT
):
    """ContactZmp's zmp and zmp_valid (module docstring) of samples of the
    contact wrench on a floating robot (n, 6): [tau_Bo_W (N m); f_W (N)],
    moment about its base's origin Bo at ``p_WBo`` (n, 3), m. Returns
    (zmp (n, 2) m, valid (n,) bool); zmp is [0, 0] where not valid."""
    wrench, p_WBo = np.atleast_2d(wrench), np.atleast_2d(p_WBo)
    f = wrench[:, 3:]
    r = p_WBo - [0.0, 0.0, ground_height]
    N = wrench[:, :3] + np.cross(r, f)
    valid = f[:, 2] > min_force
    f_z = np.where(valid, f[:, 2], 1.0)
    zmp = np.stack([-N[:, 1] / f_z, N[:, 0] / f_z], axis=1)
    zmp[~valid] = 0.0
    return zmp, valid


def BasePositionAtStepStart(plant, p_WBo, v_WBo):
    """Where the base's origin was when ``plant`` computed the contact forces
    its output ports hold, from its logged position and velocity (n, k):
    with sampled ports the forces of the last step, at the configuration it
    started from, p - h v (module docstring); with live ports p itself."""
    if plant.has_sampled_output_ports():
        return p_WBo - plant.time_step() * v_WBo
    return p_WBo


def ZmpFromPlanarBaseContactForces(
    forces, p_WMo, min_force=CONTACT_ZMP_MIN_FORCE, ground_height=GROUND_HEIGHT
):
    """ZmpFromBaseContactWrench of a robot on a planar base (planar10's
    ``PlanarJoint``: its x-y plane the world x-z plane, its angle about world
    -y) from samples of the base's generalized contact forces (n, 3): [f_x,
    f_z (N), moment about -y at the base's child frame origin Mo (N m)], Mo
    at ``p_WMo`` (n, 2): [x, z], m. Returns (zmp (n, 2) m, valid (n,)
    bool)."""
    forces, p_WMo = np.atleast_2d(forces), np.atleast_2d(p_WMo)
    f_x, f_z, tau = forces.T
    zero = np.zeros_like(f_x)
    wrench = np.stack([zero, -tau, zero, f_x, zero, f_z], axis=1)
    p = np.stack([p_WMo[:, 0], zero, p_WMo[:, 1]], axis=1)
    return ZmpFromBaseContactWrench(wrench, p, min_force, ground_height)


def AddContactZmp(builder, plant, feet, min_force=CONTACT_ZMP_MIN_FORCE):
    """Adds ContactZmp (named "contact_zmp") fed by `plant`'s contact results;
    `feet` and `min_force` as in ContactZmp."""
    system = builder.AddNamedSystem("contact_zmp", ContactZmp(plant, feet, min_force))
    builder.Connect(
        plant.get_contact_results_output_port(),
        system.get_contact_results_input_port(),
    )
    return system
