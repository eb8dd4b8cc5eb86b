"""Tests of the contact facts: sole corners, convex hull, signed support margin."""

import numpy as np
import pytest

from zmpwalk.models.contact import (
    Sole,
    convex_hull,
    support_interval_margin,
    support_margin,
    support_margins,
)

SOLE = Sole(heel=0.1, toe=0.14, width=0.12)


def test_sole_corners_span_the_rectangle():
    """The corners reach heel, toe and both half widths, counter-clockwise."""
    c = SOLE.corners_F(height=-0.02)
    assert c[:, 0].min() == -0.1 and c[:, 0].max() == 0.14
    assert c[:, 1].min() == -0.06 and c[:, 1].max() == 0.06
    assert np.all(c[:, 2] == -0.02)
    assert SOLE.length == pytest.approx(0.24, abs=1e-15)
    # Shoelace area is positive for counter-clockwise order.
    x, y = c[:, 0], c[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area == pytest.approx(0.24 * 0.12, rel=1e-12)


def test_hull_of_two_feet_drops_the_inner_corners():
    """Two soles side by side: the hull keeps the 4 outer corners only."""
    left = SOLE.corners_F() + [0.0, 0.1, 0.0]
    right = SOLE.corners_F() + [0.0, -0.1, 0.0]
    hull = convex_hull(np.vstack([left, right]))
    assert len(hull) == 4
    assert sorted(map(tuple, np.round(hull, 12))) == sorted(
        [(-0.1, -0.16), (0.14, -0.16), (0.14, 0.16), (-0.1, 0.16)]
    )


def test_margin_is_the_signed_euclidean_distance_to_the_edge():
    """Inside: distance to the nearest edge. Outside near a corner: the
    distance to the corner (a half-plane test would give the larger of the
    two axis overshoots only)."""
    hull = convex_hull(SOLE.corners_F())
    assert support_margin([0.0, 0.0], hull) == pytest.approx(0.06, abs=1e-15)
    assert support_margin([0.13, 0.0], hull) == pytest.approx(0.01, abs=1e-15)
    assert support_margin([0.0, 0.08], hull) == pytest.approx(-0.02, abs=1e-15)
    assert support_margin([0.17, 0.10], hull) == pytest.approx(-0.05, abs=1e-15)


def test_interval_margin():
    """The sagittal support interval: the nearer end, signed."""
    m = support_interval_margin([0.0, 0.12, 0.2, -0.15], -0.1, 0.14)
    np.testing.assert_allclose(m, [0.1, 0.02, -0.06, -0.05], atol=1e-15)


def _segment_distance(p, a, b):
    """m, distance of point p to the segment a-b (closed form)."""
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.hypot(*(p - a - t * (b - a))))


def test_batched_margins_are_the_distances_to_each_rows_hull():
    """Two randomly placed, turned soles per row, each loaded or not, and a
    random point: the batched margin is the distance to the nearest edge of
    the hull (Andrew's chain) of the loaded soles' corners, positive when
    the point is left of every counter-clockwise edge, to 1e-12 m; NaN for a
    row with no loaded sole."""
    rng = np.random.default_rng(4)
    n = 400
    corners = np.empty((n, 8, 2))
    for k in range(n):
        for f in range(2):
            yaw = rng.uniform(-0.3, 0.3)
            R = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
            offset = rng.uniform(-0.2, 0.2, 2) + [0.0, 0.1 * (2 * f - 1)]
            corners[k, 4 * f : 4 * f + 4] = SOLE.corners_F()[:, :2] @ R.T + offset
    loaded = np.repeat(rng.uniform(size=(n, 2)) < 0.7, 4, axis=1)
    points = rng.uniform(-0.4, 0.4, (n, 2))
    margins = support_margins(points, corners, loaded)
    for k in range(n):
        if not loaded[k].any():
            assert np.isnan(margins[k])
            continue
        hull = convex_hull(corners[k][loaded[k]])
        edges = list(zip(hull, np.roll(hull, -1, axis=0)))
        distance = min(_segment_distance(points[k], a, b) for a, b in edges)
        inside = all(
            (b - a)[0] * (points[k] - a)[1] - (b - a)[1] * (points[k] - a)[0] >= 0.0
            for a, b in edges
        )
        expected = distance if inside else -distance
        assert margins[k] == pytest.approx(expected, abs=1e-12)
