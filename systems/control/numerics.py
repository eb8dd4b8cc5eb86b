"""The few dense-matrix and scalar tools the stabilizer's design needs, in
numpy: scipy.linalg and scipy.optimize take 0.3 s to import, a fifth of a
walk's start-up, for a 4 x 4 matrix exponential, a block-diagonal matrix and
a one-dimensional maximum. Tested against scipy and closed forms
(tests/test_numerics.py).
"""

import numpy as np


def expm(M):
    """The matrix exponential of the small square matrix ``M``: its Taylor
    series to order 20 on M / 2^s, ||M / 2^s||_1 <= 1/4 (the truncation is
    below 1e-30 there), squared s times."""
    M = np.asarray(M, dtype=float)
    norm = np.linalg.norm(M, 1)
    s = max(0, int(np.ceil(np.log2(norm / 0.25)))) if norm > 0.0 else 0
    A = M / 2.0**s
    term = result = np.eye(len(M))
    for k in range(1, 21):
        term = term @ A / k
        result = result + term
    for _ in range(s):
        result = result @ result
    return result


def block_diag(*blocks):
    """The block-diagonal matrix of the 2-D ``blocks``."""
    blocks = [np.atleast_2d(np.asarray(b, dtype=float)) for b in blocks]
    out = np.zeros(np.sum([b.shape for b in blocks], axis=0))
    i = j = 0
    for b in blocks:
        out[i : i + b.shape[0], j : j + b.shape[1]] = b
        i, j = i + b.shape[0], j + b.shape[1]
    return out


def golden_section_maximum(f, low, high, tolerance):
    """The x in [low, high] where the unimodal ``f`` is largest, to
    ``tolerance`` (golden-section search)."""
    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    a, b = float(low), float(high)
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tolerance:
        if fc > fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = f(d)
    return 0.5 * (a + b)
