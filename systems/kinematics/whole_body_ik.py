"""Whole-body pattern to joints: CoM and feet trajectories to 12 leg angles.

The CoM pattern (x, y at the constant height z_c, from any generator) and
the two feet (SwingFootTrajectory, flat and facing +x) are turned into the
humanoid's leg angles with each leg's IK (``models.leg_chain``) around a
level pelvis. The pelvis is placed so that the *model's* whole-body CoM, legs
included, lands on the request: a fixed-point iteration
p_pelvis <- p_pelvis + (p_com_request - p_com(q(p_pelvis))) on a kinematic
copy of the model, as the walking posture (``models.humanoid_posture``) does.
The pelvis and trunk carry most of the mass (71% on the built-in humanoid),
so each pass shrinks the error by the legs' share; starting from the last
tick's pelvis-to-CoM offset, one or two passes reach 0.1 mm. A whole planned
walk is solved at once (``SolveBatch``) by Newton's method on the same
equations, pelvis and legs together, with the CoM and its Jacobian from the
legs' frames (``models.level_pelvis_com``): four steps from the walking
posture, two or three from a nearby solution.

The pattern knows only the *nominal* robot (its robot file without the
simulated model error: trunk CoM offset, payload).
"""

import functools

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from zmpwalk.models.humanoid_posture import WalkingPostureSolver, posture_com_height
from zmpwalk.models.leg_chain import damped_step
from zmpwalk.models.level_pelvis_com import LevelPelvisCom
from zmpwalk.models.robot_file import SIDES


