"""The CoM, its velocity and the DCM estimated from what the robot measures:
the leg encoders, the IMU's trunk attitude and the F/T sensors' ZMP and
foot forces.

1. **Kinematic CoM.** With the loaded feet flat, the nominal model's CoM
   relative to each sole follows from the leg angles in the pelvis frame
   (the pelvis level) turned by the IMU's trunk roll and pitch R:

       p_WCom,kin = sum_s w_s (p_WSole,s + R (c_P - p_PSole,s)),

   w_s the share of foot s in the measured normal force (feet above
   LOADED_FOOT_FORCE count). The soles p_WSole,s come from legged
   odometry (``kinematic_com``): the foot loaded longest anchors, the
   other is placed from it by the same kinematics, and the plan's
   footholds pull the anchor back slowly. It misses what the nominal model
   doesn't know (a trunk CoM offset, a payload), which a walk would read
   as a push that never ends.
2. **LIPM Kalman filter** per horizontal axis (Kajita et al. 2010; the DCM
   bias of mc_rtc's LIPM stabilizer): state s = [x, x', b] with x the CoM,
   b the kinematic CoM's bias (x = x_kin + b, a random walk), input the
   measured ZMP p, measurement y = x_kin = x - b. The LIPM x'' = w^2 (x - p)
   sampled with p held over the period T gives, with C = cosh(wT) and
   S = sinh(wT),

       [x, x']_{k+1} = [[C, S / w], [w S, C]] [x, x']_k + [1 - C, -w S] p_k,

   (the exact solution of the ODE, ``tests/test_dcm_estimator.py``). b is
   observable with p measured: at rest x = p, so y - p is -b. The gain is
   the steady-state Kalman gain (the DARE solved once, by duality with
   Drake's discrete LQR), so a tick is a few multiply-adds.
3. **DCM** xi = x + x' / w, w = sqrt(g / z_c).
"""

import dataclasses
import math

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.controllers import DiscreteTimeLinearQuadraticRegulator
from pydrake.systems.framework import BasicVector, LeafSystem

from zmpwalk.models.contact import LOADED_FOOT_FORCE
from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.robot_file import SIDES, load_robot_file

INNOVATION_GATE = 0.03  # m, the largest kinematic innovation a tick takes

# The estimate port's entries, by name.
ESTIMATE_FIELDS = (
    "com_x",
    "com_y",
    "com_vx",
    "com_vy",
    "dcm_x",
    "dcm_y",
    "bias_x",
    "bias_y",
    "kinematic_com_x",
    "kinematic_com_y",
)


@dataclasses.dataclass
class DcmEstimatorParams:
    """Args:
    zmp_noise: m, standard deviation of the ZMP input as the LIPM sees it:
        the F/T noise and, mostly, what the multibody robot and a push do
        that the LIPM does not (the swing leg's momentum; a 15 N s push is
        F / (m w^2) = 21 cm of ZMP for 0.1 s).
    bias_noise: m per sqrt(s), random walk of the kinematic CoM's bias.
    kinematic_noise: m, standard deviation of the kinematic CoM.
    foothold_time_constant: s, of the pull of the odometry's anchor foot
        toward the plan's foothold: odometry follows a foot that lands off
        the plan within a tick, and its drift decays at this rate.

    The defaults, from the filter replayed on logged inputs: DCM error
    5.0 mm RMS walking the default walk and 14.5 mm over the 0.6 s after a
    15 N s standing push; with a ZMP trusted to 1 cm, 11.5 and 43 mm.
    """

    zmp_noise: float = 0.1
    bias_noise: float = 0.001
    kinematic_noise: float = 0.001
    foothold_time_constant: float = 3.0

    def check(self, fail):
        for name in (
            "zmp_noise",
            "bias_noise",
            "kinematic_noise",
            "foothold_time_constant",
        ):
            if not getattr(self, name) > 0.0:
                fail(name, f"must be > 0, got {getattr(self, name)}")


def lipm_step(omega: float, period: float):
    """(A, B) of the LIPM [x, x'] over one ``period`` with the ZMP held."""
    c, s = math.cosh(omega * period), math.sinh(omega * period)
    return np.array([[c, s / omega], [omega * s, c]]), np.array([1.0 - c, -omega * s])


