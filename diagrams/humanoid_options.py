"""The options the humanoid's jobs share (the walk's HumanoidWalkOptions
and the balance test's BalanceOptions build on HumanoidLoopOptions), and
what they imply: the standing time, the loops that run (``stabilizer_on``),
the sensors as a run uses them (``sensor_params_as_run``: ideal ones with
``sensor_noise`` off), and what a run at a control period derives from
them (``run_timing``: the sensors' and the stabilizer's timing and the
sensors' seeds). None of the derived values is an option: a run writes its
options to options.yaml as they were given.

The sensors deliver at the control period (``run_timing``), sampled
half a plant step before the controller's tick, and the attitude estimator
reads the IMU a quarter step before it. At each time the plant's step runs
first (its output ports are sampled), then the discrete updates, which read
the other systems' state from before that time; an update between two plant
steps reads the last step's outputs, however the event times round (an
update meant to coincide with a plant step can fall a rounding error before
it, and read the step before). The stabilizer then reads the F/T ZMP of the
last plant step's forces, as it read the 1 kHz sensors, and the IMU up to
that step; the log shows what the stabilizer read.

A run stands first for the attitude estimator's ``alignment_delay`` (3 s,
the start-up) and ``alignment_time`` (1 s, the IMU's static alignment):
``standing_time``. The simulation puts the robot down with undeflected
bushings and contact springs and it sways at its bushing mode (~2 Hz,
damping ~0.2) for about 1.5 s; the static alignment, which takes the mean
gyro reading as the bias, needs it still (during the sway the mean is the
mean sway rate, about 0.1 deg/s over 1 s, which then integrates into a drift
of the attitude estimate). The attitude loop starts when the alignment ends.
"""

import dataclasses
import math

from pydrake.multibody.plant import MultibodyPlantConfig

from zmpwalk.diagrams.options import OptionsError
from zmpwalk.systems.control.stabilizer_params import StabilizerParams
from zmpwalk.systems.disturbance.push import Push
from zmpwalk.systems.planning.step_limits import StepAdjustmentParams
from zmpwalk.systems.sensors.attitude_estimator import AttitudeEstimatorParams
from zmpwalk.systems.sensors.dcm_estimator import DcmEstimatorParams
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensorParams
from zmpwalk.systems.sensors.imu_noise import ImuNoiseParams, TypicalMemsImuNoise
from zmpwalk.systems.sensors.noise import sample_offset, white_noise_density

# rad/s, the attitude filter's accelerometer gain. An acceleration a of the
# chest leaks into the estimate as about (kp / w) a / g: in the 0.1 Hz ankle
# test the chest moves +-4.7 cm (a / g = 0.11 deg), and the estimator's
# default 0.1 leaked 0.017 deg, in the walk about 0.15 deg; 0.02 leaks a
# fifth. The gyro bias comes from the static alignment, so the slower bias
# loop (ki = kp^2 / 4, a time constant of ~100 s) only follows its drift.
ESTIMATOR_KP = 0.02


@dataclasses.dataclass
class HumanoidLoopOptions:
    """What the humanoid's jobs share (HumanoidWalkOptions, BalanceOptions).

    Args:
        robot: the humanoid: a built-in robot file's name
            (``models.robot_file.builtin_robots``) or a robot file's path; in
            Python also a RobotFile (such options don't write as YAML).
        stabilizer: bool, master switch of Kaynov's stabilizer.
        zmp_control: bool, its ankle ZMP loop (``stabilizer_on``).
        attitude_control: bool, its hip attitude loop (``stabilizer_on``).
        com_offset: [dx, dy] m, shift of the trunk CoM from what the pattern
            and the stabilizer assume (model error).
        payload: kg, point mass at the trunk CoM (model error).
        pushes: Push list, horizontal forces on the trunk at its CoM
            (``systems/disturbance/push.py``); none by default.
        sensor_noise: bool; on, the sensors of ``ft_sensor`` and
            ``imu_noise``; off, ideal ones (no noise, no bias) with the same
            ranges (``sensor_params_as_run``).
        seed: int, the noise seed of both sensors (``run_timing``).
        record: bool, record the Meshcat replay.
        quiet: bool, no progress line.
        plant: MultibodyPlantConfig of the discrete plant (time_step s,
            contact approximation).
        ft_sensor: FootWrenchSensorParams of the ankle F/T sensors (0.5 N and
            0.05 N m per sample at 1 kHz); when they are read comes from the
            control period and the plant's step (``run_timing``).
        imu_noise: ImuNoiseParams of the chest IMU (a MEMS IMU,
            TypicalMemsImuNoise); when it delivers and the step it
            integrates at come likewise.
        attitude_estimator: AttitudeEstimatorParams; its alignment_delay and
            alignment_time make ``standing_time`` (module docstring); when it
            updates comes likewise.
        stabilizer_params: StabilizerParams of both loops, which run at the
            control period when ``stabilizer_on`` says, the attitude loop
            from ``standing_time`` on (``run_timing``).
        dcm_estimator: DcmEstimatorParams of the CoM and DCM estimate
            (``systems/sensors/dcm_estimator.py``), updated with the
            attitude estimator.
        step_adjustment: bool, move the next footstep online to capture the
            DCM estimate (``systems/planning/step_adjuster.py``).
        step_adjustment_params: StepAdjustmentParams.
    """

    robot: str = "humanoid"
    stabilizer: bool = True
    zmp_control: bool = True
    attitude_control: bool = True
    com_offset: list[float] = dataclasses.field(default_factory=lambda: [0.02, 0.0])
    payload: float = 0.0
    pushes: list[Push] = dataclasses.field(default_factory=list)
    sensor_noise: bool = True
    seed: int = 0
    record: bool = True
    quiet: bool = True
    plant: MultibodyPlantConfig = dataclasses.field(
        default_factory=lambda: MultibodyPlantConfig(time_step=1e-3)
    )
    ft_sensor: FootWrenchSensorParams = dataclasses.field(
        default_factory=lambda: FootWrenchSensorParams(
            force_noise_density=white_noise_density(0.5, 1e-3),
            torque_noise_density=white_noise_density(0.05, 1e-3),
        )
    )
    imu_noise: ImuNoiseParams = dataclasses.field(default_factory=TypicalMemsImuNoise)
    attitude_estimator: AttitudeEstimatorParams = dataclasses.field(
        default_factory=lambda: AttitudeEstimatorParams(
            kp=ESTIMATOR_KP,
            ki=ESTIMATOR_KP**2 / 4,
            alignment_time=1.0,
            alignment_delay=3.0,
        )
    )
    stabilizer_params: StabilizerParams = dataclasses.field(
        default_factory=StabilizerParams
    )
    dcm_estimator: DcmEstimatorParams = dataclasses.field(
        default_factory=DcmEstimatorParams
    )
    step_adjustment: bool = False
    step_adjustment_params: StepAdjustmentParams = dataclasses.field(
        default_factory=StepAdjustmentParams
    )

    def check(self, fail):
        """Refuses the values a humanoid job can't use (``check_options``)."""
        if len(self.com_offset) != 2 or not all(abs(v) < 1.0 for v in self.com_offset):
            fail("com_offset", f"expected [dx, dy] < 1 m, got {self.com_offset}")
        if not 0.0 <= self.payload < float("inf"):
            fail("payload", f"must be a finite mass >= 0 kg, got {self.payload}")
        if not self.plant.time_step > 0.0:
            fail("plant.time_step", f"must be > 0 s, got {self.plant.time_step}")


