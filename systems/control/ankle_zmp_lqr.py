"""ZMP control at the ankle (Kaynov Sec. IV-B): an LQR that tracks the ZMP.

The plant is Drake's linearization of the compliant-ankle pendulum
(``compliant_ankle``): state [theta, theta'], motor angle u, ZMP
y = C x + D u. As run, the stabilizer samples the measured ZMP every T and its
command, computed from the measurements up to the last sample (a Kalman
predictor), is held over the next period: the plant is discretized with a
zero-order hold. The ZMP sampled at t_k sees the command held up to t_k
through the spring's feedthrough D, so the state carries it:
x_a = [theta, theta', u_prev], y = C x + D u_prev.

Kaynov's LQR regulates the pendulum's state (Q on theta); what must track is
the ZMP. So:

- **The cost weights the ZMP**, the pendulum's output: sum q_z (y - y*)^2 +
  r u^2 in deviations from the equilibrium (N_x, N_u per metre) that puts y
  at its target y*.
- **A disturbance state.** A constant offset d of the measured ZMP (the
  trunk's CoM error, the pattern's residual, a sensor bias) is a state of the
  estimator, a steady-state Kalman predictor on [x_a, d]. The target is
  r - d_hat, so a steady offset is estimated and removed: integral action,
  S(0) = 0.
- **The limit.** The ZMP has zeros at +-sqrt(g / l) (3.7 rad/s on the
  humanoid): the plant is non-minimum-phase. A reference step first throws
  the ZMP the other way, and the sensitivity cannot be small at all
  frequencies below a few times the zero (the Bode-Freudenberg-Looze
  integral): pushing |S| down at the step frequency raises its peak near
  1-3 rad/s. ``ZmpLoopSensitivity`` gives S of the loop as run.
- **Two degrees of freedom.** The feedback (K, L) sets the sensitivity; the
  response to the reference comes from a reference model, the nominal loop
  with a faster gain K_f that also weights the lean, run inside the
  controller: u = u_m - K (x_hat - x_m) - (K N_x + N_u) d_hat, where (x_m,
  u_m) follow the model. A reference step then settles fast without changing
  S.

The controller is linear in (measured ZMP, reference): a discrete
``LinearSystem`` and a gain (``MakeAnkleZmpController``), C++ fast and
linearizable with a plant.
"""

import dataclasses

import numpy as np
from pydrake.systems.controllers import DiscreteTimeLinearQuadraticRegulator
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, LinearSystem, MatrixGain, Multiplexer

from zmpwalk.systems.control.numerics import (
    block_diag,
    expm,
    golden_section_maximum,
)
from zmpwalk.systems.control.stabilizer_params import StabilizerParams

# The loop's figures (``ZmpLoopFigures``): |S| this slow stands for its DC
# value (S(0) = 0 exactly with the offset estimate; what is left at a finite
# frequency is how slow the estimate is).
DC_FREQUENCY = 1e-4  # rad/s
STEP_AMPLITUDE = 0.03  # m, the reference step of the figures
STEP_DURATION = 3.0  # s of the step response simulated
SETTLED_BAND = 3e-3  # m from the stepped reference: the step has settled
SENSITIVITY_SAMPLES = 400  # log-spaced frequencies up to Nyquist for the peak
ZMP_LOOP_FIGURES = (
    "zmp_loop_sensitivity_dc",
    "zmp_loop_sensitivity_step",
    "zmp_loop_sensitivity_peak",
    "zmp_loop_sensitivity_peak_frequency_rad_s",
    "zmp_loop_step_settle_time_s",
    "zmp_loop_step_undershoot_m",
)

# Added to the LQR's state weight so the Riccati solver's LDLT of a rank-one
# Q stays positive semidefinite to round-off; far below every real weight.
_REGULARIZATION = 1e-9


