"""A torque step on planar10's stance knee, and the window its joint error
is measured over.

The step starts in the middle of a single support and holds to the end of
the walk, on the knee of that support's stance leg (it follows the joint,
not the stance). Its effect on the servo is the stance knee's error over
the rest of that single support, from ``settle`` after the step: the
servo's steady error under the load, as the walk moves on. The window is
the same for a walk without the disturbance, whose error there is the
reference.
"""

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.models.planar10 import JOINT_NAMES
from zmpwalk.systems.planning.contact_schedule import SINGLE


@dataclasses.dataclass
class KneeDisturbance:
    """Args:
    torque: N m, about the knee's axis (0: none).
    step: which single support (0 the first).
    settle: s, the transient after the step left out of the error window.
    """

    torque: float = 0.0
    step: int = 1
    settle: float = 0.1


@dataclasses.dataclass
class KneeWindow:
    """Args:
    joint: the stance knee's name (``planar10.JOINT_NAMES``).
    start: s, when the step starts.
    low, high: s, the window of its steady error.
    """

    joint: str
    start: float
    low: float
    high: float


def StanceKneeWindow(schedule, disturbance: KneeDisturbance) -> KneeWindow:
    """The stance knee and the times of ``disturbance`` in ``schedule``."""
    phase = [p for p in schedule.phases if p.kind == SINGLE][disturbance.step]
    stance = "right" if phase.swing == "left" else "left"
    start = 0.5 * (phase.t_start + phase.t_end)
    return KneeWindow(f"{stance}_knee", start, start + disturbance.settle, phase.t_end)


def AddKneeDisturbance(
    builder: DiagramBuilder,
    plant: MultibodyPlant,
    robot,
    window: KneeWindow,
    torque: float,
    duration: float,
) -> None:
    """Applies ``torque`` (N m) to ``window.joint`` of ``robot`` from
    ``window.start`` to past ``duration`` (s), as a generalized force."""
    knee = robot.leg_joints[JOINT_NAMES.index(window.joint)]
    force = np.zeros((plant.num_velocities(), 2))
    force[knee.velocity_start(), 1] = torque
    step = builder.AddNamedSystem(
        "knee_disturbance",
        TrajectorySource(
            PiecewisePolynomial.ZeroOrderHold(
                [0.0, window.start, duration + 1.0], np.hstack([force, force[:, 1:]])
            )
        ),
    )
    builder.Connect(
        step.get_output_port(), plant.get_applied_generalized_force_input_port()
    )


def stance_knee_error(t, errors, window: KneeWindow) -> float:
    """rad, the mean error of ``window.joint`` over the window, from the
    (len(t), 6) joint errors in JOINT_NAMES order."""
    inside = (t >= window.low) & (t <= window.high)
    return float(np.mean(errors[inside, JOINT_NAMES.index(window.joint)]))
