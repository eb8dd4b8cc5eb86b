"""The ZMP a planned motion of the whole multibody robot needs.

The cart-table model puts the robot's mass at its CoM at a constant height;
the real robot swings 10 kg legs, and the ground must also supply the rate of
their angular momentum. For any motion of the robot in the air or on flat
ground, Newton and Euler for the whole body give the ground reaction that the
motion needs: with h_O = [L_O, P] the spatial momentum about the world origin
O and p_C the CoM,

    F = P' - m g_W,            N_O = L_O' - p_C x (m g_W),

the force and the moment about O that the ground must exert (nothing else
touches the robot). The ZMP is the point of the ground plane z = z_g where
this wrench has no horizontal moment:

    x_zmp = (z_g F_x - N_y) / F_z,     y_zmp = (N_x + z_g F_y) / F_z.

For a point mass at constant height this is the cart-table ZMP x - (z/g) x''
(tests/test_multibody_zmp.py checks both that and a Drake inverse dynamics).
The momentum is evaluated on the nominal plant at the motion's samples; its
rate is the second-order central difference.
"""

import dataclasses

import numpy as np

from zmpwalk.models.contact import GROUND_HEIGHT
from zmpwalk.systems.kinematics.whole_body_motion import WholeBodyMotion


@dataclasses.dataclass
class GroundWrench:
    """The ground reaction a motion needs, one row per sample.

    Args:
        force: F (N), shape (M, 3), in world axes.
        moment: N_O (N m) about the world origin, shape (M, 3).
        p_WCom: the CoM (m), shape (M, 3).
    """

    force: np.ndarray
    moment: np.ndarray
    p_WCom: np.ndarray

    def zmp(self, ground_height: float = GROUND_HEIGHT) -> np.ndarray:
        """[x, y] (m) of the ZMP on the plane z = ground_height, shape (M, 2)."""
        F, N, h = self.force, self.moment, ground_height
        return np.column_stack(
            [(h * F[:, 0] - N[:, 1]) / F[:, 2], (N[:, 0] + h * F[:, 1]) / F[:, 2]]
        )


def CalcGroundWrench(plant, context, motion: WholeBodyMotion) -> GroundWrench:
    """Newton-Euler for the whole body along ``motion`` (module docstring).

    Args:
        plant: the finalized (nominal) MultibodyPlant of the motion.
        context: a scratch context of ``plant``.
        motion: the sampled motion.
    """
    samples = len(motion.t)
    momentum = np.empty((samples, 6))
    p_WCom = np.empty((samples, 3))
    origin = np.zeros(3)
    for k in range(samples):
        plant.SetPositions(context, motion.q[k])
        plant.SetVelocities(context, motion.v[k])
        h = plant.CalcSpatialMomentumInWorldAboutPoint(context, origin)
        momentum[k, :3] = h.rotational()
        momentum[k, 3:] = h.translational()
        p_WCom[k] = plant.CalcCenterOfMassPositionInWorld(context)
    weight = plant.CalcTotalMass(context) * plant.gravity_field().gravity_vector()
    return GroundWrenchFromMomentum(momentum, p_WCom, motion.dt, weight)


def GroundWrenchFromMomentum(momentum, p_WCom, dt, weight) -> GroundWrench:
    """Newton-Euler for the whole body (module docstring) from its sampled
    spatial momentum about the world origin.

    Args:
        momentum: [L_O, P] (M, 6) (N m s, kg m/s), world axes.
        p_WCom: the CoM (M, 3) (m).
        dt: s, the sample period.
        weight: m g_W (N), the whole body's weight vector.
    """
    rate = np.gradient(momentum, dt, axis=0)
    force = rate[:, 3:] - weight
    moment = rate[:, :3] - np.cross(p_WCom, weight)
    return GroundWrench(force, moment, p_WCom)
