"""PD + disturbance observer with a configuration-dependent nominal inertia:
J_n(q) = the mass-matrix diagonal, evaluated every period.

The servo law is ``joint_servo``'s, with J_n read from an input port. In the
DOB state z = tau_dis_hat + J_n g v the update stays z[k+1] = z[k] + (1 - a)
J_n[k] a_ref[k]; the estimate is z - J_n[k] g v (this neglects the rate of
J_n, as the nominal model neglects everything but the inertia). It is not
linear in the state, so it is a LeafSystem; ``MassMatrixDiagonal`` gives the
inertia from the plant's state.

The floating-base diagonal is what a joint of a lifted leg drives; a joint
of the stance leg drives the whole robot, up to 12 times more at the ankle
(``joint_inertia``). On planar10's shibuya-table3-lpm walk
(``benchmarks/planar_walk.py``) it tracks the joints as well as a constant
J_n centred on the walk's range (0.65 mrad RMS both) and the ZMP a little
worse (7.7 mm RMS against 6.1), and runs about 4 times slower (a Python
system evaluating the mass matrix every period).
"""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import BasicVector, LeafSystem

from zmpwalk.systems.control.joint_servo import (
    TABLE_II_CUTOFF,
    TABLE_II_KP,
    TABLE_II_KV,
    TABLE_II_TIME_STEP,
)


class MassMatrixDiagonal(LeafSystem):
    """The mass-matrix diagonal of some joints at the plant's state.

    .. pydrake_system::

        name: MassMatrixDiagonal
        input_ports:
        - plant_state
        output_ports:
        - joint_inertia

    ``plant_state`` is the plant's [q; v]; ``joint_inertia`` M_jj per joint
    (kg m^2, reflected inertia included), in ``joints`` order.

    Args:
        plant: the finalized plant (its positions set a scratch context).
        joints: the joints, one velocity each.
    """

    def __init__(self, plant: MultibodyPlant, joints):
        super().__init__()
        self._plant = plant
        self._scratch = plant.CreateDefaultContext()
        self._rows = [joint.velocity_start() for joint in joints]
        self._nq = plant.num_positions()
        self._state_port = self.DeclareVectorInputPort(
            "plant_state", plant.num_multibody_states()
        )
        self._inertia_port = self.DeclareVectorOutputPort(
            "joint_inertia", len(self._rows), self.CalcJointInertia
        )

    def get_plant_state_input_port(self):
        return self._state_port

    def get_joint_inertia_output_port(self):
        return self._inertia_port

    def CalcJointInertia(self, context, output):
        x = self._state_port.Eval(context)
        self._plant.SetPositions(self._scratch, x[: self._nq])
        M = self._plant.CalcMassMatrix(self._scratch)
        output.SetFromVector(M[self._rows, self._rows])


class VaryingInertiaServo(LeafSystem):
    """PD + DOB per joint with the nominal inertia from an input port, a
    periodic discrete system with PdDobServo's ports plus ``nominal_inertia``.

    .. pydrake_system::

        name: VaryingInertiaServo
        input_ports:
        - desired_state
        - measured_state
        - nominal_inertia
        output_ports:
        - joint_torque
        - disturbance_estimate

    ``desired_state`` [q_d; v_d] and ``measured_state`` [q; v] (rad, rad/s;
    2n), ``nominal_inertia`` J_n (kg m^2; n), ``joint_torque`` and
    ``disturbance_estimate`` n torques (N m).

    Args:
        n: number of joints.
        kp [1/s^2], kv [1/s], cutoff [rad/s], time_step [s]: as PdDobServo.
    """

    def __init__(
        self,
        n,
        kp=TABLE_II_KP,
        kv=TABLE_II_KV,
        cutoff=TABLE_II_CUTOFF,
        time_step=TABLE_II_TIME_STEP,
    ):
        super().__init__()
        self._n, self._kp, self._kv, self._cutoff = n, kp, kv, float(cutoff)
        self._alpha = 1.0 - np.exp(-cutoff * time_step)
        self._state_index = self.DeclareDiscreteState(n)
        self.DeclarePeriodicDiscreteUpdateEvent(time_step, 0.0, self._Update)
        self._desired_port = self.DeclareVectorInputPort("desired_state", 2 * n)
        self._measured_port = self.DeclareVectorInputPort("measured_state", 2 * n)
        self._inertia_port = self.DeclareVectorInputPort("nominal_inertia", n)
        inputs = {
            self.discrete_state_ticket(self._state_index),
            self._measured_port.ticket(),
            self._inertia_port.ticket(),
        }
        self._torque_port = self.DeclareVectorOutputPort(
            "joint_torque",
            BasicVector(n),
            self.CalcJointTorque,
            prerequisites_of_calc=inputs | {self._desired_port.ticket()},
        )
        self._estimate_port = self.DeclareVectorOutputPort(
            "disturbance_estimate",
            BasicVector(n),
            self.CalcDisturbanceEstimate,
            prerequisites_of_calc=inputs,
        )

    def get_desired_state_input_port(self):
        return self._desired_port

    def get_measured_state_input_port(self):
        return self._measured_port

    def get_nominal_inertia_input_port(self):
        return self._inertia_port

    def get_joint_torque_output_port(self):
        return self._torque_port

    def get_disturbance_estimate_output_port(self):
        return self._estimate_port

    def _acceleration_reference(self, context):
        x_d = self._desired_port.Eval(context)
        x = self._measured_port.Eval(context)
        n = self._n
        return self._kp * (x_d[:n] - x[:n]) + self._kv * (x_d[n:] - x[n:])

    def CalcJointTorque(self, context, output):
        J_n = self._inertia_port.Eval(context)
        v = self._measured_port.Eval(context)[self._n :]
        z = context.get_discrete_state(self._state_index).get_value()
        a_ref = self._acceleration_reference(context)
        output.SetFromVector(J_n * (a_ref - self._cutoff * v) + z)

    def CalcDisturbanceEstimate(self, context, output):
        J_n = self._inertia_port.Eval(context)
        v = self._measured_port.Eval(context)[self._n :]
        z = context.get_discrete_state(self._state_index).get_value()
        output.SetFromVector(z - J_n * self._cutoff * v)

    def SetDisturbanceEstimate(self, context, disturbance, velocity=None):
        """Starts the DOB at tau_dis_hat = ``disturbance`` (N m), given v (rad/s;
        zero if None) and the J_n of the connected input, in this servo's
        ``context``."""
        z = np.asarray(disturbance, dtype=float).copy()
        if velocity is not None:
            J_n = self._inertia_port.Eval(context)
            z += J_n * self._cutoff * np.asarray(velocity)
        context.get_mutable_discrete_state(self._state_index).SetFromVector(z)

    def _Update(self, context, discrete_state):
        J_n = self._inertia_port.Eval(context)
        z = discrete_state.get_mutable_vector(self._state_index).get_mutable_value()
        z += self._alpha * J_n * self._acceleration_reference(context)
