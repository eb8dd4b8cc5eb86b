"""The stabilizer's joint corrections: the ankle ZMP commands shared by the
feet, and the hip attitude loop (Kaynov Sec. IV-B and IV-C, eq. 18).

- **Ankles.** The ZMP loop's command u (lean of the body above the ankle,
  positive towards +x or +y) maps to joints as delta ankle_pitch = -u_x and
  delta ankle_roll = +u_y: with the sole fixed, a positive ankle pitch rotates
  the shank about -y (backwards), a positive ankle roll rotates it about -x,
  i.e. towards +y. Each foot's ankle gets the command times a factor of
  the foot's planned share w of the ground wrench (the pattern's,
  ``FootLoadShares``): ``full`` min(1, 2 w) (the default), ``proportional``
  w, or ``all`` 1 for both feet. In double support the legs are parallel
  chains, so the body leans by the ankle angle both feet turn through:
  ``full`` gives the single-support lean the loop was designed for (the
  two bushings in parallel only stiffen it), while ``proportional`` halves
  the loop gain there. Standing on a 3 cm forward ZMP step with the walk's
  design, ``full`` settled in 0.8 s to 0.3 mm; ``proportional`` was still
  12 mm short after 4 s. The planned share, not the measured one: a share
  of the measured forces multiplies the command by a signal that the
  command itself moves, and on the same step that product rang as a 100 Hz
  limit cycle (the ankle command alternating by 9 mrad every 5 ms, the foot
  forces between 80 and 800 N) that the linear loop does not have. The
  command saturates at +-ankle_limit.
- **Hips.** Eq. 18 reads delta theta_H = K_p e. With stiff position-
  controlled hips the trunk follows a hip correction at once, so the literal
  static map would only divide the error by 1 + K_p, and a loop gain above 1
  through the sensor and hold delays oscillates. We read it as the paper's
  "additional position regulator functioning over the standard hip joint
  position controller": the correction moves at a rate proportional to the
  error, delta theta_H' = omega_a e, a first-order attitude loop of
  bandwidth omega_a with no steady error. A positive hip pitch (roll)
  correction with the legs fixed rotates the pelvis about -y (-x), so delta
  hip = +integral of omega_a (measured angle); both hips get it, which keeps
  the swing leg's orientation in the world. It starts at
  ``attitude_start_time`` (after the IMU's alignment) and saturates at
  +-hip_limit.
"""

from pydrake.systems.framework import LeafSystem

from zmpwalk.models.robot_file import SIDES

FOOT_SHARES = ("full", "proportional", "all")


class StabilizerJointCorrections(LeafSystem):
    """Ankle and hip corrections of the leg joints' desired state.

    .. pydrake_system::

        name: StabilizerJointCorrections
        input_ports:
        - ankle_command
        - foot_shares
        - trunk_roll_pitch
        output_ports:
        - desired_state_correction

    ankle_command: [u_x, u_y] (rad), the ZMP loop's output.
    foot_shares: [right, left], the feet's planned shares of the load
    (summing to 1). trunk_roll_pitch: the IMU
    estimate (rad). desired_state_correction: [delta q, delta v] of the leg
    joints (rad, rad/s) in the order the indices refer to, with delta v = 0:
    the corrections change once a period, and their backward difference as a
    velocity reference kicked the PD motors' damping every 5 ms, which rang
    the feet on the ground (measured: the standing robot's foot forces
    chattered up to 2 kN). Without it the motors' damping acts on the
    correction's own motion, a lag of k_d / k_p = 10 ms.

    Args:
        joint_count: number of leg joints in the desired state.
        joints: {(side, role): index} for the roles ``ankle_pitch``,
            ``ankle_roll``, ``hip_pitch``, ``hip_roll``.
        period: s, the update period.
        attitude_control: bool, the hip loop runs (off, the hips get no
            correction).
        attitude_bandwidth: rad/s, omega_a.
        attitude_start_time: s, when the hip loop starts.
        ankle_limit, hip_limit: rad.
        foot_share: one of FOOT_SHARES.
        signs: {(side, role): +1 or -1}, the direction of each joint's axis
            along its role's (``LegChain.signs``; +1 where not given): a
            joint whose axis points the other way gets the correction
            negated. The conventions above are for +1.
    """

    def __init__(
        self,
        joint_count,
        joints,
        *,
        period,
        attitude_control,
        attitude_bandwidth,
        attitude_start_time,
        ankle_limit,
        hip_limit,
        foot_share="full",
        signs=None,
    ):
        super().__init__()
        if foot_share not in FOOT_SHARES:
            raise ValueError(f"foot_share must be one of {FOOT_SHARES}")
        self._period = period
        self._attitude_control = bool(attitude_control)
        self._rate = attitude_bandwidth * period
        self._start = attitude_start_time - 0.5 * period
        self._ankle_limit, self._hip_limit = ankle_limit, hip_limit
        self._full = foot_share == "full"
        self._all = foot_share == "all"
        signs = signs or {}
        # The corrected joints, side by side: [hip_roll, hip_pitch,
        # ankle_pitch, ankle_roll] of each side, and their axes' signs.
        roles = ("hip_roll", "hip_pitch", "ankle_pitch", "ankle_roll")
        keys = [(side, role) for side in SIDES for role in roles]
        # (index into the correction, sign) of each, in Python ints and floats:
        # the update writes one list, as numpy on 8 values costs more than
        # the arithmetic.
        self._placement = [
            (int(joints[key]), float(signs.get(key, 1.0))) for key in keys
        ]
        self._command_port = self.DeclareVectorInputPort("ankle_command", 2)
        self._shares_port = self.DeclareVectorInputPort("foot_shares", 2)
        self._attitude_port = self.DeclareVectorInputPort("trunk_roll_pitch", 2)
        self._hips = self.DeclareDiscreteState(2)  # [roll, pitch] corrections
        self._correction = self.DeclareDiscreteState(2 * joint_count)
        self._correction_port = self.DeclareStateOutputPort(
            "desired_state_correction", self._correction
        )
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)

    def get_ankle_command_input_port(self):
        return self._command_port

    def get_foot_shares_input_port(self):
        return self._shares_port

    def get_trunk_roll_pitch_input_port(self):
        return self._attitude_port

    def get_desired_state_correction_output_port(self):
        return self._correction_port

    def _Update(self, context, discrete_state):
        out = discrete_state.get_mutable_value(self._correction)
        hips = discrete_state.get_mutable_value(self._hips)
        w_r, w_l = self._shares_port.Eval(context).tolist()
        if self._full:
            w_r, w_l = min(1.0, 2.0 * w_r), min(1.0, 2.0 * w_l)
        elif self._all:
            w_r = w_l = 1.0
        limit = self._ankle_limit
        u_x, u_y = (
            min(limit, max(-limit, u))
            for u in self._command_port.Eval(context).tolist()
        )
        roll, pitch = hips.tolist()
        if self._attitude_control and context.get_time() >= self._start:
            limit, rate = self._hip_limit, self._rate
            roll_error, pitch_error = self._attitude_port.Eval(context).tolist()
            roll = min(limit, max(-limit, roll + rate * roll_error))
            pitch = min(limit, max(-limit, pitch + rate * pitch_error))
            hips[:] = (roll, pitch)
        values = [
            roll,
            pitch,
            -w_r * u_x,
            w_r * u_y,
            roll,
            pitch,
            -w_l * u_x,
            w_l * u_y,
        ]
        correction = [0.0] * len(out)
        for (i, sign), value in zip(self._placement, values):
            correction[i] = sign * value
        out[:] = correction