class HumanoidCentroidalIk:
    """Leg angles for a requested CoM and feet, on a kinematic copy of the model.

    Args:
        robot: the robot file (RobotFile, built-in name or path) of the model
            the pattern assumes (nominal).
        tolerance: m, CoM error at which the pelvis iteration stops.
        max_iterations: pelvis iterations per solve.
        standing: (CoM height m, q_legs, X_WPelvis), the walking posture
            the solves start from (``initial_com_offset``), if it is already
            solved; else it is solved at the robot file's CoM height with
            the feet 0.19 m apart.
    """

    def __init__(
        self, robot="humanoid", tolerance=1e-4, max_iterations=10, standing=None
    ):
        self._posture = WalkingPostureSolver(robot)
        self._given_standing = standing
        self.robot_file = self._posture.robot
        self.plant, self.robot = self._posture.plant, self._posture.handles
        self.chains = self._posture.chains
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        # Position layout: [quaternion wxyz, p_WPelvis] at the floating
        # joint's start, the joints elsewhere.
        floating = self.robot.floating_joint
        self._pelvis_start = floating.position_start()
        self._leg_starts = [j.position_start() for j in self.robot.leg_joints]
        context = self.plant.CreateDefaultContext()
        for joint, q in zip(self.robot.held_joints, self.robot.held_positions):
            joint.set_angle(context, q)
        self.positions = self.plant.GetPositions(context)
        self.positions[self._pelvis_start : self._pelvis_start + 7] = [
            1,
            0,
            0,
            0,
            0,
            0,
            0,
        ]
        self._guess = {s: self._posture.guess[s] for s in SIDES}
        self._com = LevelPelvisCom(self.plant, self.robot, self.chains, self.positions)

    def CreateScratchContext(self):
        return self.plant.CreateDefaultContext()

    def walking_posture(self, com_height=None, foot_separation=0.19):
        """(q_legs, X_WPelvis) of the nominal robot's walking posture
        (``models.humanoid_posture``), at the robot file's CoM height if
        None."""
        if com_height is None:
            com_height = posture_com_height(self.robot_file)
        return self._posture.solve(com_height, foot_separation)

    @functools.cached_property
    def _standing(self):
        """(CoM height, q_legs, X_WPelvis) of the walking posture: the one
        given, or the robot file's CoM height's, solved once."""
        if self._given_standing is not None:
            return self._given_standing
        com_height = posture_com_height(self.robot_file)
        return (com_height, *self.walking_posture(com_height))

    def initial_com_offset(self) -> np.ndarray:
        """m, CoM minus pelvis position in the walking posture: a first
        guess for ``Solve``."""
        com_height, _, X_WPelvis = self._standing
        return np.array([0.0, 0.0, com_height]) - X_WPelvis.translation()

    def _legs(self, p_PelvisFoot, side, guess):
        return self.chains[side].solve(p_PelvisFoot, q_guess=guess)

    def SolveBatch(
        self, p_WCom, p_WFeet, tolerance=1e-9, q_guess=None, foot_tolerance=1e-10
    ) -> np.ndarray:
        """The model's positions q (M, num_positions) putting its CoM at
        p_WCom (M, 3) within ``tolerance`` (m) and the foot frames at
        p_WFeet {"right": (M, 3), ...}, flat, within ``foot_tolerance`` (m,
        rad), pelvis level.

        The same solution as ``Solve``'s fixed point, by Newton's method on
        the pelvis position and both legs' angles together, all samples at
        once: each leg's step is its damped IK step (``damped_step``) less
        the part the pelvis step dp takes, dq = J^-1 (e_foot - [0; dp]), and
        dp makes the CoM's linearized error vanish, (1 - sum C J^-1 [0; 1])
        dp = e_com - sum C J^-1 e_foot, with C the CoM's Jacobian in the
        leg's angles (``LevelPelvisCom.com_jacobian``).

        Args:
            q_guess: positions (M, num_positions) to start from, e.g. the
                solution for a nearby CoM (the last pass of the multibody
                correction); the walking posture's offset if None.
        """
        p_WCom = np.asarray(p_WCom, dtype=float)
        samples = len(p_WCom)
        pelvis = slice(self._pelvis_start + 4, self._pelvis_start + 7)
        legs = {s: self._leg_starts[6 * i : 6 * i + 6] for i, s in enumerate(SIDES)}
        if q_guess is None:
            q = np.tile(self.positions, (samples, 1))
            q[:, pelvis] = p_WCom - self.initial_com_offset()
            for side in SIDES:
                q[:, legs[side]] = self._guess[side]
        else:
            q = np.array(q_guess, dtype=float)
        todo = np.arange(samples)
        flat = np.broadcast_to(np.eye(3), (samples, 3, 3))
        lift = np.zeros((6, 3))
        lift[3:] = np.eye(3)  # a pelvis step dp moves the sole by -dp
        for _ in range(self.max_iterations):
            p_WPelvis = q[todo, pelvis]
            poses = self._com.leg_poses(q[np.ix_(todo, self._leg_starts)])
            e_com = p_WCom[todo] - p_WPelvis - self._com.com_in_pelvis(poses)
            e_feet = {
                side: self.chains[side].pose_error(
                    poses[side],
                    np.asarray(p_WFeet[side])[todo] - p_WPelvis,
                    flat[: len(todo)],
                )
                for side in SIDES
            }
            going = np.abs(e_com).max(axis=1) >= tolerance
            for e in e_feet.values():
                going |= np.abs(e).max(axis=1) >= foot_tolerance
            if not going.any():
                self._check_limits(q)
                return q
            todo, poses = todo[going], {s: p.rows(going) for s, p in poses.items()}
            C = self._com.com_jacobian(poses)
            A, b = np.broadcast_to(np.eye(3), (len(todo), 3, 3)), e_com[going]
            steps = {}
            for side in SIDES:
                rhs = np.concatenate(
                    [
                        e_feet[side][going][:, :, None],
                        np.broadcast_to(lift, (len(todo), 6, 3)),
                    ],
                    axis=2,
                )
                steps[side] = damped_step(self.chains[side].jacobian(poses[side]), rhs)
                A = A - C[side] @ steps[side][:, :, 1:]
                b = b - (C[side] @ steps[side][:, :, :1])[:, :, 0]
            dp = np.linalg.solve(A, b[:, :, None])
            q[todo, pelvis] += dp[:, :, 0]
            for side in SIDES:
                dq = (steps[side][:, :, :1] - steps[side][:, :, 1:] @ dp)[:, :, 0]
                q[np.ix_(todo, legs[side])] += dq[:, self.chains[side].role_to_chain]
        raise RuntimeError(
            f"whole-body IK: {len(todo)} samples did not converge to {tolerance} m "
            f"in {self.max_iterations} Newton steps"
        )

    def _check_limits(self, q) -> None:
        for i, side in enumerate(SIDES):
            self.chains[side].check_limits(q[:, self._leg_starts[6 * i : 6 * i + 6]])

    def CalcComAndMomentum(self, motion):
        """(p_WCom (M, 3), the spatial momentum [L_O, P] (M, 6) about the
        world origin, world axes) of a motion of ``self.plant`` with the
        pelvis level and the other joints as ``SolveBatch`` leaves them,
        vectorised (``LevelPelvisCom``).

        Raises:
            ValueError: a motion that turns the pelvis or moves other joints.
        """
        q, v = motion.q, motion.v
        fixed = np.ones(len(self.positions), dtype=bool)
        fixed[self._leg_starts] = False
        fixed[self._pelvis_start + 4 : self._pelvis_start + 7] = False
        if np.any(q[:, fixed] != self.positions[fixed]):
            raise ValueError("the motion turns the pelvis or moves other joints")
        floating = self.robot.floating_joint.velocity_start()
        legs = [j.velocity_start() for j in self.robot.leg_joints]
        pelvis = slice(self._pelvis_start + 4, self._pelvis_start + 7)
        return self._com.CalcComAndMomentum(
            q[:, self._leg_starts],
            v[:, legs],
            q[:, pelvis],
            v[:, floating + 3 : floating + 6],
        )

    def Solve(self, context, p_WCom, p_WFeet, p_PelvisCom_guess, q_guess=None):
        """Leg angles putting the model's CoM at p_WCom (3) and the foot frames
        at p_WFeet {"right": [x, y, z], "left": ...} (flat), pelvis level.

        Args:
            context: a scratch context of ``self.plant``.
            p_PelvisCom_guess: expected CoM minus pelvis position (m, 3).
            q_guess: the leg angles (12) the IK starts from, e.g. the last
                tick's; the walking posture's if None.

        Returns:
            (q_legs (12), p_WPelvis (3), CoM error (3), m).
        """
        p_WCom = np.asarray(p_WCom, dtype=float)
        p_WPelvis = p_WCom - p_PelvisCom_guess
        q = np.empty(12)
        for _ in range(self.max_iterations):
            for i, side in enumerate(SIDES):
                p_PelvisFoot = np.asarray(p_WFeet[side], dtype=float) - p_WPelvis
                guess = (
                    self._guess[side] if q_guess is None else q_guess[6 * i : 6 * i + 6]
                )
                q[6 * i : 6 * i + 6] = self._legs(p_PelvisFoot[None], side, guess)[0]
            x = self.positions
            x[self._pelvis_start + 4 : self._pelvis_start + 7] = p_WPelvis
            x[self._leg_starts] = q
            self.plant.SetPositions(context, x)
            error = p_WCom - self.plant.CalcCenterOfMassPositionInWorld(context)
            if np.max(np.abs(error)) < self.tolerance:
                break
            p_WPelvis = p_WPelvis + error
        return q, p_WPelvis, error


