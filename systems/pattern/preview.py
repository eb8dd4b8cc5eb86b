"""Kajita's preview control of the ZMP (Kajita et al. 2003), in numpy and Drake.

The cart-table model, per axis: state x = [x, x', x''], jerk input u, exact
at the sample period T:
    x_{k+1} = A x_k + B u_k,  p_k = C x_k,
    A = [[1, T, T^2/2], [0, 1, T], [0, 0, 1]],  B = [T^3/6, T^2/2, T]^T,
    C = [1, 0, -z_c/g].

Without integral action (Kim's comparison, Sec. IV), the cost is
sum Qe (p_k - p_ref(k))^2 + x_k^T Qx x_k + R u_k^2. P solves the DARE for
Q = C^T Qe C + Qx I, and S = R + B^T P B. The value function x^T P x - 2 x^T g_k
gives g_k = C^T Qe p_ref(k) + Ac^T g_{k+1}, so
    u_k = -Gx x_k + sum_{j=1..N} Gp(j) p_ref(k+j),
    Gx = S^-1 B^T P A,  Gp(j) = S^-1 B^T (Ac^T)^(j-1) C^T Qe,  Ac = A - B Gx.
With infinite preview, sum_j Gp(j) = Gx[0]: a CoM at rest on a constant
reference needs u = 0. Cut at N the sum falls short. The slow closed-loop
poles sit at exp(-T sqrt(g/z_c)), the cart-table zero mirrored, so the gains
decay with the time constant sqrt(z_c/g) = 0.29 s. With Kim's settings the sum
falls short by 0.8 %, and the CoM settles at 0.992 of a constant reference:
7 mm short at x = 0.9 m (most of the 6.4 mm mean error on kim-three-steps) and
3 m short at 400 m. ``tail=True`` adds the missing mass,
sum_{j>N} Gp(j) = S^-1 B^T (Ac^T)^N (I - Ac^T)^-1 C^T Qe, to Gp(N). That is the
exact infinite-preview law for a reference that holds its last previewed value,
and it mirrors ``convolution_online(tail=True)``.

With integral action (Katayama's augmented system, as in Kajita 2003), the
state is [e_k, dx_k], with e = p - p_ref and d the difference in k:
    At = [[1, C A], [0, A]],  Bt = [C B; B],  It = [1, 0, 0, 0]^T,
    cost sum Qe e_k^2 + dx^T Qx dx + R du^2,  St = R + Bt^T Pt Bt,
    [Gi, Gx] = St^-1 Bt^T Pt At,  Gd(j) = -St^-1 Bt^T (Atc^T)^(j-1) Pt It,
    du_k = -Gi e_k - Gx dx_k - sum_j Gd(j) dp_ref(k+j).
Summed over k this is Kajita's u_k = -Gi sum_{i<=k} e_i - Gx x_k -
sum Gd(j) p_ref(k+j), plus a constant. Here the law runs in the difference form
on the state [x_k, u_{k-1}], started at rest (u_{-1} = 0, x_{-1} = x_0). That
equals the summed law with the error sum started at
-(Gx x_0 + sum_j Gd(j) p_ref(j-1)) / Gi, not at 0. A zero start is consistent
only if x_0 = 0 and the reference is 0 over the whole first window. On
kim-three-steps the ZMP moves at 0.92 s, inside the first 1.6 s window, and a
zero start costs a 0.1 m ZMP error in the first samples. Past the window
dp_ref = 0 for a held reference, so this form needs no tail.

Preview window: both laws read w_k = [p_ref(k), ..., p_ref(k+N)], N + 1
samples, which is ``ZmpReferenceSource(preview_samples=N + 1).zmp_preview``.
The weight of p_ref(k) is 0 in both laws (in the integral law, Gi + Gd(1) = 0
because At's first column is It), so the laws depend on p_ref(k+1..k+N) only.

Either law is, per axis, z_{k+1} = F z_k + G v_k and u_k = L z_k + v_k, with
the feedforward v_k = Gw . w_k. So the numpy pattern is a correlation followed
by an LTI filter, and in Drake a discrete ``AffineSystem`` (linear, plus the
constant CoM height on its output; the tests build it from ``PreviewGains``).
"""

import dataclasses

import numpy as np
from pydrake.math import DiscreteAlgebraicRiccatiEquation

from zmpwalk.systems.pattern.com_pattern import ComPattern

PREVIEW_TIME = 1.6  # Kim's (and Kajita's) preview length (s).


