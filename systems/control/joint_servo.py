"""Joint servo of Shibuya et al.: PD plus Ohnishi's disturbance observer.

Per joint, with nominal inertia J_n, the PD acts on acceleration (Table II:
K_p = 2500 1/s^2 and K_v = 100 1/s, a double pole at 50 rad/s) and the
disturbance observer (DOB) adds back the estimated disturbance torque:

    a_ref   = K_p (q_d - q) + K_v (v_d - v)
    tau     = J_n a_ref + tau_dis_hat
    tau_dis_hat = g/(s + g) (tau - J_n s v)          (cut-off g = g_obs)

The DOB is written without an acceleration: with z = tau_dis_hat + J_n g v,
z' = g (tau + J_n g v - z). Discretised exactly over one period dt (zero-order
hold on the filter's input), z[k+1] = a z[k] + (1 - a)(tau[k] + J_n g v[k])
with a = exp(-g dt). Substituting tau, this is z[k+1] = z[k] + (1 - a) J_n
a_ref[k]: the DOB is an integrator of the PD torque plus a velocity damping
J_n g. With a constant J_n the servo is therefore a linear system in
(q_d, v_d, q, v) with one state per joint, and ``PdDobServo`` builds it from
Drake's ``LinearSystem`` (discrete, period dt): C++ at run time, and
linearizable with the plant. ``pd-no-dob`` is the same PD alone (g = 0: z
stays at its initial value, zero unless set).

With the true inertia J = rho J_n the continuous loop has the characteristic
polynomial rho s^3 + (g + K_v) s^2 + (K_p + g K_v) s + g K_p, stable for
rho < (g + K_v)(K_p + g K_v) / (g K_p) = 10 at Table II. On Drake's discrete
plant at 1 ms the band is 0.103 < J / J_n < 10.3 (``servo_stability``; the
lower bound is the explicit step, J_n (K_v + g) dt / J < about 2).

planar10's joints are geared (``models/planar10_actuators``): 0.86 kg m^2 of
reflected inertia per joint narrows the inertia each joint sees over a walk
(swing to stance, ``joint_inertia``) to a ratio of at most 12, the stance
ankle's (0.87 to 10.6 kg m^2), inside the band: a constant J_n per joint,
the geometric mean of the joint's range, holds every joint with margin.
Without the drives the ankle's range is 0.013 to 9.7 kg m^2, a ratio of 740,
and no J_n is stable in both swing and stance.

The torque is applied explicitly, through the plant's actuation port. A plant
whose actuators have PD gains ignores that port while its desired-state port
is unconnected (Drake 1.51; measured), so ``pd-dob`` and ``pd-no-dob`` need
a plant built with ``gains=None`` (``ActuatorGainsFor``). ``pd`` is Drake's
implicit PD with Table II's numbers read as torque gains (2500 N m/rad,
100 N m s/rad), planar10's servo before it had drives: stable for every
inertia, no integral action (it sags under load unless the references carry
the sag feed-forward, ``planar_pattern``).
"""

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex, PdControllerGains
from pydrake.systems.framework import (
    Context,
    Diagram,
    DiagramBuilder,
    InputPort,
    InputPortIndex,
    OutputPortIndex,
)
from pydrake.systems.primitives import (
    Demultiplexer,
    LinearSystem,
    MatrixGain,
    Multiplexer,
)

from zmpwalk.models.planar10_actuators import TABLE_II_GAINS
from zmpwalk.systems.control.joint_inertia import NominalJointInertia

# Shibuya Table II, simulation column.
TABLE_II_KP = 2500.0  # position gain [1/s^2] (an acceleration gain with the DOB)
TABLE_II_KV = 100.0  # velocity gain [1/s]
TABLE_II_CUTOFF = 100.0  # DOB cut-off g_obs [rad/s]
TABLE_II_TIME_STEP = 1e-3  # sampling time [s]

SERVO_KINDS = ("pd-dob", "pd-no-dob", "pd")
DEFAULT_SERVO = "pd-dob"  # the paper's; measured in diagrams/planar_walk.