def DesignDcmFilter(omega: float, period: float, params=None):
    """(A, B, C, K) of the filter on s = [x, x', b] (module docstring): the
    model and the steady-state Kalman gain K (3,) of the update
    s <- s + K (y - C s) after each prediction s <- A s + B p."""
    p = params or DcmEstimatorParams()
    A2, B2 = lipm_step(omega, period)
    A = np.eye(3)
    A[:2, :2] = A2
    B = np.array([*B2, 0.0])
    C = np.array([[1.0, 0.0, -1.0]])
    # The ZMP's error enters as p does: through B.
    W = np.outer(B, B) * p.zmp_noise**2
    W[2, 2] = p.bias_noise**2 * period
    W += 1e-14 * np.eye(3)  # keeps the DARE well posed
    V = np.array([[p.kinematic_noise**2]])
    _, P = DiscreteTimeLinearQuadraticRegulator(A.T, C.T, W, V)  # prior covariance
    K = (P @ C.T / (C @ P @ C.T + V)).ravel()
    return A, B, C[0], K


class KinematicCom:
    """The kinematic CoM (module docstring, step 1) of a nominal robot, on a
    kinematic copy of its model (Drake's CoM and frame kinematics: about
    12 us a call, against 370 us for the numpy leg chains' single sample).

    Args:
        robot: RobotFile, built-in name or path (the nominal model).
    """

    def __init__(self, robot):
        plant, handles = MakeKinematicHumanoid(load_robot_file(robot))
        self._plant, self._context = plant, plant.CreateDefaultContext()
        # The held joints at their posture, the pelvis at the origin, level;
        # each call then overwrites the leg angles only.
        SetHumanoidPosture(
            plant, self._context, handles, np.zeros(12), RigidTransform()
        )
        self._positions = plant.GetPositions(self._context)
        self._legs = np.array([j.position_start() for j in handles.leg_joints])
        self._soles = [handles.foot_frame[side] for side in SIDES]

    def relative_to_soles(self, q_legs, roll, pitch) -> np.ndarray:
        """(2, 3) the CoM relative to the right and the left sole (m, world
        axes) for leg angles ``q_legs`` (12, leg_joints order) and the trunk's
        roll and pitch (rad), the pelvis level in the walking posture."""
        self._positions[self._legs] = q_legs
        self._plant.SetPositions(self._context, self._positions)
        com = self._plant.CalcCenterOfMassPositionInWorld(self._context)
        cr, sr, cp, sp = (
            math.cos(roll),
            math.sin(roll),
            math.cos(pitch),
            math.sin(pitch),
        )
        R = np.array([[cp, sp * sr, sp * cr], [0.0, cr, -sr], [-sp, cp * sr, cp * cr]])
        return np.array(
            [
                R @ (com - f.CalcPoseInWorld(self._context).translation())
                for f in self._soles
            ]
        )