def cart_table_model(dt: float, com_height: float, gravity: float = 9.81):
    """(A, B, C) of the cart table, exact at dt (s); z_c in m, g in m/s^2."""
    A = np.array([[1.0, dt, dt**2 / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([[dt**3 / 6], [dt**2 / 2], [dt]])
    C = np.array([[1.0, 0.0, -com_height / gravity]])
    return A, B, C


def preview_steps(dt: float, preview_time: float = PREVIEW_TIME) -> int:
    """N, the future samples of the law: round(preview_time / dt)."""
    return int(round(preview_time / dt))


def preview_window_samples(dt: float, preview_time: float = PREVIEW_TIME) -> int:
    """N + 1, the ``preview_samples`` to give ``ZmpReferenceSource``."""
    return preview_steps(dt, preview_time) + 1


@dataclasses.dataclass(frozen=True)
class PreviewGains:
    """Gains of one preview law and its per-axis realization.

    Args:
        integral: True for Kajita's law with integral action.
        A, B, C: the cart-table model.
        P: the DARE solution (3x3, or 4x4 for the augmented system).
        Q, R: its weights.
        Gx: state gain (3,) [1/s^3, 1/s^2, 1/s].
        Gp: preview gains (N,) of the law without integral action, sign +;
            Gp[-1] includes ``tail_gain``. None with integral action.
        Gi: integral gain, or None.
        Gd: Kajita's preview gains (N,) with integral action, sign -; or None.
        tail_gain: the sum of Gp(j) past the window, added to Gp(N) (0 when
            not applied).
        F, G, L, Gw: the realization z' = F z + G v, u = L z + v, v = Gw . w.
    """

    integral: bool
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    P: np.ndarray
    Q: np.ndarray
    R: float
    Gx: np.ndarray
    Gp: np.ndarray | None
    Gi: float | None
    Gd: np.ndarray | None
    tail_gain: float
    F: np.ndarray
    G: np.ndarray
    L: np.ndarray
    Gw: np.ndarray

    @property
    def preview_steps(self) -> int:
        return len(self.Gw) - 1

    def rest_state(self, com0) -> np.ndarray:
        """Realization state (n, 2) of a CoM at rest at com0 [x, y] (m)."""
        z0 = np.zeros((len(self.F), 2))
        z0[0] = com0
        return z0


def preview_gains(
    dt: float,
    com_height: float,
    gravity: float = 9.81,
    preview_time: float = PREVIEW_TIME,
    integral: bool = False,
    Qe: float = 1.0,
    Qx: float = 0.0,
    R: float = 1e-6,
    tail: bool = False,
    steps: int | None = None,
    integral_gain: bool = True,
) -> PreviewGains:
    """Preview gains for sample period dt (s) and CoM height z_c (m).

    Args:
        preview_time: preview length (s); N = round(preview_time / dt) unless
            ``steps`` gives N.
        Qe: weight of the ZMP error [1/m^2]. Qx: weight of the state. R:
            weight of the jerk [s^6/m^2].
        tail: without integral action, add the gains past the window to
            Gp(N) (see the module docstring); no effect with integral action.
        integral_gain: with ``integral``, False drops Gi from Kajita's summed
            law, u_k = -Gx x_k - sum_j Gd(j) p_ref(k+j): Kim's comparison
            ("the integral gain G_i was not considered", Sec. IV).
    """
    N = preview_steps(dt, preview_time) if steps is None else int(steps)
    A, B, C = cart_table_model(dt, com_height, gravity)
    Rm = np.array([[R]])
    if not integral:
        Q = Qe * C.T @ C + Qx * np.eye(3)
        P = DiscreteAlgebraicRiccatiEquation(A, B, Q, Rm)
        S = R + (B.T @ P @ B).item()
        Gx = (B.T @ P @ A).ravel() / S
        Ac = A - B @ Gx[None, :]
        # Gp(j) = S^-1 B^T (Ac^T)^(j-1) C^T Qe, j = 1..N.
        Gp = np.empty(N)
        column = Qe * C.T
        for j in range(N):
            Gp[j] = (B.T @ column).item() / S
            column = Ac.T @ column
        tail_gain = 0.0
        if tail:
            # column = (Ac^T)^N C^T Qe now.
            tail_gain = (B.T @ np.linalg.solve(np.eye(3) - Ac.T, column)).item() / S
            Gp[-1] += tail_gain
        return PreviewGains(
            integral=False,
            A=A,
            B=B,
            C=C,
            P=P,
            Q=Q,
            R=R,
            Gx=Gx,
            Gp=Gp,
            Gi=None,
            Gd=None,
            tail_gain=tail_gain,
            F=Ac,
            G=B,
            L=-Gx[None, :],
            Gw=np.concatenate([[0.0], Gp]),
        )

    At = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
    Bt = np.vstack([C @ B, B])
    It = np.array([[1.0], [0.0], [0.0], [0.0]])
    Q = np.diag([Qe, Qx, Qx, Qx])
    P = DiscreteAlgebraicRiccatiEquation(At, Bt, Q, Rm)
    S = R + (Bt.T @ P @ Bt).item()
    K = (Bt.T @ P @ At).ravel() / S
    Gi, Gx = K[0], K[1:]
    Atc = At - Bt @ K[None, :]
    Gd = np.empty(N)
    column = P @ It
    for j in range(N):
        Gd[j] = -(Bt.T @ column).item() / S
        column = Atc.T @ column
    # Difference form on z = [x_k, u_{k-1}], x_{k-1} = A^-1 (x_k - B u_{k-1}).
    A_inv = np.linalg.inv(A)
    L_x = -Gi * C.ravel() - Gx + Gx @ A_inv
    L_u = 1.0 - (Gx @ A_inv @ B).item()
    L = np.concatenate([L_x, [L_u]])[None, :]
    F = np.block([[A + B @ L[:, :3], B * L_u], [L]])
    G = np.vstack([B, [[1.0]]])
    # -sum_j Gd(j) (w_j - w_{j-1}) + Gi w_0.
    Gw = np.concatenate([[0.0], -Gd]) - np.concatenate([-Gd, [0.0]])
    Gw[0] += Gi
    gains = PreviewGains(
        integral=True,
        A=A,
        B=B,
        C=C,
        P=P,
        Q=Q,
        R=R,
        Gx=Gx,
        Gp=None,
        Gi=float(Gi),
        Gd=Gd,
        tail_gain=0.0,
        F=F,
        G=G,
        L=L,
        Gw=Gw,
    )
    if integral_gain:
        return gains
    # Kajita's summed law without Gi needs no difference form: state x_k.
    return dataclasses.replace(
        gains,
        Gi=None,
        F=A - B @ Gx[None, :],
        G=B,
        L=-Gx[None, :],
        Gw=np.concatenate([[0.0], -Gd]),
    )


def preview_pattern(
    zmp_ref,
    dt: float,
    com_height: float,
    gravity: float = 9.81,
    preview_time: float = PREVIEW_TIME,
    integral: bool = False,
    Qe: float = 1.0,
    R: float = 1e-6,
    *,
    Qx: float = 0.0,
    tail: bool = False,
    integral_gain: bool = True,
    com0=None,
    gains: PreviewGains | None = None,
) -> ComPattern:
    """The preview-control CoM for reference samples zmp_ref (M, 2) (m).

    Sample k is at t = k dt. The CoM starts at rest at com0 (default
    zmp_ref[0]), and the reference holds its last value past its end. There
    is no loop over samples: the feedforward is a correlation and the closed
    loop an LTI filter (``scipy.signal.lfilter``). ``gains`` overrides the
    settings; the others are those of ``preview_gains``.
    """
    reference = np.asarray(zmp_ref, dtype=float)
    if gains is None:
        gains = preview_gains(
            dt,
            com_height,
            gravity,
            preview_time,
            integral,
            Qe=Qe,
            Qx=Qx,
            R=R,
            tail=tail,
            integral_gain=integral_gain,
        )
    import scipy.signal  # only here: it costs half a second to import

    M, N = len(reference), gains.preview_steps
    padded = np.vstack([reference, np.repeat(reference[-1:], N, axis=0)])
    feedforward = np.column_stack(
        [
            scipy.signal.correlate(
                padded[:, a], gains.Gw, mode="valid", method="direct"
            )
            for a in (0, 1)
        ]
    )
    com0 = reference[0] if com0 is None else np.asarray(com0, dtype=float)
    z0 = gains.rest_state(com0)
    # z = z0 + d with d_0 = 0, and F z0 = z0 + G L z0 at rest, so
    # d_{k+1} = F d_k + G (v_k + L z0).
    drive = feedforward + gains.L @ z0
    z = _zero_state_response(gains.F, gains.G, drive) + z0
    return ComPattern(
        t=dt * np.arange(M),
        zmp_ref=reference,
        com=z[:, 0],
        com_v=z[:, 1],
        com_a=z[:, 2],
    )


def _zero_state_response(F, G, drive):
    """States (M, n, 2) of z_{k+1} = F z_k + G v_k, z_0 = 0, v of shape (M, 2).

    In the complex Schur basis F = U T U^H each state is a first-order filter
    driven by the input and the states below it, so n ``lfilter`` calls give
    the exact response. A transfer-function ``lfilter`` on the poles near 1
    lost 1e-9 m; this stays within 1e-13 m of a long-double loop.
    """
    import scipy.signal

    T, U = scipy.linalg.schur(F.astype(complex), output="complex")
    h = (U.conj().T @ G).ravel()
    n, samples = len(F), len(drive)
    drive = np.ascontiguousarray(drive.T)  # (2, M): filter along the last axis.
    y = np.zeros((n, 2 * samples), dtype=complex)
    for i in reversed(range(n)):
        source = h[i] * drive.reshape(-1) + T[i, i + 1 :] @ y[i + 1 :]
        y[i] = scipy.signal.lfilter(
            [0.0, 1.0], [1.0, -T[i, i]], source.reshape(2, samples), axis=-1
        ).reshape(-1)
    return (U @ y).real.reshape(n, 2, samples).transpose(2, 0, 1)
