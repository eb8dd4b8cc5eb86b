"""Foot-ground contact: gravity, the flat ground, the loaded-foot threshold,
the sole rectangle and the support polygon.

These are facts of the robots and their world, shared by the planners (where
the ZMP may go), the sensors (which feet count in the measured ZMP) and the
metrics (how far the ZMP is from the edge of the support).
"""

import dataclasses

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    HalfSpace,
    ProximityProperties,
    SceneGraphConfig,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction

GRAVITY = 9.81  # m/s^2, along -z of the world.
GROUND_HEIGHT = 0.0  # m, z of the flat ground.

# N: a foot counts as loaded, in the measured ZMP and in the support polygon
# alike, when its ground normal force exceeds this. The parts below the
# humanoid's F/T sensors (1 kg per foot) load the sensor with their inertia
# while the foot swings, up to 27 N at lift-off on kaynov-ten-steps (the
# artifact Kaynov Sec. V reports for OpenHRP); 30 N keeps that out and is
# 5 % of the humanoid's weight.
LOADED_FOOT_FORCE = 30.0


@dataclasses.dataclass(frozen=True)
class Sole:
    """A flat rectangular sole in its foot frame F (x forward, y left, z up,
    origin on the sole plane below the ankle).

    Args:
        heel: m, from the ankle back to the heel edge.
        toe: m, from the ankle forward to the toe edge (Shibuya's l_tip).
        width: m, across the sole, centred on the ankle.
    """

    heel: float
    toe: float
    width: float

    @property
    def length(self) -> float:
        return self.heel + self.toe

    def corners_F(self, height: float = 0.0) -> np.ndarray:
        """(4, 3) corners, counter-clockwise seen from above, at z = height."""
        half = 0.5 * self.width
        return np.array(
            [
                [-self.heel, -half, height],
                [self.toe, -half, height],
                [self.toe, half, height],
                [-self.heel, half, height],
            ]
        )


@dataclasses.dataclass
class SoleContact:
    """The contact material of the humanoids' soles and of their ground: a
    point contact sphere at each sole corner.

    Args:
        stiffness: N/m, point-contact stiffness of each sphere. The sole on
            the floor must be much stiffer than the ankle compliance, which is
            the compliance of Kaynov's model: at 1e6 the four corner spheres
            gave the HRP-2 class foot a roll stiffness of 1e4 N m/rad, in
            series with the bushing's 5e3, and a lightly damped rocking mode
            of its own that no pattern could follow open-loop (95 mm walking
            RMS ZMP error against 4.6 mm at 1e7, with the same pattern and
            feed-forward).
        dissipation: s/m, Hunt-Crossley dissipation of each sphere.
        relaxation_time: s, used instead when the plant uses "sap".
        friction: static and dynamic Coulomb friction coefficient.
        sphere_radius: m, the corner spheres.
    """

    stiffness: float = 1.0e7
    dissipation: float = 20.0
    relaxation_time: float = 0.01
    friction: float = 1.0
    sphere_radius: float = 0.005

    def proximity_properties(self) -> ProximityProperties:
        props = ProximityProperties()
        AddContactMaterial(
            dissipation=self.dissipation,
            point_stiffness=self.stiffness,
            friction=CoulombFriction(self.friction, self.friction),
            properties=props,
        )
        props.AddProperty("material", "relaxation_time", self.relaxation_time)
        return props


def AddGround(plant, material: SoleContact | None = None):
    """Adds the ground half-space, its surface at z = GROUND_HEIGHT, with the
    soles' contact ``material`` (only if the plant has a SceneGraph)."""
    material = material or SoleContact()
    if plant.geometry_source_is_registered():
        plant.RegisterCollisionGeometry(
            plant.world_body(),
            RigidTransform([0.0, 0.0, GROUND_HEIGHT]),
            HalfSpace(),
            "ground",
            material.proximity_properties(),
        )


def point_contact_scene_graph_config() -> SceneGraphConfig:
    """SceneGraph for robots with point contact only: no default hydroelastic
    modulus or resolution hint, so the ground half space is not offered to
    deformable contact (which warns that it cannot use a half space)."""
    config = SceneGraphConfig()
    config.default_proximity_properties.hydroelastic_modulus = None
    config.default_proximity_properties.resolution_hint = None
    return config


def convex_hull(points) -> np.ndarray:
    """Counter-clockwise convex hull of 2-D points (Andrew's monotone chain)."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)[:, :2]))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def support_margin(point, hull) -> float:
    """Signed distance (m) of a 2-D ``point`` to the edge of the convex polygon
    ``hull`` (counter-clockwise vertices): positive inside, negative outside.

    Inside it is the distance to the nearest edge; outside, minus the
    distance to the nearest point of the polygon (not the most violated
    half-plane, which understates it near a corner).
    """
    hull = np.asarray(hull, dtype=float)
    return float(support_margins(np.asarray(point)[None], hull[None])[0])


def support_margins(points, vertices, used=None) -> np.ndarray:
    """``support_margin`` of each 2-D point (N, 2) to the convex hull of its
    row of vertices (N, K, 2), of those ``used`` ((N, K) bool; all if None);
    NaN for a row with fewer than two. Vectorised: the hull's edges are the
    pairs a -> b of used vertices with every used vertex left of or on the
    line (collinear vertices split an edge, which changes no distance)."""
    p = np.asarray(points, dtype=float)[:, None, :2]
    V = np.asarray(vertices, dtype=float)[..., :2]
    n, k = V.shape[:2]
    used = np.ones((n, k), dtype=bool) if used is None else np.asarray(used, bool)
    i, j = np.nonzero(~np.eye(k, dtype=bool))
    a, edge = V[:, i], V[:, j] - V[:, i]
    # edge x (V - a), expanded (no (N, pairs, K, 2) difference); the pair's
    # own ends count as on the line.
    ex, ey = edge[..., 0, None], edge[..., 1, None]
    cross = ex * V[:, None, :, 1] - ey * V[:, None, :, 0]
    cross -= ex * a[..., 1, None] - ey * a[..., 0, None]
    ends = (np.arange(k) == i[:, None]) | (np.arange(k) == j[:, None])
    length = np.sqrt(np.sum(edge * edge, axis=2))
    is_edge = (
        used[:, i]
        & used[:, j]
        & (length > 0.0)
        & np.all((cross >= 0.0) | ~used[:, None, :] | ends, axis=2)
    )
    length = np.where(is_edge, length, 1.0)
    # Inward normals of the counter-clockwise edges.
    normal = np.stack([-edge[..., 1], edge[..., 0]], axis=2) / length[..., None]
    inside = np.min(np.where(is_edge, np.sum((p - a) * normal, axis=2), np.inf), 1)
    s = np.clip(np.sum((p - a) * edge, axis=2) / length**2, 0.0, 1.0)
    nearest = a + s[..., None] * edge
    gap = np.sqrt(np.sum((p - nearest) ** 2, axis=2))
    outside = -np.min(np.where(is_edge, gap, np.inf), axis=1)
    margin = np.where(inside >= 0.0, inside, outside)
    return np.where(is_edge.any(axis=1), margin, np.nan)


def support_interval_margin(x, x_min, x_max):
    """Signed distance (m) of x to the ends of [x_min, x_max], the sagittal
    support polygon: positive inside, negative outside. Vectorised."""
    x = np.asarray(x, dtype=float)
    return np.minimum(x - np.asarray(x_min), np.asarray(x_max) - x)
