"""The whole-body CoM of a humanoid with a level pelvis, from its leg angles,
vectorised over samples.

With the pelvis level and every joint but the 12 leg joints at fixed angles
(the held joints at their posture, the ankle bushings undeflected), each body
is rigid either with the pelvis or with the child of one leg joint. The CoM
of the tree is then

    p_WCom = p_WPelvis + (m_0 c_0 + sum_i m_i (R_PMi c_i + p_PMi)) / m,

over the 12 leg joints i, with m_i and c_i the mass and the CoM (in the
joint's mobilized frame M_i) of all the bodies that move with joint i's child
and not with the next joint's, m_0 and c_0 those of the bodies rigid with the
pelvis, and m the total mass: read from the plant once. The frames X_PMi are
the leg chains' (``LegChain.poses``), for all samples at once.
"""

import numpy as np
from pydrake.multibody.tree import BodyIndex

from zmpwalk.models.robot_file import SIDES


def _parent_joints(plant) -> dict:
    """Body index -> the joint whose child it is."""
    joints = (plant.get_joint(i) for i in plant.GetJointIndices())
    return {int(j.child_body().index()): j for j in joints}


class LevelPelvisCom:
    """The CoM of ``plant`` for leg angles and a level pelvis position.

    Args:
        plant: the finalized (kinematic) plant of ``handles``.
        handles: HumanoidHandles.
        chains: {side: LegChain} of the two legs.
        positions: plant positions (num_positions) holding the fixed joints'
            angles (the legs' and the floating joint's entries are ignored).

    Raises:
        ValueError: a body with mass that is not carried by the pelvis.
    """

    def __init__(self, plant, handles, chains, positions):
        self.chains = chains
        context = plant.CreateDefaultContext()
        q = np.array(positions, dtype=float)
        start = handles.floating_joint.position_start()
        q[start : start + 7] = [1.0, 0, 0, 0, 0, 0, 0]
        plant.SetPositions(context, q)
        # Segment 0 is the pelvis; 1 + 6 s + k the child of side s's k-th
        # joint along its chain.
        segment_of_joint = {}
        for s, side in enumerate(SIDES):
            chain = chains[side]
            for k in range(6):
                joint = chain.joints[chain.chain_to_role[k]]
                segment_of_joint[int(joint.index())] = 1 + 6 * s + k
        mass, moment = np.zeros(13), np.zeros((13, 3))
        parents, pelvis = _parent_joints(plant), int(handles.pelvis.index())
        for i in range(1, plant.num_bodies()):  # all but the world
            body = plant.get_body(BodyIndex(i))
            m = body.get_mass(context)
            if m == 0.0:
                continue
            segment, b = None, i
            while segment is None and b != pelvis:
                if b not in parents:
                    raise ValueError(f"body {body.name()} is not carried by the pelvis")
                joint = parents[b]
                segment = segment_of_joint.get(int(joint.index()))
                b = int(joint.parent_body().index())
            segment = segment or 0
            X_PB = body.EvalPoseInWorld(context)  # the pelvis is at the origin
            mass[segment] += m
            moment[segment] += m * (X_PB @ body.CalcCenterOfMassInBodyFrame(context))
        self.total_mass = mass.sum()
        # The legs' segments: m_i c_i in M_i, from the chains' frames at the
        # angles of ``context``.
        self._pelvis_moment = moment[0]
        self._leg_moments = {}
        for s, side in enumerate(SIDES):
            chain = chains[side]
            angles = np.array([[j.get_angle(context) for j in chain.joints]])
            poses = chain.poses(angles[:, chain.chain_to_role])
            rows = slice(1 + 6 * s, 7 + 6 * s)
            m_p = moment[rows] - mass[rows, None] * poses.p_F[:, 0]
            self._leg_moments[side] = (
                mass[rows],
                np.einsum("kji,kj->ki", poses.R_M[:, 0], m_p),
            )

    def Calc(self, q_legs, p_WPelvis) -> np.ndarray:
        """(N, 3) p_WCom (m) for leg angles q_legs (N, 12; leg_joints order:
        LEG_ROLES, right leg then left; rad) and pelvis positions p_WPelvis
        (N, 3) (m), the pelvis level."""
        q_legs = np.asarray(q_legs, dtype=float)
        moment = np.broadcast_to(self._pelvis_moment, (len(q_legs), 3)).copy()
        for s, side in enumerate(SIDES):
            chain = self.chains[side]
            poses = chain.poses(q_legs[:, 6 * s : 6 * s + 6][:, chain.chain_to_role])
            m, m_c = self._leg_moments[side]
            moment += np.einsum("knij,kj->ni", poses.R_M, m_c)
            moment += np.tensordot(m, poses.p_F, axes=1)
        return np.asarray(p_WPelvis, dtype=float) + moment / self.total_mass