@dataclasses.dataclass
class AnkleZmpLoopDesign:
    """The ankle ZMP loop of one plane (module docstring).

    Args:
        time_period: T (s), the control period.
        Ad, Bd, C: the plant as run, state [theta (rad), theta' (rad/s),
            u_prev (rad)], input u (rad), output the ZMP (m).
        feedback_gain: K (1x3), the LQR on the ZMP error and the command.
        reference_gain: K_f (1x3), the reference model's faster LQR.
        target_state: N_x (3,), equilibrium state per metre of ZMP target.
        target_command: N_u (rad/m), equilibrium command per metre.
        estimator_gain: L (4x1), the Kalman predictor on [x_a, d].
    """

    time_period: float
    Ad: np.ndarray
    Bd: np.ndarray
    C: np.ndarray
    feedback_gain: np.ndarray
    reference_gain: np.ndarray
    target_state: np.ndarray
    target_command: float
    estimator_gain: np.ndarray

    @property
    def closed_loop_poles(self) -> np.ndarray:
        """Eigenvalues of the state feedback Ad - Bd K (discrete)."""
        return np.linalg.eigvals(self.Ad - self.Bd @ self.feedback_gain)

    @property
    def bandwidth(self) -> float:
        """rad/s, the slowest |continuous pole| of the state feedback (the
        one-period delay's pole at z = 0 left out)."""
        z = self.closed_loop_poles
        z = z[np.abs(z) > 1e-9]
        return float(np.min(np.abs(np.log(z)))) / self.time_period


def _plant_as_run(linearization, time_period):
    """The plant sampled at the control period (module docstring)."""
    A, B = linearization.A(), linearization.B()
    C, D = linearization.C(), linearization.D()
    n = A.shape[0]
    # expm([[A, B], [0, 0]] T) = [[Ad, Bd], [0, 1]]: the command u[k] is held
    # over (t_k, t_k+1]. The ZMP sampled at t_k still sees the command held
    # before, u[k-1], through the spring's feedthrough D: hence u_prev.
    Phi = expm(np.block([[A, B], [np.zeros((1, n + 1))]]) * time_period)
    Ad = np.zeros((n + 1, n + 1))
    Ad[:n, :n] = Phi[:n, :n]
    Bd = np.vstack([Phi[:n, n:], [[1.0]]])
    return Ad, Bd, np.hstack([C, D])


def _zmp_lqr(Ad, Bd, C, zmp_weight, command_weight, lean_weight):
    Q = zmp_weight * C.T @ C + _REGULARIZATION * np.eye(len(Ad))
    Q[0, 0] += lean_weight
    gain, _ = DiscreteTimeLinearQuadraticRegulator(
        Ad, Bd, Q, np.array([[command_weight]])
    )
    return gain


def DesignAnkleZmpLoop(
    linearization, time_period, params: StabilizerParams | None = None
) -> AnkleZmpLoopDesign:
    """Designs the loop on Drake's linearization of the compliant ankle.

    Args:
        linearization: the continuous LinearSystem of
            ``compliant_ankle.LinearizeCompliantAnkle`` (input u, output ZMP).
        time_period: T (s).
        params: StabilizerParams (StabilizerParams() if None); the loop uses
            its weights: ``zmp_weight`` q_z on the ZMP error,
            ``command_weight`` r on the command, ``reference_lean_weight``
            q_theta added in the reference model's LQR (how fast a
            reference change is followed), and its Kalman predictor's
            variances: ``process_noise`` of theta and theta' per sample,
            ``disturbance_noise`` of the ZMP offset's random walk (larger is
            a faster, noisier offset estimate), ``measurement_noise`` of the
            measured ZMP.
    """
    p = params or StabilizerParams()
    Ad, Bd, C = _plant_as_run(linearization, time_period)
    n = len(Ad)
    feedback = _zmp_lqr(Ad, Bd, C, p.zmp_weight, p.command_weight, 0.0)
    reference = _zmp_lqr(
        Ad, Bd, C, p.zmp_weight, p.command_weight, p.reference_lean_weight
    )
    # The equilibrium with y = 1: (Ad - I) x + Bd u = 0, C x = 1.
    balance = np.block([[Ad - np.eye(n), Bd], [C, np.zeros((1, 1))]])
    target = np.linalg.solve(balance, np.r_[np.zeros(n), 1.0])
    # The estimator's model: [x_a, d] with d constant, y = C x_a + d. By
    # duality a discrete LQR on (A^T, C^T) gives the predictor gain L^T.
    Az, Cz = block_diag(Ad, [[1.0]]), np.hstack([C, [[1.0]]])
    W = np.diag([*p.process_noise, _REGULARIZATION, p.disturbance_noise])
    estimator_t, _ = DiscreteTimeLinearQuadraticRegulator(
        Az.T, Cz.T, W, np.array([[p.measurement_noise]])
    )
    return AnkleZmpLoopDesign(
        time_period=time_period,
        Ad=Ad,
        Bd=Bd,
        C=C,
        feedback_gain=feedback,
        reference_gain=reference,
        target_state=target[:n],
        target_command=float(target[n]),
        estimator_gain=estimator_t.T,
    )