def standing_time(options: HumanoidLoopOptions) -> float:
    """s of standing before the attitude loop (and a balance excitation)
    starts: the start-up sway, then the IMU alignment."""
    estimator = options.attitude_estimator
    return estimator.alignment_delay + estimator.alignment_time


def stabilizer_on(options: HumanoidLoopOptions) -> dict:
    """The switches as they run: a loop is on only with the stabilizer."""
    return {
        "stabilizer": bool(options.stabilizer),
        "zmp_control": bool(options.stabilizer and options.zmp_control),
        "attitude_control": bool(options.stabilizer and options.attitude_control),
    }


def sensor_params_as_run(
    options: HumanoidLoopOptions,
) -> tuple[FootWrenchSensorParams, ImuNoiseParams]:
    """The F/T sensors' and the IMU's params a run of ``options`` uses:
    the options' own with ``sensor_noise`` on; off, ideal sensors (no
    noise, no bias, no drift) with the same ranges."""
    ft, imu = options.ft_sensor, options.imu_noise
    if not options.sensor_noise:
        ft = dataclasses.replace(
            ft,
            force_noise_density=0.0,
            torque_noise_density=0.0,
            bias_right=[0.0] * 6,
            bias_left=[0.0] * 6,
        )
        imu = dataclasses.replace(
            imu,
            gyro_noise_density=0.0,
            gyro_bias=[0.0] * 3,
            gyro_bias_random_walk=0.0,
            accel_noise_density=0.0,
            accel_bias=[0.0] * 3,
        )
    return ft, imu


@dataclasses.dataclass(frozen=True)
class RunTiming:
    """What a run at a control period derives from its options
    (``run_timing``), handed to the sensors and the stabilizer.

    Args:
        period: s, the control period: the stabilizer runs at it, and the
            F/T sensors, the IMU and the attitude estimator deliver at it.
        plant_step: s, the plant's ``time_step``: the IMU integrates the
            ideal signals at it.
        sample_offset: s, the F/T sensors' and the IMU's first sample, half
            a plant step before the first tick (``noise.sample_offset``).
        estimator_offset: s, the attitude estimator's first update, a
            quarter plant step before the first tick (module docstring).
        attitude_start_time: s, when the attitude loop starts:
            ``standing_time`` (the IMU's static alignment has ended).
        ft_seed: the F/T sensors' noise seed: the options' ``seed``.
        imu_seed: the IMU's noise seed: the options' ``seed`` too (the two
            draw from different Philox streams).
    """

    period: float
    plant_step: float
    sample_offset: float
    estimator_offset: float
    attitude_start_time: float
    ft_seed: int
    imu_seed: int


def run_timing(options: HumanoidLoopOptions, period: float) -> RunTiming:
    """The RunTiming of ``options`` (of any subclass) run at the control
    ``period`` (s) on the plant of ``options.plant``.

    Raises:
        OptionsError: when the control period is not a multiple of the
            plant's step (the samples would not fall between plant steps).
    """
    step = options.plant.time_step
    steps = period / step
    if round(steps) < 1 or not math.isclose(steps, round(steps), rel_tol=1e-9):
        raise OptionsError(
            f"plant time_step {step:g} s: the control period {period:g} s must "
            "be a multiple of it"
        )
    return RunTiming(
        period=period,
        plant_step=step,
        sample_offset=sample_offset(period, step),
        estimator_offset=period - 0.25 * step,
        attitude_start_time=standing_time(options),
        ft_seed=int(options.seed),
        imu_seed=int(options.seed),
    )
