"""A robot file's description (URDF or SDFormat), parsed into a plant.

The description is read as it is installed, never from an edited copy, and
given to Drake's ``Parser`` as text after these changes made in memory:

- its ``<collision>`` elements are dropped: only zmpwalk's own soles touch
  the ground, and Drake refuses COLLADA (``.dae``) meshes, such as JVRC-1's,
  as proximity geometry once a SceneGraph is attached ("MakeConvexHull only
  applies to .obj, .vtk, and .gltf meshes");
- relative mesh file names are made absolute (the text has no folder of its
  own), ``package://`` ones resolve through the package map;
- when the other joints are welded, their ``<mimic>`` couplings go too
  (JVRC-1's fingers follow its thumbs): Drake turns them into coupler
  constraints, and a plant with constraints can't remove a joint to weld it;
- the trunk CoM model error, if any, shifts the trunk link's inertial origin
  (its central inertia unchanged);
- a URDF's welded links are fused into their parents (``fused_links``).
"""

import importlib
import xml.etree.ElementTree as ET
from pathlib import Path

from pydrake.multibody.parsing import Parser

from zmpwalk.models.fused_links import fuse_welded_links
from zmpwalk.models.robot_file import SIDES, RobotFile


def description_path(robot: RobotFile) -> Path:
    """The description file of ``robot``.

    Raises:
        RobotFileError: for a package that can't be imported or a file that
            doesn't exist.
    """
    d = robot.description
    if d.package:
        try:
            module = importlib.import_module(d.package)
        except ImportError as e:
            raise robot.error("description.package", e) from None
        attribute = d.file or "urdf_path"
        path = getattr(module, attribute, None)
        if path is None:
            raise robot.error(
                "description.file", f"package {d.package} has no '{attribute}'"
            )
        path = Path(path)
    else:
        path = robot.folder / d.file
    if not path.is_file():
        raise robot.error("description.file", f"no such file: {path}")
    return path


def package_folders(robot: RobotFile) -> dict:
    """ROS package name -> folder (Path) of the robot's package map."""
    folders = {}
    for name, folder in robot.description.package_map.items():
        if folder.startswith("python:"):
            module_name = folder.removeprefix("python:")
            try:
                module = importlib.import_module(module_name)
            except ImportError as e:
                raise robot.error(f"description.package_map.{name}", e) from None
            folders[name] = Path(module.__file__).parent
        else:
            folders[name] = robot.folder / folder
    return folders


def description_text(robot: RobotFile, com_offset=(0.0, 0.0, 0.0), fuse=True):
    """(text, format, fused joints) of the description as zmpwalk parses it
    (module docstring), with the trunk's CoM shifted by ``com_offset`` (m, in
    the trunk link's frame); ``fuse=False`` leaves the welded links apart.
    The fused joints are the names of those welded at their posture and
    fused away.

    Raises:
        RobotFileError: for a file that is not well-formed XML, of an unknown
            format, or without the trunk link.
    """
    path = description_path(robot)
    kind = {".urdf": "urdf", ".sdf": "sdf"}.get(path.suffix.lower())
    if kind is None:
        raise robot.error("description.file", f"{path.name}: not .urdf or .sdf")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise robot.error("description.file", f"{path.name}: {e}") from None
    for parent in list(root.iter()):
        for child in list(parent):
            if child.tag == "collision":
                parent.remove(child)
            elif child.tag == "mesh":
                _absolute_mesh(child, path.parent, kind)
    if robot.other_joints == "weld":
        legs = {name for side in SIDES for name in robot.leg(side).joint_names()}
        for joint in root.iter("joint"):
            if joint.get("name") not in legs:
                for parent in list(joint.iter()):
                    for child in list(parent):
                        if child.tag == "mimic":
                            parent.remove(child)
    if any(abs(v) > 0.0 for v in com_offset):
        _shift_com(robot, root, kind, com_offset)
    fused = fuse_welded_links(root, robot) if fuse and kind == "urdf" else []
    return ET.tostring(root, encoding="unicode"), kind, fused


def _absolute_mesh(mesh, folder, kind):
    if kind == "urdf":
        name = mesh.get("filename", "")
        if name and "://" not in name and not Path(name).is_absolute():
            mesh.set("filename", str(folder / name))
        return
    uri = mesh.find("uri")
    if uri is not None and uri.text:
        name = uri.text.strip()
        if "://" not in name and not Path(name).is_absolute():
            uri.text = str(folder / name)


def _shift_com(robot, root, kind, offset):
    links = [link for link in root.iter("link") if link.get("name") == robot.trunk]
    if not links:
        raise robot.error("trunk", f"no link named '{robot.trunk}' in the description")
    inertial = links[0].find("inertial")
    if inertial is None:
        raise robot.error("trunk", f"link '{robot.trunk}' has no inertial")
    tag = "origin" if kind == "urdf" else "pose"
    origin = inertial.find(tag)
    if origin is None:
        origin = ET.SubElement(inertial, tag)
        if kind == "urdf":
            origin.set("xyz", "0 0 0")
        else:
            origin.text = "0 0 0 0 0 0"
    if kind == "urdf":
        xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
        origin.set("xyz", " ".join(repr(a + b) for a, b in zip(xyz, offset)))
    else:
        pose = [float(v) for v in origin.text.split()]
        pose[:3] = [a + b for a, b in zip(pose[:3], offset)]
        origin.text = " ".join(repr(v) for v in pose)


def ParseDescription(plant, robot: RobotFile, com_offset=(0.0, 0.0, 0.0), fuse=True):
    """Adds ``robot``'s description to the unfinalized ``plant`` (module
    docstring) and returns (its model instance, the fused joints' names).

    Raises:
        RobotFileError: for a description Drake can't parse (the reason is
            Drake's message) or one with more than one model.
    """
    text, kind, fused = description_text(robot, com_offset, fuse)
    parser = Parser(plant)
    for name, folder in package_folders(robot).items():
        parser.package_map().Add(name, str(folder))
    try:
        models = parser.AddModelsFromString(text, kind)
    except RuntimeError as e:
        raise robot.error("description.file", e) from None
    if len(models) != 1:
        raise robot.error("description.file", f"holds {len(models)} models, not 1")
    return models[0], fused
