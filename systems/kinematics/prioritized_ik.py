"""Task-priority pseudo-inverse, damped: Shibuya et al. eqs. 2-3 for any levels.

Eq. 2 with two tasks, c above t:
    dq = J_c^+ x_c + (I - J_c^+ J_c) J~_t^+ (x_t - J_t J_c^+ x_c),
    J~_t = J_t (I - J_c^+ J_c)                                          (eq. 3)
For any number of levels the same recursion reads, with Z_k an orthonormal
basis of the null space of the levels above (Z_0 = I; Z_k Z_k^T is the
projector I - J^+ J of eq. 3, and (J_k Z_k Z_k^T)^+ = Z_k (J_k Z_k)^+):
    dq = sum_k Z_k (J_k Z_k)^+ (x_k - J_k dq_above).

Damping. Each level's pseudo-inverse is s / (s^2 + lambda^2) on its singular
values s, with lambda^2 = lambda_max^2 (1 - (s_min / epsilon)^2) once the
smallest, s_min, drops below epsilon, and zero above (Nakamura and Hanafusa's
damped least squares). The null space handed down is the exact one, from the
same SVD, so a lower level never disturbs a higher one to first order; the
damping only shortens the higher level's own step.
"""

import numpy as np

# Singular values below this are rank loss: their directions go to the levels
# below (units of J, per unit of q).
RANK_TOLERANCE = 1e-10


def _svd(A):
    # LAPACK's driver directly: numpy.linalg.svd costs 3-4x as much on 9 x 9.
    # Imported here: scipy.linalg takes 0.2 s to import, and the humanoid's
    # jobs never call this.
    from scipy.linalg.lapack import dgesdd

    U, s, Vt, info = dgesdd(A, compute_uv=1, full_matrices=1)
    if info != 0:
        raise RuntimeError(f"SVD did not converge (LAPACK info {info})")
    return U, s, Vt


def damped_level(A, singular_threshold, max_damping):
    """The damped pseudo-inverse of one level's restricted Jacobian A = J_k Z_k.

    Returns:
        (A_pinv, null): A_pinv is the damped pseudo-inverse (cols x rows), null
        an orthonormal basis of A's null space (cols x nullity).
    """
    U, s, Vt = _svd(A)
    k = len(s)
    s_min = s[-1] if k else 0.0
    # The floor keeps an exact zero singular value at gain 0 undamped.
    damping2 = 1e-300
    if s_min < singular_threshold:
        damping2 += max_damping**2 * (1.0 - (s_min / singular_threshold) ** 2)
    gains = s / (s * s + damping2)
    rank = int(np.count_nonzero(s > RANK_TOLERANCE))
    return (Vt[:k].T * gains) @ U[:, :k].T, Vt[rank:].T


class PrioritizedFactors:
    """Eqs. 2-3 for one task Jacobian J, ready to apply to any task vector.

    ``levels`` holds per level (rows, J_k, P_k) with P_k = Z_k (J_k Z_k)^+
    (damped). ``M`` is the whole map dq = M x when no cut applies (see
    prioritized_solve).

    Short cut for a square J (as many task rows as coordinates). Ordered by
    priority and written in the bases [range, Z_k], J is block lower
    triangular with the blocks J_k Z_k on its diagonal; the inverse of a block
    triangular matrix holds the blocks' inverses, so none of them has a
    singular value below J's smallest. If that is above the damping
    threshold, no level is damped or rank deficient, each is met exactly, and
    M is simply J^-1: one SVD instead of one per level. The levels are then
    built only if a cut needs them.

    Args:
        J: task Jacobian (rows x n).
        levels: index arrays of J's rows, highest priority first; rows in no
            level are ignored.
        singular_threshold: epsilon, where damping starts (units of J).
        max_damping: lambda_max, the damping at a singular value of zero.
    """

    def __init__(self, J, levels, singular_threshold, max_damping):
        self._J = J
        self._rows = levels
        self._threshold = singular_threshold
        self._max_damping = max_damping
        self._levels = None
        self.M = None
        if J.shape[0] == J.shape[1] and sum(len(r) for r in levels) == len(J):
            U, s, Vt = _svd(J)
            if s[-1] >= singular_threshold:
                self.M = (Vt.T / s) @ U.T
        if self.M is None:
            self.M = self.build_levels()

    @property
    def levels(self) -> list:
        if self._levels is None:
            self.build_levels()
        return self._levels

    def build_levels(self) -> np.ndarray:
        """Factors each level in turn; returns M built from them."""
        J = self._J
        m, n = J.shape
        Z = None
        M = np.zeros((n, m))
        self._levels = []
        for rows in self._rows:
            if len(rows) == 0:
                continue
            J_k = J[rows]
            A = J_k if Z is None else J_k @ Z
            A_pinv, null = damped_level(A, self._threshold, self._max_damping)
            P_k = A_pinv if Z is None else Z @ A_pinv
            self._levels.append((rows, J_k, P_k))
            # dq = M x + P_k (x_k - J_k M x), as a matrix.
            M += P_k @ (np.eye(m)[rows] - J_k @ M)
            Z = null if Z is None else Z @ null
            if Z.shape[1] == 0:
                break
        return M


def prioritized_solve(
    factors: PrioritizedFactors, x, max_error=np.inf, max_step=np.inf
) -> np.ndarray:
    """dq = sum over levels of Z_k (J_k Z_k)^+ (x_k - J_k dq_above): eq. 2.

    Where the task vector x has an entry above max_error or dq one above
    max_step, each level's error is cut to max_error and its share of dq to
    max_step (largest entries). A share lies in the null space of the levels
    above, so cutting it leaves their solution alone.
    """
    dq = factors.M @ x
    if np.abs(x).max() <= max_error and np.abs(dq).max() <= max_step:
        return dq
    dq = np.zeros(factors.M.shape[0])
    for rows, J_k, P_k in factors.levels:
        r = x[rows] - J_k @ dq
        largest = np.abs(r).max()
        if largest > max_error:
            r *= max_error / largest
        step = P_k @ r
        largest = np.abs(step).max()
        if largest > max_step:
            step *= max_step / largest
        dq += step
    return dq