class HumanoidPattern(LeafSystem):
    """CoM and feet references to the 12 leg joints' desired state.

    A periodic discrete system: at each tick it reads the CoM request
    [x, y, z] (m) and the two feet [x, y, z] (foot frames, flat), solves
    HumanoidCentroidalIk and stores q_d with the backward-difference rate
    v_d = (q_d - q_d_previous) / period.

    .. pydrake_system::

        name: HumanoidPattern
        input_ports:
        - com_ref
        - right_foot
        - left_foot
        output_ports:
        - desired_state
        - pelvis_position

    ``desired_state`` is [q_d (12), v_d (12)] in leg_joints order (LEG_ROLES
    per leg; rad, rad/s), for the leg motors' desired-state port.
    ``pelvis_position`` is the pelvis placement the IK chose (m).

    Args:
        period: s, update period (the control rate).
        initial_q: 12 leg angles (rad) the output starts from (the robot's
            initial posture), so the state is valid before the first tick.
        initial_p_PelvisCom: m, initial CoM minus pelvis position.
        robot: the nominal robot file the pattern assumes.
    """

    def __init__(self, period, initial_q, initial_p_PelvisCom, robot="humanoid"):
        super().__init__()
        self._period = period
        self._ik = HumanoidCentroidalIk(robot)
        self._com_port = self.DeclareVectorInputPort("com_ref", 3)
        self._foot_ports = {
            side: self.DeclareVectorInputPort(f"{side}_foot", 3) for side in SIDES
        }
        initial = np.concatenate([initial_q, np.zeros(12)])
        self._state = self.DeclareDiscreteState(initial)
        # [p_WPelvis (3), p_PelvisCom (3)]
        offset = np.asarray(initial_p_PelvisCom, dtype=float)
        self._pelvis_state = self.DeclareDiscreteState(
            np.concatenate([-offset, offset])
        )
        self._desired_state_port = self.DeclareStateOutputPort(
            "desired_state", self._state
        )
        self._pelvis_port = self.DeclareVectorOutputPort(
            "pelvis_position",
            3,
            lambda context, output: output.SetFromVector(
                context.get_discrete_state(self._pelvis_state).value()[:3]
            ),
            prerequisites_of_calc={self.xd_ticket()},
        )
        self._scratch = self.DeclareCacheEntry(
            "ik_scratch_context",
            ValueProducer(
                allocate=lambda: AbstractValue.Make(self._ik.CreateScratchContext()),
                calc=lambda context, value: None,
            ),
            {self.nothing_ticket()},
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)

    def get_com_ref_input_port(self):
        return self._com_port

    def get_foot_input_port(self, side):
        return self._foot_ports[side]

    def get_desired_state_output_port(self):
        return self._desired_state_port

    def get_pelvis_position_output_port(self):
        return self._pelvis_port

    def _Update(self, context, discrete_state):
        p_WCom = self._com_port.Eval(context)
        feet = {side: port.Eval(context) for side, port in self._foot_ports.items()}
        pelvis = context.get_discrete_state(self._pelvis_state).value()
        state = discrete_state.get_mutable_vector(self._state).get_mutable_value()
        q_previous = state[:12].copy()
        q, p_WPelvis, _ = self._ik.Solve(
            self._scratch.Eval(context), p_WCom, feet, pelvis[3:], q_previous
        )
        state[:12] = q
        state[12:] = (q - q_previous) / self._period
        new_pelvis = discrete_state.get_mutable_vector(self._pelvis_state)
        new_pelvis.SetFromVector(np.concatenate([p_WPelvis, p_WCom - p_WPelvis]))
