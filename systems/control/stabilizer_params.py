"""The parameters of Kaynov's decoupled stabilizer (``stabilizer``), in a
module of their own so that the ZMP loop's design (``ankle_zmp_lqr``) and
the stabilizer both take them whole, and the robot's standing attitude
bandwidth that ``attitude_bandwidth = None`` stands for.

What a run derives (the control period, which loops run, when the attitude
loop starts) is no parameter here: the stabilizer takes it as arguments
(``DesignDecoupledStabilizer``, ``DecoupledStabilizer``).
"""

import dataclasses

from zmpwalk.models.robot_file import load_robot_file

# rad/s, the hip attitude loop while standing, for a robot whose file gives
# no standing_attitude_bandwidth. In double support the legs and the pelvis
# are a stiff base and the hips can hold the trunk fast: the attitude test's
# lag A 2 pi f / omega_a is 0.012 deg for 5 deg at 0.1 Hz (the rate law's
# gain per period, 1.6, stays below 2). Walking needs the walk's 20 rad/s
# (StabilizerParams' default): in single support a faster loop turns the
# hips against the compliant ankle and rocks the leg.
STANDING_ATTITUDE_BANDWIDTH = 320.0


@dataclasses.dataclass
class StabilizerParams:
    """Args:
    zmp_weight: 1/m^2, LQR weight on the ZMP error.
    command_weight: 1/rad^2, LQR weight on the ankle command.
    reference_lean_weight: 1/rad^2, the reference model's extra weight on
        the lean (how fast a reference change is followed).
    process_noise: [rad^2, (rad/s)^2] per sample, Kalman weights of the lean.
    disturbance_noise: m^2 per sample, random walk of the ZMP offset.
    measurement_noise: m^2, ZMP measurement variance.
    attitude_bandwidth: rad/s, omega_a of eq. 18 read as a rate law, or
        None for the robot's own standing bandwidth
        (``resolved_stabilizer_params``).
    ankle_limit: rad, each ankle command saturates here.
    hip_limit: rad, each hip correction saturates here.
    foot_share: how the feet share the ankle command
        (``stabilizer_joints.FOOT_SHARES``).
    support_bushings: the ankle bushings the designed pendulum stands on,
        in parallel: 1 to walk (the single support the loop must hold), 2
        to stand on both feet, where with ``full`` shares the same ankle
        angle meets twice the stiffness.
    """

    zmp_weight: float = 100.0
    command_weight: float = 1e-3
    reference_lean_weight: float = 100.0
    process_noise: list[float] = dataclasses.field(default_factory=lambda: [1e-6, 1e-5])
    disturbance_noise: float = 3e-9
    measurement_noise: float = 1e-1
    attitude_bandwidth: float | None = 20.0
    ankle_limit: float = 0.15
    # rad. Walking, the hip loop's corrections stay below 0.005 rad (the
    # default walk 0.0045, JVRC-1's 0.0052). A push tilts the whole robot,
    # and the rate law integrates that tilt into the hips until they
    # saturate (0.15 rad before: the pushed walk's hips sat at the limit),
    # turning the trunk against the recovery. At 0.01 rad the four-step
    # walk survives at each of 8 push phases at least the forward push it
    # survives without the stabilizer, 16.9-27.5 N s against 8.1-23.8
    # (0.03 rad: 5.6 N s at one phase). The standing tests keep 0.15
    # (BalanceOptions): their attitude test follows a 5 deg excitation.
    hip_limit: float = 0.01
    foot_share: str = "full"
    support_bushings: int = 1


def resolved_stabilizer_params(params: StabilizerParams, robot) -> StabilizerParams:
    """``params`` for ``robot`` (a RobotFile, a built-in robot's name or a
    robot file's path): an ``attitude_bandwidth`` of None becomes the
    robot's own standing bandwidth, its robot file's
    ``standing_attitude_bandwidth`` when positive, else
    STANDING_ATTITUDE_BANDWIDTH. Other params pass through unchanged."""
    if params.attitude_bandwidth is not None:
        return params
    own = load_robot_file(robot).standing_attitude_bandwidth
    bandwidth = own if own > 0.0 else STANDING_ATTITUDE_BANDWIDTH
    return dataclasses.replace(params, attitude_bandwidth=bandwidth)
