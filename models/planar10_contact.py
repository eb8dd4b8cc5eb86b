"""planar10's contact: the material of the sole spheres and the ground.

The sole spheres are in ``planar10.sdf``; this module gives them and the
ground a point-contact material, keeps the two feet from touching each
other, and adds the ground.
"""

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from pydrake.geometry import (
    AddContactMaterial,
    Box,
    CollisionFilterDeclaration,
    GeometrySet,
    HalfSpace,
    ProximityProperties,
    RoleAssign,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import RigidBody

from zmpwalk.models.contact import GROUND_HEIGHT

SOLE_SPHERES = 4  # contact spheres per sole, one at each corner (planar10.sdf)


@dataclass
class Planar10Contact:
    """Contact material for the sole spheres and the ground.

    Args:
        point_stiffness: point-contact stiffness of each geometry [N/m]. Two
            touching geometries combine in series, so sphere on ground is half
            of it.
        hunt_crossley_dissipation: Hunt-Crossley dissipation [s/m].
        static_friction: Coulomb static friction coefficient [-].
        dynamic_friction: Coulomb dynamic friction coefficient [-] (the only one
            the discrete solver uses).
    """

    # Standing on eight spheres, each sinks about 0.5 mm (1e5 N/m in series).
    point_stiffness: float = 2.0e5
    hunt_crossley_dissipation: float = 20.0
    static_friction: float = 1.0
    dynamic_friction: float = 1.0

    def foot_stiffness(self) -> float:
        """N/m, a flat sole's vertical stiffness on the ground: its
        SOLE_SPHERES spheres in parallel, each sphere and the ground (the
        same material) in series. A sole carrying F sinks by F / this
        (Hunt-Crossley at rest), as long as its corners share F equally."""
        return SOLE_SPHERES * self.point_stiffness / 2.0


def AddSoleContact(
    plant: MultibodyPlant,
    scene_graph: SceneGraph | None,
    feet: Iterable[RigidBody],
    contact: Planar10Contact | None = None,
    add_ground: bool = True,
) -> None:
    """Gives the collision geometries of ``feet`` the ``contact`` material
    (needs ``scene_graph``; without it they keep the defaults, which the plant
    derives from its penetration allowance), and adds a HalfSpace ground at
    z = GROUND_HEIGHT of the same material if ``add_ground``."""
    contact = contact or Planar10Contact()
    props = ProximityProperties()
    AddContactMaterial(
        dissipation=contact.hunt_crossley_dissipation,
        point_stiffness=contact.point_stiffness,
        friction=CoulombFriction(contact.static_friction, contact.dynamic_friction),
        properties=props,
    )
    if scene_graph is not None:
        sole_geometries = []
        for foot in feet:
            for geometry_id in plant.GetCollisionGeometriesForBody(foot):
                scene_graph.AssignRole(
                    plant.get_source_id(), geometry_id, props, RoleAssign.kReplace
                )
                sole_geometries.append(geometry_id)
        # The inner sole edges are 4 cm apart; never let the feet touch each
        # other when the swing foot passes the stance foot.
        scene_graph.collision_filter_manager().Apply(
            CollisionFilterDeclaration().ExcludeWithin(GeometrySet(sole_geometries))
        )
    if add_ground and plant.geometry_source_is_registered():
        X_WGround = RigidTransform([0.0, 0.0, GROUND_HEIGHT])
        plant.RegisterCollisionGeometry(
            plant.world_body(), X_WGround, HalfSpace(), "ground", props
        )
        plant.RegisterVisualGeometry(
            plant.world_body(),
            RigidTransform([0.0, 0.0, GROUND_HEIGHT - 0.005]),
            Box(6.0, 1.0, 0.01),
            "ground_visual",
            np.array([0.8, 0.8, 0.75, 1.0]),
        )