class DcmEstimator(LeafSystem):
    """The LIPM Kalman filter on the kinematic CoM (module docstring).

    Input ports:
        - leg_angles: 12 rad, the encoders (leg_joints order).
        - trunk_roll_pitch: 2 rad, the IMU's attitude estimate.
        - foot_normal_forces: 2 N, the F/T sensors' [right, left].
        - footholds: 4 m, where the feet rest [right x, y, left x, y], read
          at the first loaded sample; after it, legged odometry.
        - zmp_measured: 2 m, the F/T sensors' ZMP.

    Output port ``estimate``: ESTIMATE_FIELDS (m, m/s), held between updates.

    Args:
        robot: the nominal robot (RobotFile, built-in name or path).
        com_height: m, z_c of the LIPM.
        gravity: m/s^2.
        params: DcmEstimatorParams.
        period: s, the update period; offset: s, the first update.
    """

    def __init__(self, robot, com_height, gravity, params=None, *, period, offset):
        super().__init__()
        self._kinematics = KinematicCom(robot)
        self._omega = math.sqrt(gravity / com_height)
        params = params or DcmEstimatorParams()
        A, B, C, K = DesignDcmFilter(self._omega, period, params)
        self._foothold_pull = min(period / params.foothold_time_constant, 1.0)
        self._A, self._B, self._C, self._K = A, B, C, K
        self._legs = self.DeclareVectorInputPort("leg_angles", 12)
        self._attitude = self.DeclareVectorInputPort("trunk_roll_pitch", 2)
        self._forces = self.DeclareVectorInputPort("foot_normal_forces", 2)
        self._footholds = self.DeclareVectorInputPort("footholds", 4)
        self._zmp = self.DeclareVectorInputPort("zmp_measured", 2)
        # [x axis s (3), y axis s (3), last ZMP (2), kinematic CoM (2),
        # started, footholds (4), the anchor foot]
        self._state = self.DeclareDiscreteState(16)
        self.DeclareVectorOutputPort(
            "estimate", BasicVector(len(ESTIMATE_FIELDS)), self._output
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._update)

    def kinematic_com(self, context, footholds, anchor):
        """([x, y] of the kinematic CoM, the footholds (2, 2), the anchor)
        now, from the last ``footholds`` and ``anchor`` (0 right, 1 left):
        the foot loaded longest, which stays put while the other, loaded
        or not, is placed from it by the legs' kinematics (legged odometry:
        a foot lands where the legs put it, not only where the plan did,
        and takes over as the anchor when the anchor lifts).
        The CoM is None with no foot loaded."""
        forces = self._forces.Eval(context)
        loaded = forces > LOADED_FOOT_FORCE
        if not loaded.any():
            return None, footholds, anchor
        w = np.where(loaded, forces, 0.0)
        w = w / w.sum()
        roll, pitch = self._attitude.Eval(context)
        relative = self._kinematics.relative_to_soles(
            self._legs.Eval(context), roll, pitch
        )[:, :2]
        footholds = footholds.copy()
        if not loaded[anchor]:
            anchor = 1 - anchor
        # Odometry drifts (the soles' compliance, the trunk's attitude error
        # along the chain); the plan's footholds pull it back slowly.
        planned = self._footholds.Eval(context).reshape(2, 2)
        footholds[anchor] += self._foothold_pull * (planned[anchor] - footholds[anchor])
        other = 1 - anchor
        footholds[other] = footholds[anchor] + relative[anchor] - relative[other]
        return w @ (footholds + relative), footholds, anchor

    def _update(self, context, discrete_state):
        s = context.get_discrete_state(self._state).get_value()
        out = s.copy()
        started = s[10] != 0.0
        footholds = (s[11:15] if started else self._footholds.Eval(context)).reshape(
            2, 2
        )
        anchor = int(s[15]) if started else int(np.argmax(self._forces.Eval(context)))
        y, footholds, anchor = self.kinematic_com(context, footholds, anchor)
        if y is not None:
            if not started:  # the first loaded sample: at rest, x = p
                p = self._zmp.Eval(context)
                out[0:3] = [p[0], 0.0, p[0] - y[0]]
                out[3:6] = [p[1], 0.0, p[1] - y[1]]
                out[10] = 1.0
            else:
                for axis in (0, 1):
                    rows = slice(3 * axis, 3 * axis + 3)
                    prior = self._A @ s[rows] + self._B * s[6 + axis]
                    innovation = y[axis] - self._C @ prior
                    # A gate: an impact's kinematics is not a measurement.
                    innovation = min(max(innovation, -INNOVATION_GATE), INNOVATION_GATE)
                    out[rows] = prior + self._K * innovation
            out[8:10] = y
            out[11:15] = footholds.ravel()
            out[15] = anchor
        out[6:8] = self._zmp.Eval(context)
        discrete_state.get_mutable_vector(self._state).SetFromVector(out)

    def _output(self, context, output):
        s = context.get_discrete_state(self._state).get_value()
        x, vx, bx, y, vy, by = s[:6]
        w = self._omega
        output.SetFromVector([x, y, vx, vy, x + vx / w, y + vy / w, bx, by, s[8], s[9]])

    @property
    def omega(self) -> float:
        """1/s, the LIPM's sqrt(g / z_c)."""
        return self._omega

    def get_estimate_output_port(self):
        return self.GetOutputPort("estimate")