def controller_matrices(design: AnkleZmpLoopDesign):
    """(A, B, C, D) of one plane's controller; state [x_hat (3), d_hat,
    x_m (3)], input [zmp_measured, zmp_ref], output u."""
    Ad, Bd, C = design.Ad, design.Bd, design.C
    K, Kf, L = design.feedback_gain, design.reference_gain, design.estimator_gain
    Nx = design.target_state.reshape(-1, 1)
    G = (K @ Nx).item() + design.target_command  # command per metre of target
    Gf = (Kf @ Nx).item() + design.target_command
    n = len(Ad)
    # u = u_m - K (x_hat - x_m) - G d_hat,  u_m = -K_f x_m + G_f r.
    Cu = np.hstack([-K, [[-G]], K - Kf])
    Du = np.array([[0.0, Gf]])
    Az = block_diag(Ad, [[1.0]])
    Bz = np.vstack([Bd, [[0.0]]])
    Cz = np.hstack([C, [[1.0]]])
    A = block_diag(Az - L @ Cz, Ad - Bd @ Kf)
    B = np.zeros((2 * n + 1, 2))
    B[: n + 1, 0:1] = L
    B[n + 1 :, 1:2] = Bd * Gf
    A[: n + 1] += Bz @ Cu
    B[: n + 1] += Bz @ Du
    return A, B, Cu, Du


def MakeAnkleZmpController(design: AnkleZmpLoopDesign, planes: int = 1) -> Diagram:
    """The controller as a Drake Diagram of primitives at ``design.time_period``.

    Input ports ``zmp_measured`` and ``zmp_ref`` ([planes], m), output port
    ``ankle_command`` (u, [planes], rad); the planes are independent (the same
    design for x and y). Inside, the discrete LinearSystem ``ankle_zmp_state``
    holds the estimate and the reference model (no direct feedthrough), and a
    MatrixGain adds the reference's feedthrough G_f r: so the measured ZMP
    reaches the command only through the state, and a loop through a plant
    with feedthrough (the pendulum's D) is no algebraic loop.
    """
    A, B, C, D = controller_matrices(design)
    eye = np.eye(planes)
    builder = DiagramBuilder()
    state = builder.AddNamedSystem(
        "ankle_zmp_state",
        LinearSystem(
            A=np.kron(eye, A),
            B=np.hstack([np.kron(eye, B[:, :1]), np.kron(eye, B[:, 1:])]),
            C=np.kron(eye, C),
            D=np.zeros((planes, 2 * planes)),
            time_period=design.time_period,
        ),
    )
    inputs = builder.AddNamedSystem("zmp_inputs", Multiplexer([planes, planes]))
    feedthrough = builder.AddNamedSystem(
        "reference_feedthrough", MatrixGain(D[0, 1] * eye)
    )
    command = builder.AddNamedSystem("ankle_command", Adder(2, planes))
    builder.Connect(inputs.get_output_port(), state.get_input_port())
    builder.Connect(state.get_output_port(), command.get_input_port(0))
    builder.Connect(feedthrough.get_output_port(), command.get_input_port(1))
    builder.ExportInput(inputs.get_input_port(0), "zmp_measured")
    builder.ExportInput(inputs.get_input_port(1), "zmp_ref")
    builder.ConnectInput("zmp_ref", feedthrough.get_input_port())
    builder.ExportOutput(command.get_output_port(), "ankle_command")
    diagram = builder.Build()
    diagram.set_name("ankle_zmp_controller")
    return diagram


def ZmpLoopSensitivity(design: AnkleZmpLoopDesign, omega) -> np.ndarray:
    """S(e^{j omega T}) (complex) of the loop as run: the ZMP's response to an
    additive disturbance of the ZMP, 1 / (1 - G K_y), G the plant as run and
    K_y the controller from the measured ZMP to the command."""
    A, B, Cu, _ = controller_matrices(design)
    Ad, Bd, C = design.Ad, design.Bd, design.C
    values = []
    for z in np.exp(1j * np.asarray(omega, dtype=float) * design.time_period):
        K_y = (Cu @ np.linalg.solve(z * np.eye(len(A)) - A, B[:, :1])).item()
        G = (C @ np.linalg.solve(z * np.eye(len(Ad)) - Ad, Bd)).item()
        values.append(1.0 / (1.0 - G * K_y))
    return np.array(values)


