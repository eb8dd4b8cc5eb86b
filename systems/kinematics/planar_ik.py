"""Inverse kinematics of planar10 by task priority: Shibuya et al. eqs. 2-3.

Eq. 2 solves the CoG (and trunk attitude) task and then the swing foot's in
its null space (``zmpwalk.systems.kinematics.prioritized_ik``). Here it runs at position
level: each Newton step applies eq. 2 to the task errors, and a few steps per
tick, warm-started from the last solution, bring the errors to zero.

Tasks, in the world x-z plane (rows in m and rad):
  - CoG [x, z] and trunk pitch. The trunk pitch is the base joint's angle, so
    its Jacobian row is a unit row.
  - each foot: [x, z] of its sole point S, on the sole directly below the
    ankle axis (ANKLE_HEIGHT under the foot frame), and the foot pitch. S is
    on the ground (z = 0) when the foot is flat on it.

Priorities. The paper's joint angles start at the stance foot, so eq. 2 can
never move it. With a floating base that has to be said, so the levels are
  0. feet on the ground (``feet_down``): hard constraints,
  1. CoG and trunk pitch (the paper's x_c),
  2. feet in the air: the swing foot (the paper's x_t).
In single support each level has 3 rows; in double support both feet are
level 0 and the CoG and trunk take the last 3 degrees of freedom. With 9
coordinates (base x, z, pitch, six joints) and 9 rows a reachable target is
met exactly; out of reach the priorities decide what gives: the swing foot
first, then the CoG and trunk, never a foot on the ground (putting the stance
foot beside the CoG on level 1 would let it slide to help the CoG).

Out of reach and near singularities, besides the damping of eq. 2: joints stop
``joint_limit_margin`` inside the plant's limits and the step is solved again
without them (the knee never straightens fully: at 0 no first-order motion
could bend it again); a level's error is cut to ``max_error`` before its step
(Gauss-Newton overshoots a far target and cycles); each level's step is cut
to ``max_step``. The iteration then converges to the least-squares point of
the unmet level, the higher levels met, and reports the miss; no NaN.

Velocities: v = eq. 2 applied to the task rates, with the Jacobian of the last
Newton step (one small step old: about 2e-4 m/s or rad/s of task rate).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import Context

from zmpwalk.models.planar10 import (
    ANKLE_HEIGHT,
    FOOT_BODIES,
    JOINT_NAMES,
    Planar10,
    standing_posture,
)
from zmpwalk.systems.kinematics.prioritized_ik import (
    PrioritizedFactors,
    prioritized_solve,
)

# The sole point S in the foot frame F: on the sole, below the ankle axis.
p_FS = np.array([0.0, 0.0, -ANKLE_HEIGHT])
# Rows of the 9-vector of tasks.
COM, TRUNK_PITCH, LEFT_FOOT, RIGHT_FOOT = (
    slice(0, 2),
    slice(2, 3),
    slice(3, 6),
    slice(6, 9),
)
# Which of the position task's rows [x, z] follow the waist, per task_point.
_WAIST_ROWS = {"com": (False, False), "waist": (True, True), "com_x": (False, True)}


@dataclasses.dataclass
class PlanarIkTargets:
    """Task references in the world x-z plane, and their rates.

    Args:
        com: CoG [x, z] (m).
        trunk_pitch: trunk pitch (rad), about world -y (positive leans back).
        left_foot, right_foot: [x, z] of the sole point S (m) and foot pitch
            (rad).
        left_down, right_down: the foot is on the ground: a hard constraint.
        com_v, trunk_pitch_v, left_foot_v, right_foot_v: rates of the above
            (m/s, rad/s) for the velocity solution; zero if None.
    """

    com: np.ndarray
    trunk_pitch: float
    left_foot: np.ndarray
    right_foot: np.ndarray
    left_down: bool = True
    right_down: bool = True
    com_v: np.ndarray | None = None
    trunk_pitch_v: float = 0.0
    left_foot_v: np.ndarray | None = None
    right_foot_v: np.ndarray | None = None

    def task_vector(self) -> np.ndarray:
        return np.concatenate(
            [self.com, [self.trunk_pitch], self.left_foot, self.right_foot]
        ).astype(float)

    def rate_vector(self) -> np.ndarray:
        def rate(value, n):
            return np.zeros(n) if value is None else value

        return np.concatenate(
            [
                rate(self.com_v, 2),
                [self.trunk_pitch_v],
                rate(self.left_foot_v, 3),
                rate(self.right_foot_v, 3),
            ]
        ).astype(float)


@dataclasses.dataclass
class PlanarIkOptions:
    """Settings of the Newton iteration.

    Args:
        max_iterations: Newton steps at most per solve.
        tolerance: stop once every task error is below it (m, rad).
        singular_threshold: epsilon, where damping starts (m or rad per unit
            of q).
        max_damping: lambda_max, damping at a singular value of zero.
        step_tolerance: stop once no coordinate moves by more than this in a
            step (m, rad): the least-squares point of a target out of reach.
        max_error: a level's task error is cut to this before its step (m,
            rad): Gauss-Newton on a far target overshoots.
        max_step: largest change of any coordinate per step (m, rad).
        joint_limit_margin: how far inside the plant's joint limits joints stop
            (rad).
        task_point: what the first-priority position task [x, z] places:
            ``com``, the whole-body CoG; ``waist``, the hip-axis point of the
            base (Shibuya Sec. V sets the LIPM/LPM CoG at the waist); or
            ``com_x``, the CoG's x at the waist's height (the pendulum's
            horizontal dynamics are the whole body's, its constant height the
            waist's, which a CoG at z_s may not reach).
    """

    max_iterations: int = 50
    tolerance: float = 1e-8
    singular_threshold: float = 0.01
    max_damping: float = 0.01
    step_tolerance: float = 1e-9
    max_error: float = 0.05
    max_step: float = 0.2
    joint_limit_margin: float = 0.02
    task_point: str = "com"


@dataclasses.dataclass
class PlanarIkSolution:
    """Args: q, v: plant positions and velocities (9 each, m and rad);
    residual: largest task error (m, rad); iterations: Newton steps taken;
    errors: the 9 task errors, reference minus achieved (m, rad)."""

    q: np.ndarray
    v: np.ndarray
    residual: float
    iterations: int
    errors: np.ndarray


class PlanarIkSolver:
    """The prioritised IK of one planar10 in ``plant``; holds no mutable state.

    Args:
        plant: a finalized plant holding planar10 (its positions: base x, z,
            pitch, then the joints; v = q' for this plant).
        robot: its handles; looked up by name if None (one robot per plant).
        options: iteration settings.
    """

    def __init__(
        self,
        plant: MultibodyPlant,
        robot: Planar10 | None = None,
        options: PlanarIkOptions | None = None,
    ):
        self.plant = plant
        self.options = options or PlanarIkOptions()
        if robot is None:
            base_joint = plant.GetJointByName("planar_base")
            feet = [plant.GetBodyByName(name) for name in FOOT_BODIES]
            joints = [plant.GetJointByName(name) for name in JOINT_NAMES]
        else:
            base_joint = robot.floating_joint
            feet = [robot.sole["left"], robot.sole["right"]]
            joints = robot.leg_joints
        if plant.num_positions() != 9 or plant.num_velocities() != 9:
            raise ValueError("PlanarIkSolver needs a plant with planar10 alone")
        self._feet = feet
        self._foot_frames = [foot.body_frame() for foot in feet]
        self._world = plant.world_frame()
        self._base_start = base_joint.position_start()
        self._pitch_index = self._base_start + 2
        task_point = self.options.task_point
        if task_point not in _WAIST_ROWS:
            raise ValueError(
                f"task_point must be 'com', 'waist' or 'com_x', got '{task_point}'"
            )
        self._waist_rows = np.array(_WAIST_ROWS[task_point])
        self.joint_position_indices = np.array([j.position_start() for j in joints])
        self.joint_velocity_indices = np.array([j.velocity_start() for j in joints])
        margin = self.options.joint_limit_margin
        lower = plant.GetPositionLowerLimits()
        upper = plant.GetPositionUpperLimits()
        self._lower = np.where(np.isfinite(lower), lower + margin, -np.inf)
        self._upper = np.where(np.isfinite(upper), upper - margin, np.inf)

    def default_guess(self) -> np.ndarray:
        """Standing at a 0.55 m waist height, feet together at x = 0."""
        posture = standing_posture(0.55, 0.0, 0.0)
        q = np.zeros(9)
        base = [posture.base_x, posture.base_z, posture.base_pitch]
        q[self._base_start : self._base_start + 3] = base
        q[self.joint_position_indices] = posture.joint_angles
        return q

    def centered_guess(self, context: Context, x_ref, q_guess) -> np.ndarray:
        """q_guess translated in x and z so that its soles' mean sits on the
        references' (a cold start far from the guess then needs no long walk
        of the base in max_step pieces)."""
        x = self.task_values(context, q_guess)
        shift = 0.5 * (x_ref[[3, 4]] + x_ref[[6, 7]] - x[[3, 4]] - x[[6, 7]])
        q = np.array(q_guess, dtype=float)
        q[self._base_start : self._base_start + 2] += shift
        return q

    def levels(self, left_down: bool, right_down: bool):
        """Task rows by priority: feet down, CoG and trunk, feet up."""
        feet = ((np.arange(3, 6), left_down), (np.arange(6, 9), right_down))
        down = [rows for rows, is_down in feet if is_down]
        up = [rows for rows, is_down in feet if not is_down]
        return [
            np.concatenate(down) if down else np.arange(0),
            np.arange(0, 3),
            np.concatenate(up) if up else np.arange(0),
        ]

    def task_values(self, context: Context, q: np.ndarray) -> np.ndarray:
        """Sets q in ``context``; returns the task values x(q) (9; m, rad)."""
        plant = self.plant
        plant.SetPositions(context, q)
        x = np.empty(9)
        x[COM] = np.where(
            self._waist_rows,
            q[self._base_start : self._base_start + 2],
            plant.CalcCenterOfMassPositionInWorld(context)[::2],
        )
        x[2] = q[self._pitch_index]
        for rows, foot in zip((LEFT_FOOT, RIGHT_FOOT), self._feet):
            X_WF = plant.EvalBodyPoseInWorld(context, foot).GetAsMatrix34()
            p_WS = X_WF[:, 3] + X_WF[:, :3] @ p_FS
            x[rows.start : rows.start + 2] = p_WS[::2]
            # The pitch turns about -y: R = Ry(-pitch).
            x[rows.stop - 1] = np.arctan2(-X_WF[0, 2], X_WF[0, 0])
        return x

    def task_jacobian(self, context: Context) -> np.ndarray:
        """dx/dq (9 x 9) at the positions in ``context``."""
        plant, world = self.plant, self._world
        J = np.zeros((9, 9))
        J[COM] = plant.CalcJacobianCenterOfMassTranslationalVelocity(
            context, JacobianWrtVariable.kQDot, world, world
        )[::2]
        for row in np.flatnonzero(self._waist_rows):
            J[row] = 0.0
            J[row, self._base_start + row] = 1.0
        J[2, self._pitch_index] = 1.0
        for rows, frame in zip((LEFT_FOOT, RIGHT_FOOT), self._foot_frames):
            J_WS = plant.CalcJacobianSpatialVelocity(
                context, JacobianWrtVariable.kQDot, frame, p_FS, world, world
            )
            # Rows vx, vz and -wy (the pitch rate about -y).
            J[rows] = J_WS[[3, 5, 1]]
            J[rows.stop - 1] *= -1.0
        return J

    def evaluate(self, context: Context, q: np.ndarray):
        """Task values x(q) (9) and Jacobian dx/dq (9 x 9), from Drake."""
        x = self.task_values(context, q)
        return x, self.task_jacobian(context)

    def solve(
        self,
        context: Context,
        targets: PlanarIkTargets,
        q_guess: np.ndarray,
        max_iterations: int | None = None,
    ) -> PlanarIkSolution:
        """Newton iteration of eq. 2 from q_guess; ``context`` is scratch.

        Raises:
            ValueError: a target or the guess is not finite.
        """
        levels = self.levels(targets.left_down, targets.right_down)
        return self.solve_vectors(
            context,
            targets.task_vector(),
            targets.rate_vector(),
            levels,
            q_guess,
            max_iterations,
        )

    def solve_vectors(
        self, context, x_ref, x_rate, levels, q_guess, max_iterations=None
    ) -> PlanarIkSolution:
        """``solve`` on task vectors (9: CoG, trunk pitch, feet) and levels."""
        # One sum is NaN or infinite if any entry is.
        if not np.isfinite(x_ref.sum() + x_rate.sum() + q_guess.sum()):
            if np.isfinite(x_ref).all() and np.isfinite(x_rate).all():
                raise ValueError(f"PlanarIk: non-finite guess {q_guess}")
            raise ValueError(f"PlanarIk: non-finite target {x_ref}, rate {x_rate}")
        options = self.options
        if max_iterations is None:
            max_iterations = options.max_iterations
        q = np.minimum(np.maximum(q_guess, self._lower), self._upper)
        x = self.task_values(context, q)
        J = self.task_jacobian(context)
        factors = self._factors(J, levels)
        iteration = 0
        step = np.inf
        while True:
            error = x_ref - x
            error[2::3] = (error[2::3] + np.pi) % (2 * np.pi) - np.pi  # pitches
            residual = float(np.abs(error).max())
            if (
                residual <= options.tolerance
                or step <= options.step_tolerance
                or iteration >= max_iterations
            ):
                break
            if iteration > 0:
                J = self.task_jacobian(context)
                factors = self._factors(J, levels)
            q_next = self._step(q, J, error, levels, factors)
            step = np.abs(q_next - q).max()
            q = q_next
            x = self.task_values(context, q)
            iteration += 1
        # The factors are one step old when the loop ends; that step is small
        # once the positions have converged, so they serve the velocity.
        v = prioritized_solve(factors, x_rate)
        return PlanarIkSolution(q, v, residual, iteration, error)

    def _factors(self, J, levels) -> PrioritizedFactors:
        options = self.options
        return PrioritizedFactors(
            J, levels, options.singular_threshold, options.max_damping
        )

    def _step(self, q, J, error, levels, factors):
        """The next q: eq. 2 on the task errors, inside the joint limits."""
        lower, upper, max_step = self._lower, self._upper, self.options.max_step
        q_next = q + prioritized_solve(factors, error, self.options.max_error, max_step)
        if not ((q_next < lower).any() or (q_next > upper).any()):
            return q_next
        blocked = np.zeros(len(q), dtype=bool)
        locked_step = np.zeros(len(q))
        # A joint that would pass its limit stops on it, and the others solve
        # the tasks again without it (a few rounds at most: one per joint).
        for _ in range(len(q)):
            dq = prioritized_solve(
                factors, error - J @ locked_step, self.options.max_error, max_step
            )
            dq[blocked] = 0.0
            q_next = q + locked_step + dq
            newly = ((q_next < lower) | (q_next > upper)) & ~blocked
            if not newly.any():
                break
            blocked |= newly
            locked_step[newly] = np.clip(q_next[newly], lower[newly], upper[newly])
            locked_step[newly] -= q[newly]
            J_free = J.copy()
            J_free[:, blocked] = 0.0
            factors = self._factors(J_free, levels)
        return np.clip(q_next, lower, upper)


def solve_planar_ik(
    plant: MultibodyPlant,
    context: Context,
    targets: PlanarIkTargets,
    q_guess: np.ndarray,
    options: PlanarIkOptions | None = None,
) -> tuple[np.ndarray, float]:
    """Plant positions q (9) that meet ``targets``, and the largest task error.

    ``context`` is a plant context used as scratch: its positions are
    overwritten. The residual (m, rad) is above ``options.tolerance`` only when
    the targets are out of reach (or the iteration limit was hit).
    """
    solution = PlanarIkSolver(plant, options=options).solve(context, targets, q_guess)
    return solution.q, solution.residual
