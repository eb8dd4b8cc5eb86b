"""Tests of what the humanoid's jobs wire around the plant
(zmpwalk.diagrams.humanoid_loop): the stabilizer's corrections reach the
motors through the adder only when the stabilizer runs, and the fall
detector's pelvis height and tilt."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator, SimulatorStatus

from zmpwalk.diagrams.humanoid_balance import BalanceOptions, MakeHumanoidBalanceDiagram
from zmpwalk.diagrams.humanoid_loop import FALL_DROP, FALL_TILT
from zmpwalk.models.humanoid_posture import SetHumanoidPosture


@pytest.fixture(scope="module")
def standing():
    """The balance diagram without the stabilizer (no correction)."""
    return MakeHumanoidBalanceDiagram(BalanceOptions(stabilizer=False, record=False))


def test_without_stabilizer_the_pattern_drives_the_motors(standing):
    """Stabilizer off: no stabilizer and no adder in the diagram, and the
    motors' desired state (exported) is the pattern's, half-sitting plus the
    excitation (zero at t = 0): [q0, 0]."""
    h = standing
    assert h.loop.stabilizer is None and h.loop.design is None
    names = {system.get_name() for system in h.diagram.GetSystems()}
    assert "stabilizer" not in names and "joint_reference_adder" not in names
    context = h.diagram.CreateDefaultContext()
    desired = h.diagram.GetOutputPort("desired_state").Eval(context)
    np.testing.assert_allclose(desired, np.concatenate([h.q0, np.zeros(12)]), atol=0)


def test_with_stabilizer_its_correction_is_added(standing):
    """Stabilizer on (the ankle test's attitude loop): the motors get the
    pattern plus the correction, which is zero before the loop starts."""
    h = MakeHumanoidBalanceDiagram(BalanceOptions(record=False))
    assert h.loop.stabilizer is not None
    adder = h.diagram.GetSubsystemByName("joint_reference_adder")
    context = h.diagram.CreateDefaultContext()
    adder_context = adder.GetMyContextFromRoot(context)
    np.testing.assert_allclose(
        adder.get_output_port().Eval(adder_context),
        np.concatenate([h.q0, np.zeros(12)]),
        atol=0,
    )


@pytest.mark.parametrize(
    "height, tilt, fell",
    [
        (0.65, 0.0, False),
        (0.65, FALL_TILT - 0.05, False),
        (0.65, FALL_TILT + 0.05, True),
        (0.6488 - FALL_DROP - 0.01, 0.0, True),
    ],
)
def test_fall_detector_reads_pelvis_height_and_tilt(standing, height, tilt, fell):
    """A pelvis FALL_DROP (m) lower than it stands (0.6488 m) or tilted
    (about y) more than FALL_TILT (rad) is a fall: the detector's first
    check (at the start) ends the run and keeps the time; otherwise the run
    goes on to its end."""
    h = standing
    simulator = Simulator(h.diagram)
    context = simulator.get_mutable_context()
    context.SetTime(1.25)
    plant_context = h.plant.GetMyMutableContextFromRoot(context)
    X_WPelvis = RigidTransform(RotationMatrix.MakeYRotation(tilt), [0.0, 0.0, height])
    SetHumanoidPosture(h.plant, plant_context, h.robot, h.q0, X_WPelvis)
    status = simulator.AdvanceTo(1.26)
    detector = h.loop.fall_detector
    fall_time = detector.fall_time(detector.GetMyContextFromRoot(context))
    terminated = status.reason() == (
        SimulatorStatus.ReturnReason.kReachedTerminationCondition
    )
    if fell:
        assert terminated and fall_time == pytest.approx(1.25, abs=1e-12)
        assert context.get_time() == pytest.approx(1.25, abs=1e-12)
    else:
        assert not terminated and fall_time is None
        assert context.get_time() == 1.26
