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
tick's pelvis-to-CoM offset, one or two passes reach 0.1 mm.

The pattern knows only the *nominal* robot (its robot file without the
simulated model error: trunk CoM offset, payload).
"""

import functools

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from zmpwalk.models.humanoid_posture import WalkingPostureSolver, posture_com_height
from zmpwalk.models.level_pelvis_com import LevelPelvisCom
from zmpwalk.models.robot_file import SIDES


class HumanoidCentroidalIk:
    """Leg angles for a requested CoM and feet, on a kinematic copy of the model.

    Args:
        robot: the robot file (RobotFile, built-in name or path) of the model
            the pattern assumes (nominal).
        tolerance: m, CoM error at which the pelvis iteration stops.
        max_iterations: pelvis iterations per solve.
    """

    def __init__(self, robot="humanoid", tolerance=1e-4, max_iterations=10):
        self._posture = WalkingPostureSolver(robot)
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
        self._pelvis_gain = None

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
        """(CoM height, q_legs, X_WPelvis) of the walking posture at the
        robot file's CoM height, solved once."""
        com_height = posture_com_height(self.robot_file)
        return (com_height, *self.walking_posture(com_height))

    def initial_com_offset(self) -> np.ndarray:
        """m, CoM minus pelvis position in the walking posture: a first
        guess for ``Solve``."""
        com_height, _, X_WPelvis = self._standing
        return np.array([0.0, 0.0, com_height]) - X_WPelvis.translation()

    def _legs(self, p_PelvisFoot, side, guess):
        return self.chains[side].solve(p_PelvisFoot, q_guess=guess)

    def pelvis_gain(self) -> np.ndarray:
        """(3, 3) the inverse of d p_WCom / d p_WPelvis with the feet held,
        at the walking posture (central differences, 0.1 mm): the pelvis
        step that cancels a CoM error to first order (solved once).

        The plain fixed point (a unit gain) leaves the legs' share of the
        error after each pass, about a fifth on the built-in humanoid; this
        gain leaves only the derivative's change along the walk."""
        if self._pelvis_gain is None:
            _, q_legs, X_WPelvis = self._standing
            p_WPelvis0 = X_WPelvis.translation()
            step = 1e-4
            p_WPelvis = p_WPelvis0 + np.vstack([step * np.eye(3), -step * np.eye(3)])
            q = np.empty((6, 12))
            for i, side in enumerate(SIDES):
                p_WFoot = (
                    p_WPelvis0
                    + self.chains[side].forward(q_legs[None, 6 * i : 6 * i + 6])[
                        0, :3, 3
                    ]
                )
                q[:, 6 * i : 6 * i + 6] = self._legs(
                    p_WFoot - p_WPelvis, side, q_legs[6 * i : 6 * i + 6]
                )
            com = self._com.Calc(q, p_WPelvis)
            self._pelvis_gain = np.linalg.inv((com[:3] - com[3:]).T / (2 * step))
        return self._pelvis_gain

    def SolveBatch(self, p_WCom, p_WFeet, tolerance=1e-9, q_guess=None) -> np.ndarray:
        """The model's positions q (M, num_positions) putting its CoM at
        p_WCom (M, 3) and the foot frames at p_WFeet {"right": (M, 3), ...},
        pelvis level, to ``tolerance`` (m): the fixed point of ``Solve``
        with the pelvis step ``pelvis_gain`` times the CoM error, run on
        all samples at once (the leg IK and the CoM, ``LevelPelvisCom``,
        vectorised).

        Args:
            q_guess: positions (M, num_positions) to start from, e.g. the
                solution for a nearby CoM (the last pass of the multibody
                correction); the walking posture's offset if None.
        """
        p_WCom = np.asarray(p_WCom, dtype=float)
        samples = len(p_WCom)
        gain = self.pelvis_gain().T
        pelvis = slice(self._pelvis_start + 4, self._pelvis_start + 7)
        legs = {s: self._leg_starts[6 * i : 6 * i + 6] for i, s in enumerate(SIDES)}
        if q_guess is None:
            q = np.tile(self.positions, (samples, 1))
            p_WPelvis = p_WCom - self.initial_com_offset()
            for side in SIDES:
                q[:, legs[side]] = self._guess[side]
        else:
            q = np.array(q_guess, dtype=float)
            p_WPelvis = q[:, pelvis].copy()
            p_WPelvis += (
                p_WCom - self._com.Calc(q[:, self._leg_starts], p_WPelvis)
            ) @ gain
        todo = np.arange(samples)
        for _ in range(self.max_iterations):
            for side in SIDES:
                p_PelvisFoot = np.asarray(p_WFeet[side])[todo] - p_WPelvis[todo]
                q[np.ix_(todo, legs[side])] = self._legs(
                    p_PelvisFoot, side, q[np.ix_(todo, legs[side])]
                )
            q[todo, pelvis] = p_WPelvis[todo]
            q_legs = q[np.ix_(todo, self._leg_starts)]
            error = p_WCom[todo] - self._com.Calc(q_legs, p_WPelvis[todo])
            p_WPelvis[todo] += error @ gain
            todo = todo[np.max(np.abs(error), axis=1) >= tolerance]
            if len(todo) == 0:
                return q
        raise RuntimeError(
            f"whole-body IK: the CoM of {len(todo)} samples did not converge "
            f"to {tolerance} m in {self.max_iterations} passes"
        )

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
        q_legs = q[:, self._leg_starts]
        p_WCom = self._com.Calc(q_legs, q[:, pelvis])
        momentum = self._com.CalcMomentum(
            q_legs, v[:, legs], q[:, pelvis], v[:, floating + 3 : floating + 6]
        )
        return p_WCom, momentum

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
