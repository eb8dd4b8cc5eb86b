"""Swing-foot trajectory from the contact schedule.

In single support the swing foot moves from its lift-off point to its landing
point. Along the ground it follows the quintic blend
``b(s) = 10 s^3 - 15 s^4 + 6 s^5`` of the phase progress s in [0, 1]; its
height above the ground is the bump ``h(s) = 64 s^3 (1 - s)^3`` scaled to the
clearance. Both have zero first and second derivatives at s = 0 and s = 1, so
the foot leaves and lands with zero velocity and zero acceleration, and h
peaks at exactly 1 at mid-swing (s = 1/2). Outside single support, and for the
stance foot always, each foot rests on the ground where the schedule puts it.

Positions are [x, y, z] in the world (m). For the sagittal robot y stays 0
because the scenario's footsteps have y = 0; a 3D humanoid passes through the
same formula.
"""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from zmpwalk.systems.planning.contact_schedule import (
    CONTACT_SCHEDULE_SIZE,
    SINGLE,
    ContactScheduleVector,
)

DEFAULT_CLEARANCE = 0.04  # m, peak sole height above the ground in a swing.


def _profile(s: float) -> tuple[float, float]:
    """Blend b(s) and bump h(s) of a scalar progress (clipped), allocation-free."""
    s = min(max(s, 0.0), 1.0)
    r = 1.0 - s
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s), 64.0 * s * s * s * r * r * r


def swing_foot_position(start, goal, progress, clearance=DEFAULT_CLEARANCE):
    """The swing foot's position and its rate with respect to the progress.

    Args:
        start: lift-off point [x, y] on the ground (m).
        goal: landing point [x, y] on the ground (m).
        progress: phase progress s in [0, 1] (scalar or array; clipped).
        clearance: sole height above the ground at s = 1/2 (m).

    Returns:
        (position, velocity_scale): [x, y, z] (m) and d[x, y, z]/ds (m), each
        of shape progress.shape + (3,). The velocity in m/s is velocity_scale
        divided by the phase duration.
    """
    start = np.asarray(start, dtype=float)[:2]
    goal = np.asarray(goal, dtype=float)[:2]
    s = np.clip(np.asarray(progress, dtype=float), 0.0, 1.0)
    r = 1.0 - s
    blend = s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
    blend_rate = 30.0 * s**2 * r**2
    bump = 64.0 * s**3 * r**3
    bump_rate = 192.0 * s**2 * r**2 * (r - s)
    step = goal - start
    position = np.concatenate(
        [start + step * blend[..., None], (clearance * bump)[..., None]], axis=-1
    )
    velocity_scale = np.concatenate(
        [step * blend_rate[..., None], (clearance * bump_rate)[..., None]], axis=-1
    )
    return position, velocity_scale


def sample_feet(schedule, t, clearance=DEFAULT_CLEARANCE, foot_height=0.0):
    """Both feet's positions at the sample times ``t`` of a whole walk.

    Vectorised over the samples of each phase; the same formula as
    ``SwingFootTrajectory`` evaluates tick by tick.

    Args:
        schedule: the ContactSchedule of the walk.
        t: sample times (s), shape (M,).
        clearance: peak sole height above the ground in a swing (m).
        foot_height: height of the output point above the sole (m).

    Returns:
        {"left": (M, 3), "right": (M, 3)} positions in the world (m).
    """
    t = np.asarray(t, dtype=float)
    feet = {side: np.empty((len(t), 3)) for side in ("left", "right")}
    for phase, rows in schedule.phase_rows(t):
        for side, p_WFoot in feet.items():
            p_WFoot[rows, :2] = phase.left if side == "left" else phase.right
            p_WFoot[rows, 2] = foot_height
        if phase.kind == SINGLE:
            progress = (t[rows] - phase.t_start) / phase.duration
            position, _ = swing_foot_position(
                phase.swing_start, phase.swing_goal, progress, clearance
            )
            position[:, 2] += foot_height
            feet[phase.swing][rows] = position
    return feet


class SwingFootTrajectory(LeafSystem):
    """Desired foot positions of a walk: swing trajectory and resting feet.

    Everything comes from the ``contact_schedule`` port: the phase, its
    progress, the swing side with its lift-off and landing points, and where
    the resting feet are. The system has no state.

    .. pydrake_system::

        name: SwingFootTrajectory
        input_ports:
        - contact_schedule
        output_ports:
        - left_foot
        - right_foot

    ``contact_schedule`` is a ContactScheduleVector. ``left_foot`` and
    ``right_foot`` are [x, y, z] of the chosen foot point in the world (m).

    Args:
        clearance: peak sole height above the ground in a swing (m).
        foot_height: height of the output point above the sole (m): 0 for
            the sole point, ``planar10.ANKLE_HEIGHT`` for planar10's ankle axis.
    """

    def __init__(self, clearance: float = DEFAULT_CLEARANCE, foot_height: float = 0.0):
        super().__init__()
        self._clearance = float(clearance)
        self._foot_height = float(foot_height)
        self._schedule_port = self.DeclareVectorInputPort(
            "contact_schedule", CONTACT_SCHEDULE_SIZE
        )
        ticket = {self._schedule_port.ticket()}
        self._left_port = self.DeclareVectorOutputPort(
            "left_foot",
            BasicVector(3),
            self.CalcLeftFoot,
            prerequisites_of_calc=ticket,
        )
        self._right_port = self.DeclareVectorOutputPort(
            "right_foot",
            BasicVector(3),
            self.CalcRightFoot,
            prerequisites_of_calc=ticket,
        )

    def get_contact_schedule_input_port(self):
        return self._schedule_port

    def get_left_foot_output_port(self):
        return self._left_port

    def get_right_foot_output_port(self):
        return self._right_port

    def CalcLeftFoot(self, context, output):
        self._CalcFoot(context, output.get_mutable_value(), is_left=True)

    def CalcRightFoot(self, context, output):
        self._CalcFoot(context, output.get_mutable_value(), is_left=False)

    def _CalcFoot(self, context, p_WFoot, is_left):
        schedule = ContactScheduleVector(self._schedule_port.Eval(context))
        swinging = (
            int(round(schedule.phase)) == SINGLE
            and (schedule.swing_is_left > 0.5) == is_left
        )
        if swinging:
            blend, bump = _profile(schedule.phase_progress)
            x0, y0 = schedule.swing_start_x, schedule.swing_start_y
            x1, y1 = schedule.swing_goal_x, schedule.swing_goal_y
            p_WFoot[0] = x0 + (x1 - x0) * blend
            p_WFoot[1] = y0 + (y1 - y0) * blend
            p_WFoot[2] = self._foot_height + self._clearance * bump
        elif is_left:
            p_WFoot[0] = schedule.left_foot_x
            p_WFoot[1] = schedule.left_foot_y
            p_WFoot[2] = self._foot_height
        else:
            p_WFoot[0] = schedule.right_foot_x
            p_WFoot[1] = schedule.right_foot_y
            p_WFoot[2] = self._foot_height