def pd_dob_matrices(nominal_inertia, kp, kv, cutoff, time_step):
    """The servo as a discrete linear system in the DOB state z.

    z[k+1] = z[k] + B_d x_d + B_m x_m and tau = z + D_d x_d + D_m x_m, where
    x_d = [q_d; v_d] and x_m = [q; v] (n joints each) and tau_dis_hat =
    z - J_n g v.

    Args:
        nominal_inertia: J_n per joint [kg m^2] (n,).
        kp: position gain [1/s^2]. kv: velocity gain [1/s].
        cutoff: DOB cut-off g [rad/s] (0: PD alone). time_step: dt [s].

    Returns:
        (B_d, B_m, D_d, D_m), each n x 2n.
    """
    J = np.diag(np.asarray(nominal_inertia, dtype=float))
    D_d = np.hstack([kp * J, kv * J])
    D_m = np.hstack([-kp * J, -(kv + cutoff) * J])
    # z gains (1 - a) J_n a_ref; the J_n g v of tau and of the filter cancel.
    alpha = 1.0 - np.exp(-cutoff * time_step)
    B_d = alpha * D_d
    B_m = alpha * np.hstack([-kp * J, -kv * J])
    return B_d, B_m, D_d, D_m


class PdDobServo(Diagram):
    """PD + disturbance observer per joint with a constant nominal inertia,
    built from Drake's linear systems: a Multiplexer of the two inputs, one
    discrete LinearSystem (state z, period ``time_step``) whose output is
    [tau; tau_dis_hat], and a Demultiplexer.

    The torque reads the inputs directly (no delay): on a discrete plant with
    the same period, which samples its actuation once per step, this is the
    sample-and-hold of a real servo.

    .. pydrake_system::

        name: PdDobServo
        input_ports:
        - desired_state
        - measured_state
        output_ports:
        - joint_torque
        - disturbance_estimate

    ``desired_state`` is [q_d; v_d] and ``measured_state`` [q; v] (rad,
    rad/s; 2n), ``joint_torque`` and ``disturbance_estimate`` (tau_dis_hat)
    are n torques (N m), all in joint (actuator) order.

    Args:
        nominal_inertia: J_n per joint [kg m^2].
        kp: position gain [1/s^2]. kv: velocity gain [1/s].
        cutoff: DOB cut-off frequency g_obs [rad/s]; 0 for the PD alone.
        time_step: update period [s].
    """

    def __init__(
        self,
        nominal_inertia,
        kp=TABLE_II_KP,
        kv=TABLE_II_KV,
        cutoff=TABLE_II_CUTOFF,
        time_step=TABLE_II_TIME_STEP,
    ):
        super().__init__()
        self._nominal_inertia = np.asarray(nominal_inertia, dtype=float)
        n = len(self._nominal_inertia)
        self._n, self._cutoff = n, float(cutoff)
        B_d, B_m, D_d, D_m = pd_dob_matrices(
            self._nominal_inertia, kp, kv, cutoff, time_step
        )
        estimate = np.zeros((n, 4 * n))  # tau_dis_hat = z - J_n g v
        estimate[:, 3 * n :] = -np.diag(self._nominal_inertia) * self._cutoff
        builder = DiagramBuilder()
        inputs = builder.AddNamedSystem("inputs", Multiplexer([2 * n, 2 * n]))
        self._dob = builder.AddNamedSystem(
            "dob",
            LinearSystem(
                A=np.eye(n),
                B=np.hstack([B_d, B_m]),
                C=np.vstack([np.eye(n), np.eye(n)]),
                D=np.vstack([np.hstack([D_d, D_m]), estimate]),
                time_period=time_step,
            ),
        )
        outputs = builder.AddNamedSystem("outputs", Demultiplexer([n, n]))
        builder.Connect(inputs.get_output_port(), self._dob.get_input_port())
        builder.Connect(self._dob.get_output_port(), outputs.get_input_port())
        builder.ExportInput(inputs.get_input_port(0), "desired_state")
        builder.ExportInput(inputs.get_input_port(1), "measured_state")
        builder.ExportOutput(outputs.get_output_port(0), "joint_torque")
        builder.ExportOutput(outputs.get_output_port(1), "disturbance_estimate")
        builder.BuildInto(self)

    def get_desired_state_input_port(self):
        return self.get_input_port(InputPortIndex(0))

    def get_measured_state_input_port(self):
        return self.get_input_port(InputPortIndex(1))

    def get_joint_torque_output_port(self):
        return self.get_output_port(OutputPortIndex(0))

    def get_disturbance_estimate_output_port(self):
        return self.get_output_port(OutputPortIndex(1))

    def nominal_inertia(self) -> np.ndarray:
        return self._nominal_inertia.copy()

    def SetDisturbanceEstimate(self, context, disturbance, velocity=None):
        """Starts the DOB at tau_dis_hat = ``disturbance`` (N m), given v (rad/s;
        zero if None), in this servo's ``context``: e.g. the torques that hold
        the initial posture. For ``pd-no-dob`` (cutoff 0) it is a constant torque."""
        z = np.asarray(disturbance, dtype=float).copy()
        if velocity is not None:
            z += self._nominal_inertia * self._cutoff * np.asarray(velocity)
        self.GetMutableSubsystemContext(self._dob, context).SetDiscreteState(z)


