"""Tests of the stabilizer design's numerics (zmpwalk.systems.control.numerics)
against scipy and closed forms."""

import numpy as np
import pytest
import scipy.linalg

from zmpwalk.systems.control.compliant_ankle import LinearizeCompliantAnkle
from zmpwalk.systems.control.numerics import (
    block_diag,
    expm,
    golden_section_maximum,
)


def test_expm_is_scipys():
    """The design's matrix exponential equals scipy.linalg.expm on the
    design's own augmented plant times T (1e-15 relative to its largest
    entry) and on random 5 x 5 matrices of entries 1e-3 to 10 (1e-13: both
    lose digits to the squarings as the norm grows), and on a nilpotent
    matrix (exp = I + N + N^2 / 2); exp(0) = I."""
    # The compliant-ankle pendulum of tests/test_ankle_zmp_lqr.py.
    lin = LinearizeCompliantAnkle(56.8, 0.709, 5000.0, 150.0, foot_mass=1.2)
    A, B = lin.A(), lin.B()
    n = A.shape[0]
    augmented = np.block([[A, B], [np.zeros((1, n + 1))]]) * 0.005  # the control period
    rng = np.random.default_rng(4)
    matrices = [(augmented, 1e-15)] + [
        (scale * rng.standard_normal((5, 5)), 1e-13) for scale in (1e-3, 0.1, 1.0, 10.0)
    ]
    for M, tolerance in matrices:
        expected = scipy.linalg.expm(M)
        error = np.abs(expm(M) - expected).max() / np.abs(expected).max()
        assert error < tolerance
    N = np.array([[0.0, 2.0, -1.0], [0.0, 0.0, 3.0], [0.0, 0.0, 0.0]])
    # N^3 = 0: exp(N) = I + N + N^2 / 2, the closed form.
    np.testing.assert_allclose(expm(N), np.eye(3) + N + N @ N / 2, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(expm(np.zeros((3, 3))), np.eye(3))


def test_golden_section_finds_the_maximum():
    """The golden-section search finds the maximum of a smooth unimodal
    function to its tolerance, at an interior point and at an end."""
    at = golden_section_maximum(lambda x: -((x - 0.3) ** 2), 0.0, 1.0, 1e-10)
    assert at == pytest.approx(0.3, abs=1e-9)
    at = golden_section_maximum(lambda x: np.sin(x), 2.0, 3.0, 1e-10)
    assert at == pytest.approx(2.0, abs=1e-9)


def test_block_diag_is_scipys():
    """block_diag equals scipy.linalg.block_diag, blocks of any shape."""
    blocks = (np.ones((2, 3)), [[5.0]], np.arange(4.0).reshape(2, 2))
    np.testing.assert_array_equal(block_diag(*blocks), scipy.linalg.block_diag(*blocks))
