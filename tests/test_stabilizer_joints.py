"""Tests of the stabilizer's joint corrections
(zmpwalk.systems.control.stabilizer_joints): the feet's shares of the ankle
command, the hip attitude rate law, and no velocity correction."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from zmpwalk.systems.control.stabilizer_joints import (
    SIDES,
    StabilizerJointCorrections,
)

PERIOD = 0.005  # s
OMEGA_A = 20.0  # rad/s
START = 1.0  # s, attitude_start_time
ANKLE_LIMIT, HIP_LIMIT = 0.15, 0.1  # rad
ROLES = ("ankle_pitch", "ankle_roll", "hip_pitch", "hip_roll")
# Eight leg joints, each side's four roles in turn.
JOINTS = {
    (side, role): 4 * i + j
    for i, side in enumerate(SIDES)
    for j, role in enumerate(ROLES)
}
N = len(JOINTS)


def _corrections(foot_share="proportional", attitude_control=True):
    system = StabilizerJointCorrections(
        joint_count=N,
        joints=JOINTS,
        period=PERIOD,
        attitude_control=attitude_control,
        attitude_bandwidth=OMEGA_A,
        attitude_start_time=START,
        ankle_limit=ANKLE_LIMIT,
        hip_limit=HIP_LIMIT,
        foot_share=foot_share,
    )
    simulator = Simulator(system)
    return system, simulator


def _run(simulator, system, command, shares, attitude, t):
    """Fixes the inputs and advances to t; returns [delta q, delta v]."""
    context = simulator.get_mutable_context()
    system.get_ankle_command_input_port().FixValue(context, command)
    system.get_foot_shares_input_port().FixValue(context, shares)
    system.get_trunk_roll_pitch_input_port().FixValue(context, attitude)
    simulator.AdvanceTo(t)
    return system.get_desired_state_correction_output_port().Eval(context)


def _share_formula(foot_share, w_right, w_left):
    """The ankles' shares (right, left) of the module's formulas for the
    planned load shares w."""
    w = np.array([w_right, w_left])
    if foot_share == "all":
        return np.ones(2)
    return np.minimum(1.0, 2.0 * w) if foot_share == "full" else w


@pytest.mark.parametrize("foot_share", ["proportional", "full", "all"])
@pytest.mark.parametrize("shares", [(0.75, 0.25), (0.5, 0.5), (0.0, 1.0), (1.0, 0.0)])
def test_feet_share_the_ankle_command_by_their_formulas(foot_share, shares):
    """Each foot's ankle gets its part of the command: delta ankle_pitch
    = -a u_x, delta ankle_roll = +a u_y, with a = w, the planned share
    (proportional), min(1, 2 w) (full) or 1 (all); the command saturates at
    +-ankle_limit (u_x = 0.3 rad here); the hips, off before the start, and
    the velocities are 0 (to 1e-15 rad)."""
    system, simulator = _corrections(foot_share)
    u_x, u_y = 0.3, -0.01
    out = _run(simulator, system, [u_x, u_y], shares, [0.02, 0.02], 0.5)
    w = _share_formula(foot_share, *shares)
    expected = np.zeros(2 * N)
    for i, side in enumerate(SIDES):
        expected[JOINTS[side, "ankle_pitch"]] = -w[i] * ANKLE_LIMIT
        expected[JOINTS[side, "ankle_roll"]] = w[i] * u_y
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)


def test_hips_ramp_at_the_attitude_bandwidth_from_the_start_time():
    """A constant trunk error e = (roll 0.005, pitch -0.008) rad: nothing
    before attitude_start_time; then both hips' roll and pitch corrections
    ramp at omega_a e per second (over 0.5 s: 100 periods of omega_a T e,
    to 1e-12 rad), within one period's step of omega_a e (t - start); they
    stop at +-hip_limit. The ankles (no command) and the velocities stay 0."""
    system, simulator = _corrections()
    e = np.array([0.005, -0.008])
    shares = [0.5, 0.5]

    def hips(out):
        return np.array(
            [[out[JOINTS[s, "hip_roll"]], out[JOINTS[s, "hip_pitch"]]] for s in SIDES]
        )

    before = _run(simulator, system, [0.0, 0.0], shares, e, START - 0.01)
    np.testing.assert_array_equal(before, np.zeros(2 * N))
    early = hips(_run(simulator, system, [0.0, 0.0], shares, e, START + 0.1))
    late_out = _run(simulator, system, [0.0, 0.0], shares, e, START + 0.6)
    late = hips(late_out)
    np.testing.assert_allclose(
        late - early, np.tile(OMEGA_A * e * 0.5, (2, 1)), atol=1e-12
    )
    ramp = OMEGA_A * e * 0.6
    assert np.all(np.abs(late - ramp) <= OMEGA_A * PERIOD * np.abs(e) + 1e-12)
    np.testing.assert_array_equal(late_out[N:], np.zeros(N))
    for side in SIDES:
        assert late_out[JOINTS[side, "ankle_pitch"]] == 0.0
        assert late_out[JOINTS[side, "ankle_roll"]] == 0.0
    # |omega_a e| reaches hip_limit after 1 s (roll) and 0.625 s (pitch).
    saturated = hips(_run(simulator, system, [0.0, 0.0], shares, e, START + 2.0))
    np.testing.assert_array_equal(saturated, np.tile([HIP_LIMIT, -HIP_LIMIT], (2, 1)))


def test_attitude_control_off_leaves_the_hips_alone():
    """With the attitude loop switched off (its bandwidth still omega_a) the
    hips get no correction whatever the trunk error."""
    system, simulator = _corrections(attitude_control=False)
    out = _run(simulator, system, [0.0, 0.0], [0.5, 0.5], [0.05, 0.05], START + 1.0)
    np.testing.assert_array_equal(out, np.zeros(2 * N))


def test_unknown_foot_share_is_refused():
    with pytest.raises(ValueError, match="foot_share must be one of"):
        _corrections("most")
