"""Tests of how a description is read (zmpwalk.models.description): JVRC-1's
COLLADA collision meshes dropped so it loads with a SceneGraph, relative mesh
paths made absolute, the trunk CoM error and the mimic couplings."""

import xml.etree.ElementTree as ET

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import DiagramBuilder
from renamed_robot import write_renamed_robot

from zmpwalk.models.description import ParseDescription, description_text
from zmpwalk.models.robot_file import load_robot_file


def test_jvrc1_loads_with_a_scene_graph():
    """JVRC-1's URDF, as installed, has .dae collision meshes, which Drake
    refuses with a SceneGraph; as zmpwalk reads it, it has no collision
    element and no mimic, keeps its visuals, and parses with a SceneGraph
    into 62.4 kg of bodies with no collision geometry."""
    robot = load_robot_file("jvrc1")
    text, kind, _ = description_text(robot)
    root = ET.fromstring(text)
    assert kind == "urdf"
    assert not list(root.iter("collision")) and not list(root.iter("mimic"))
    assert len(list(root.iter("visual"))) > 30
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(), builder)
    instance, _ = ParseDescription(plant, robot)
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    assert inspector.num_geometries() == len(list(root.iter("visual")))
    mass = sum(plant.get_body(i).default_mass() for i in plant.GetBodyIndices(instance))
    assert abs(mass - 62.4) < 1e-9


def test_trunk_com_offset_shifts_the_inertial_origin(tmp_path):
    """A com_offset moves the trunk link's inertial origin by it and changes
    nothing else: the trunk's CoM moves by (0.02, -0.01, 0) m, its mass and
    central inertia stay."""
    robot = load_robot_file(write_renamed_robot(tmp_path))

    def trunk(offset):
        from pydrake.multibody.plant import MultibodyPlant

        plant = MultibodyPlant(0.0)
        instance, _ = ParseDescription(plant, robot, offset)
        plant.Finalize()
        body = plant.GetBodyByName("chest", instance)
        return body.default_spatial_inertia()

    nominal, shifted = trunk((0.0, 0.0, 0.0)), trunk((0.02, -0.01, 0.0))
    np.testing.assert_allclose(
        shifted.get_com() - nominal.get_com(), [0.02, -0.01, 0.0], atol=1e-12
    )
    assert shifted.get_mass() == nominal.get_mass()
    central = [
        M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
        for M in (nominal, shifted)
    ]
    np.testing.assert_allclose(central[0], central[1], atol=1e-12)


def test_relative_mesh_paths_become_absolute(tmp_path):
    """A visual mesh given relative to the description's folder is made
    absolute, so the text parses from anywhere."""
    path = write_renamed_robot(tmp_path)
    urdf = tmp_path / "renamed.urdf"
    urdf.write_text(
        urdf.read_text().replace(
            '<link name="chest">',
            '<link name="chest"><visual><geometry><mesh filename="meshes/c.obj"/>'
            "</geometry></visual>",
        )
    )
    text, _, _ = description_text(load_robot_file(path))
    names = [m.get("filename") for m in ET.fromstring(text).iter("mesh")]
    assert names == [str(tmp_path / "meshes" / "c.obj")]