@dataclasses.dataclass
class JointControl:
    """What AddJointServo added.

    Args:
        kind: one of SERVO_KINDS.
        desired_state_input: connect [q_d; v_d] (actuator order) here.
        servo: the servo system (``pd-dob``, ``pd-no-dob``), else None.
        state_selector: the MatrixGain picking [q; v] of the servoed joints
            from the plant state (``pd-dob``, ``pd-no-dob``), else None.
    """

    kind: str
    desired_state_input: InputPort
    servo: Diagram | None = None
    state_selector: MatrixGain | None = None


def _check_kind(kind):
    if kind not in SERVO_KINDS:
        raise ValueError(f"servo must be one of {SERVO_KINDS}, got '{kind}'")


def ActuatorGainsFor(kind: str, gains: PdControllerGains = TABLE_II_GAINS):
    """The actuator gains a plant needs for servo ``kind``: ``gains`` for
    ``pd``, None (torque-only actuators) for the others.

    Use it when building the plant: ``MakePlanar10Plant(gains=
    ActuatorGainsFor(kind))``.
    """
    _check_kind(kind)
    return gains if kind == "pd" else None


def AddJointServo(
    builder: DiagramBuilder,
    plant: MultibodyPlant,
    model_instance: ModelInstanceIndex,
    kind: str = DEFAULT_SERVO,
    *,
    nominal_inertia=None,
    plant_context: Context | None = None,
    kp=TABLE_II_KP,
    kv=TABLE_II_KV,
    cutoff=TABLE_II_CUTOFF,
    servo=None,
) -> JointControl:
    """Servos the actuated joints of ``model_instance`` to a desired state.

    ``pd`` uses the actuators' own PD gains (set when the model was
    added) through the plant's desired-state port. ``pd-dob`` adds a
    PdDobServo at the plant's period on the actuation port, ``pd-no-dob`` the same
    with the DOB off (cutoff 0); both need torque-only actuators.
    ``ActuatorGainsFor(kind)`` gives the gains to build the plant with.

    Args:
        builder: holds the finalized, discrete ``plant``.
        model_instance: the robot.
        kind: one of SERVO_KINDS.
        nominal_inertia: J_n per actuator [kg m^2]; if None, the mass-matrix
            diagonal (reflected inertia included) at ``plant_context`` (the
            plant's default context if None).
        kp [1/s^2], kv [1/s], cutoff [rad/s]: the servo's gains.
        servo: a servo system with PdDobServo's ports to add instead of a
            PdDobServo (``varying_inertia_servo``); it must fit ``kind``.
    """
    _check_kind(kind)
    actuators = [
        plant.get_joint_actuator(i)
        for i in plant.GetJointActuatorIndices(model_instance)
    ]
    if kind == "pd":
        if not all(actuator.has_controller() for actuator in actuators):
            raise ValueError("pd needs PD gains on every actuator")
        return JointControl(kind, plant.get_desired_state_input_port(model_instance))

    if any(actuator.has_controller() for actuator in actuators):
        raise ValueError(
            f"{kind} needs torque-only actuators: with PD gains and no desired "
            "state the plant ignores the actuation port (build with gains=None)"
        )
    joints = [actuator.joint() for actuator in actuators]
    name = plant.GetModelInstanceName(model_instance)
    if servo is None:
        if nominal_inertia is None:
            context = plant_context or plant.CreateDefaultContext()
            nominal_inertia = NominalJointInertia(plant, context, joints)
        servo = PdDobServo(
            nominal_inertia,
            kp,
            kv,
            cutoff if kind == "pd-dob" else 0.0,
            plant.time_step(),
        )
    servo = builder.AddNamedSystem(f"{name}_joint_servo", servo)
    selector = builder.AddNamedSystem(
        f"{name}_joint_state",
        MatrixGain(plant.MakeStateSelectorMatrix([j.index() for j in joints])),
    )
    builder.Connect(plant.get_state_output_port(), selector.get_input_port())
    builder.Connect(selector.get_output_port(), servo.get_measured_state_input_port())
    builder.Connect(
        servo.get_joint_torque_output_port(),
        plant.get_actuation_input_port(model_instance),
    )
    return JointControl(kind, servo.get_desired_state_input_port(), servo, selector)
