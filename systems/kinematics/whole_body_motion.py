"""A planned whole-body motion: the nominal robot's q, v and v' along a walk.

The pattern stage plans the CoM and the feet; the whole-body IK turns every
sample into the robot's positions q. Velocities and accelerations are the
second-order central differences of the samples (one-sided at the ends),
mapped through Drake's q' -> v map, so a floating base with a quaternion is
handled as the plant defines it. The motion is what the multibody ZMP and the
inverse dynamics of the planned walk are computed from.
"""

import dataclasses

import numpy as np


@dataclasses.dataclass
class WholeBodyMotion:
    """Sampled positions, velocities and accelerations of a plant.

    Args:
        t: sample times (s), shape (M,), evenly spaced.
        q: positions, shape (M, num_positions), in the plant's order.
        v: generalized velocities, shape (M, num_velocities).
        vdot: generalized accelerations, shape (M, num_velocities).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    vdot: np.ndarray

    @property
    def dt(self) -> float:
        return float(self.t[1] - self.t[0])


def MotionFromPositions(plant, context, t, q) -> WholeBodyMotion:
    """v and v' of sampled positions ``q`` by central differences.

    Args:
        plant: the finalized MultibodyPlant the positions belong to.
        context: a scratch context of ``plant``.
        t: evenly spaced sample times (s), shape (M,).
        q: positions, shape (M, num_positions).
    """
    t = np.asarray(t, dtype=float)
    dt = float(t[1] - t[0])
    qdot = np.gradient(q, dt, axis=0)
    shaping = _shaping_positions(plant)
    if np.all(q[:, shaping] == q[0, shaping]):
        # The map is then the same at every sample, and the positions it
        # depends on have zero rates: their columns meet only zeros, and the
        # other entries are ones and zeros, so the product is exact (the
        # same numbers as the per-sample map).
        plant.SetPositions(context, q[0])
        N = np.column_stack(
            [plant.MapQDotToVelocity(context, e) for e in np.eye(len(q[0]))]
        )
        v = qdot @ N.T
    else:
        v = np.empty((len(t), plant.num_velocities()))
        for k in range(len(t)):
            plant.SetPositions(context, q[k])
            v[k] = plant.MapQDotToVelocity(context, qdot[k])
    return WholeBodyMotion(t, q, v, np.gradient(v, dt, axis=0))


def SolveWholeBodyMotion(ik, t, p_WCom, p_WFeet, q_guess=None) -> WholeBodyMotion:
    """The nominal robot's motion that puts its CoM on ``p_WCom`` and its
    foot frames on ``p_WFeet`` at every sample.

    Args:
        ik: a whole-body IK (``HumanoidCentroidalIk``): ``plant``,
            ``CreateScratchContext()`` and ``SolveBatch(p_WCom, p_WFeet)``,
            which takes ``q_guess=`` if one is given.
        t: sample times (s), shape (M,).
        p_WCom: CoM positions (m), shape (M, 3).
        p_WFeet: {"left": (M, 3), "right": (M, 3)} foot-frame positions (m).
        q_guess: positions (M, num_positions) the IK starts from (a nearby
            motion's), or None.
    """
    guess = {} if q_guess is None else {"q_guess": q_guess}
    q = ik.SolveBatch(p_WCom, p_WFeet, **guess)
    return MotionFromPositions(ik.plant, ik.CreateScratchContext(), t, q)


def _shaping_positions(plant) -> np.ndarray:
    """Indices of the positions the q' -> v map depends on: a quaternion
    floating joint's quaternion, and all of any other joint's positions but
    a revolute's or prismatic's (their map is the identity)."""
    indices = []
    for i in plant.GetJointIndices():
        joint = plant.get_joint(i)
        kind, start = joint.type_name(), joint.position_start()
        if kind == "quaternion_floating":
            indices.extend(range(start, start + 4))  # then the position's v = p'
        elif kind not in ("revolute", "prismatic"):
            indices.extend(range(start, start + joint.num_positions()))
    return np.array(indices, dtype=int)
