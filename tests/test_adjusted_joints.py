"""AdjustedJointPattern: the planned joint references, re-solved where a
step adjustment moved the CoM or the feet."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.kinematics.adjusted_joints import AdjustedJointPattern
from zmpwalk.systems.kinematics.whole_body_ik import HumanoidCentroidalIk

PERIOD = 0.005
COM = np.array([0.0, 0.0, 0.814])
FEET = {"right": np.array([0.0, -0.095, 0.0]), "left": np.array([0.0, 0.095, 0.0])}


def _run(adjusting, com):
    """The system on a plan of the standing posture (3 samples), a planned
    state with a marker feed-forward, the requests ``com`` and FEET;
    returns (its desired state after two ticks, the IK, the plan's q)."""
    ik = HumanoidCentroidalIk(max_iterations=50)
    planned_q = ik.SolveBatch(
        np.tile(COM, (3, 1)), {s: FEET[s][None].repeat(3, 0) for s in SIDES}
    )
    legs = [j.position_start() for j in ik.robot.leg_joints]
    planned_state = np.concatenate([planned_q[0, legs] + 0.01, np.zeros(12)])
    builder = DiagramBuilder()
    system = builder.AddSystem(AdjustedJointPattern(ik, planned_q, PERIOD))
    sources = {
        system.get_planned_state_input_port(): planned_state,
        system.get_com_ref_input_port(): com,
        system.get_adjusting_input_port(): [float(adjusting)],
        **{system.get_foot_input_port(s): FEET[s] for s in SIDES},
    }
    for port, value in sources.items():
        source = builder.AddSystem(ConstantVectorSource(np.asarray(value, float)))
        builder.Connect(source.get_output_port(), port)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(1.5 * PERIOD)
    context = system.GetMyContextFromRoot(simulator.get_context())
    return system.get_desired_state_output_port().Eval(context), planned_state, ik


def test_not_adjusting_passes_the_plan_through():
    """adjusting 0: the desired state is the planned state, exactly."""
    desired, planned, _ = _run(False, COM + [0.05, 0.0, 0.0])
    np.testing.assert_array_equal(desired, planned)


def test_adjusting_adds_the_iks_change_to_the_plan():
    """adjusting 1 with the plan's own requests changes nothing (1e-6 rad);
    with the CoM 2 cm forward, the change is the IK's: the planned state
    less its marker feed-forward is the pelvis fixed point's solution for
    the moved CoM (``HumanoidCentroidalIk.Solve``, 1e-6 rad)."""
    desired, planned, ik = _run(True, COM)
    np.testing.assert_allclose(desired[:12], planned[:12], atol=1e-6)
    moved = COM + [0.02, 0.0, 0.0]
    desired, planned, ik = _run(True, moved)
    assert np.max(np.abs(desired[:12] - planned[:12])) > 1e-3
    # The pelvis fixed point (Solve), an independent iteration, converged.
    fixed_point = HumanoidCentroidalIk(tolerance=1e-9, max_iterations=200)
    q, _, _ = fixed_point.Solve(
        fixed_point.CreateScratchContext(), moved, FEET, ik.initial_com_offset()
    )
    np.testing.assert_allclose(desired[:12] - 0.01, q, atol=1e-6)