def ZmpReferenceStep(design: AnkleZmpLoopDesign, amplitude, duration):
    """The loop's response to a reference step of ``amplitude`` (m) on the
    linear model as run: (t (s), ZMP (m), command (rad)), one per period."""
    A, B, Cu, Du = controller_matrices(design)
    x_plant = np.zeros(len(design.Ad))
    x = np.zeros(len(A))
    steps = int(round(duration / design.time_period))
    zmp, command = np.empty(steps), np.empty(steps)
    for k in range(steps):
        zmp[k] = (design.C @ x_plant).item()
        command[k] = (Cu @ x).item() + Du[0, 1] * amplitude
        x = A @ x + B @ np.array([zmp[k], amplitude])
        x_plant = design.Ad @ x_plant + design.Bd[:, 0] * command[k]
    return design.time_period * np.arange(steps), zmp, command


def zmp_step_figures(t, zmp, amplitude, start=0.0, band=SETTLED_BAND):
    """(settle time (s) or None, undershoot (m)) of a ZMP's response
    (samples ``zmp`` at times ``t``, s) to a reference step from 0 to
    ``amplitude`` (m) at ``start`` (s).

    The settle time runs from the start to the end of the last sample
    farther than ``band`` (m) from the step, 0 if there is none, and is None
    if the last sample is still out (not settled). The undershoot is how far
    the ZMP goes the other way from 0 after the start (the non-minimum-phase
    zeros' first move), 0 if it does not.
    """
    t, zmp = np.asarray(t, dtype=float), np.asarray(zmp, dtype=float)
    after = t >= start
    period = float(t[1] - t[0]) if len(t) > 1 else 0.0
    out = np.flatnonzero(after & (np.abs(zmp - amplitude) > band))
    if not out.size:
        settle = 0.0
    elif out[-1] == len(t) - 1:
        settle = None
    else:
        settle = float(t[out[-1]] + period - start)
    against = -np.sign(amplitude) * zmp[after]
    undershoot = float(max(0.0, against.max())) if against.size else 0.0
    return settle, undershoot


def ZmpLoopFigures(design: AnkleZmpLoopDesign, step_frequency=None) -> dict:
    """The loop's figures on its linear model as run (``ZmpLoopSensitivity``,
    ``ZmpReferenceStep``), by metric name (ZMP_LOOP_FIGURES):

    - ``zmp_loop_sensitivity_dc``: |S| at DC_FREQUENCY;
    - ``zmp_loop_sensitivity_step``: |S| at ``step_frequency`` (rad/s, a
      walk's 2 pi / step period), None without one;
    - ``zmp_loop_sensitivity_peak`` and ``..._peak_frequency_rad_s``: the
      largest |S| up to the Nyquist frequency pi / T and where it is (the
      best of SENSITIVITY_SAMPLES log-spaced frequencies, refined between
      its neighbours);
    - ``zmp_loop_step_settle_time_s`` and ``zmp_loop_step_undershoot_m``:
      ``zmp_step_figures`` of the response to a STEP_AMPLITUDE reference
      step over STEP_DURATION.
    """
    T = design.time_period

    def magnitude(omega):
        return float(np.abs(ZmpLoopSensitivity(design, [omega])[0]))

    omega = np.logspace(-2, np.log10(np.pi / T), SENSITIVITY_SAMPLES)
    S = np.abs(ZmpLoopSensitivity(design, omega))
    k = int(np.argmax(S))
    peak_frequency, peak = float(omega[k]), float(S[k])
    if 0 < k < len(omega) - 1:
        w = golden_section_maximum(magnitude, omega[k - 1], omega[k + 1], 1e-9)
        if magnitude(w) > peak:
            peak_frequency, peak = w, magnitude(w)
    t, zmp, _ = ZmpReferenceStep(design, STEP_AMPLITUDE, STEP_DURATION)
    settle, undershoot = zmp_step_figures(t, zmp, STEP_AMPLITUDE)
    step = None if step_frequency is None else magnitude(step_frequency)
    values = (magnitude(DC_FREQUENCY), step, peak, peak_frequency, settle, undershoot)
    return dict(zip(ZMP_LOOP_FIGURES, values))
