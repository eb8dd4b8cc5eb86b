"""Tests of the welded links fused in the description's text
(zmpwalk.models.fused_links): the same rigid bodies as Drake's own welds,
fewer of them, on JVRC-1 and on the renamed robot; the built-in humanoid
unchanged; the inertia sum against Drake's SpatialInertia."""

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import DiagramBuilder
from renamed_robot import write_renamed_robot

from zmpwalk.models.description import description_text
from zmpwalk.models.fused_links import combine_inertials
from zmpwalk.models.humanoid import AddHumanoid, MakeKinematicHumanoid
from zmpwalk.models.robot_file import SIDES, load_robot_file


def _dynamics(robot, fuse, seed=3):
    """Mass matrix, bias term, gravity forces, CoM and the named frames'
    poses at a random configuration and velocity (the same for both
    plants: the fused one has the same positions and velocities)."""
    plant, handles = MakeKinematicHumanoid(robot, fuse=fuse)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(seed)
    q = plant.GetPositions(context)
    quaternion = rng.normal(size=4)
    q[:4] = quaternion / np.linalg.norm(quaternion)
    q[4:] += rng.uniform(-0.3, 0.3, q.size - 4)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, rng.uniform(-1.0, 1.0, plant.num_velocities()))
    frames = [handles.imu_frame, handles.trunk.body_frame()]
    frames += [handles.foot_frame[s] for s in SIDES]
    frames += [handles.ft_sensor_frame[s] for s in SIDES]
    poses = [
        plant.CalcRelativeTransform(context, plant.world_frame(), f).GetAsMatrix4()
        for f in frames
    ]
    return dict(
        bodies=plant.num_bodies(),
        welded=sorted(handles.welded_joints),
        M=plant.CalcMassMatrix(context),
        bias=plant.CalcBiasTerm(context),
        gravity=plant.CalcGravityGeneralizedForces(context),
        com=plant.CalcCenterOfMassPositionInWorld(context),
        poses=np.array(poses),
        trunk=handles.trunk.default_spatial_inertia().CopyToFullMatrix6(),
    )


@pytest.mark.parametrize("robot", ["jvrc1", "renamed"])
def test_fused_plant_has_the_same_dynamics(robot, tmp_path):
    """Fused or welded by Drake, the robot is the same rigid bodies: at a
    random state the mass matrix, bias term, gravity forces, CoM and the
    named frames' poses agree to 1e-12, the trunk keeps its own inertia, and
    the same joints count as welded. JVRC-1 goes from 67 bodies to 30; the
    renamed robot's welds all touch a named link, so nothing is fused."""
    if robot == "renamed":
        robot = write_renamed_robot(tmp_path)
    fused, apart = _dynamics(robot, True), _dynamics(robot, False)
    for key in ("M", "bias", "gravity", "com", "poses", "trunk"):
        np.testing.assert_allclose(fused[key], apart[key], rtol=0, atol=1e-12)
    assert fused["welded"] == apart["welded"]
    if robot == "jvrc1":
        assert (fused["bodies"], apart["bodies"]) == (30, 67)
        assert len(fused["welded"]) == 32
    else:
        assert fused["bodies"] == apart["bodies"]


def test_fused_visuals_stay_in_place():
    """JVRC-1's visuals, fused onto fewer bodies, sit where they sat: the
    same meshes at the same world poses (to 1e-12) in the default posture."""

    def visuals(fuse):
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(), builder)
        AddHumanoid(plant, "jvrc1", add_ground=False, fuse=fuse)
        plant.Finalize()
        context = plant.CreateDefaultContext()
        inspector = scene_graph.model_inspector()
        out = []
        for g in inspector.GetAllGeometryIds(Role.kIllustration):
            body = plant.GetBodyFromFrameId(inspector.GetFrameId(g))
            X_WB = plant.EvalBodyPoseInWorld(context, body)
            X_WG = X_WB @ inspector.GetPoseInFrame(g)
            shape = inspector.GetShape(g)
            has_file = hasattr(shape, "filename")
            name = shape.filename() if has_file else type(shape).__name__
            out.append((name, tuple(np.round(X_WG.GetAsMatrix4().ravel(), 9))))
        return sorted(out), len(out)

    (fused, n_fused), (apart, n_apart) = visuals(True), visuals(False)
    assert n_fused == n_apart > 30
    assert [name for name, _ in fused] == [name for name, _ in apart]
    np.testing.assert_allclose(
        [pose for _, pose in fused], [pose for _, pose in apart], atol=1e-12
    )


def test_builtin_humanoid_is_not_fused():
    """The built-in humanoid's welds (pelvis-trunk, trunk-IMU, ankle-sole)
    all touch a link its robot file names, so its text is the same fused or
    not."""
    robot = load_robot_file("humanoid")
    fused, apart = description_text(robot), description_text(robot, fuse=False)
    assert fused[0] == apart[0] and fused[2] == []


def test_combine_inertials_matches_drake():
    """Two rigid parts' composite mass, CoM and central inertia equal the
    sum of Drake's SpatialInertia objects about the frame origin (1e-12)."""
    rng = np.random.default_rng(1)
    parts, total = [], SpatialInertia.Zero()
    for mass, size in ((2.0, (0.1, 0.2, 0.3)), (0.7, (0.3, 0.1, 0.05))):
        X = RigidTransform(RollPitchYaw(rng.uniform(-1, 1, 3)), rng.uniform(-1, 1, 3))
        M_Bcm = SpatialInertia.SolidBoxWithMass(mass, *size)
        M_o = M_Bcm.ReExpress(X.rotation()).Shift(-X.translation())
        total += M_o
        inertia = M_Bcm.ReExpress(X.rotation()).CalcRotationalInertia()
        parts.append((mass, X.translation(), inertia.CopyToFullMatrix3()))
    mass, p, inertia = combine_inertials(parts)
    assert mass == pytest.approx(total.get_mass(), abs=1e-12)
    np.testing.assert_allclose(p, total.get_com(), atol=1e-12)
    central = total.Shift(total.get_com()).CalcRotationalInertia().CopyToFullMatrix3()
    np.testing.assert_allclose(inertia, central, atol=1e-12)
