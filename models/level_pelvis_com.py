"""The whole-body CoM and spatial momentum of a humanoid with a level
pelvis, from its leg angles and rates, vectorised over samples.

With the pelvis level and every joint but the 12 leg joints at fixed angles
(the held joints at their posture, the ankle bushings undeflected), each body
is rigid either with the pelvis or with the child of one leg joint: the
model is 13 rigid segments. With m_i, c_i and I_i the mass, the CoM (in the
joint's mobilized frame M_i) and the rotational inertia about that CoM (in
M_i) of all the bodies that move with joint i's child and not with the next
joint's, and segment 0 the pelvis's, read from the plant once,

    p_WCom = p_WPelvis + (m_0 c_0 + sum_i m_i (R_PMi c_i + p_PMi)) / m,
    h_O = sum_i [R_PMi I_i R_PMi^T w_i + m_i p_WCi x v_WCi;  m_i v_WCi],

the spatial momentum about the world origin O, where the angular velocity
w_i of segment i is the sum of a_j q'_j over the joints j from the pelvis to
i (a_j the joint's axis in the pelvis frame, the pelvis not turning) and its
CoM's velocity v_WCi = v_WPelvis + sum_j q'_j a_j x (p_PCi - p_PMj). The
frames X_PMi are the leg chains' (``LegChain.poses``).
"""

import numpy as np
from pydrake.multibody.tree import BodyIndex

from zmpwalk.models.robot_file import SIDES


def _parent_joints(plant) -> dict:
    """Body index -> the joint whose child it is."""
    joints = (plant.get_joint(i) for i in plant.GetJointIndices())
    return {int(j.child_body().index()): j for j in joints}


def _segment(body, parents, segment_of_joint, pelvis) -> int:
    """The segment ``body`` moves with: its nearest leg joint up the tree,
    0 for the pelvis."""
    b = int(body.index())
    while b != pelvis:
        if b not in parents:
            raise ValueError(f"body {body.name()} is not carried by the pelvis")
        joint = parents[b]
        if int(joint.index()) in segment_of_joint:
            return segment_of_joint[int(joint.index())]
        b = int(joint.parent_body().index())
    return 0


class LevelPelvisCom:
    """The CoM and momentum of ``plant`` for leg angles and a level pelvis.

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
        parents, pelvis = _parent_joints(plant), int(handles.pelvis.index())
        # Per segment, in the pelvis frame P (at the world origin): mass,
        # first moment, and rotational inertia about P's origin.
        mass, moment = np.zeros(13), np.zeros((13, 3))
        inertia = np.zeros((13, 3, 3))
        for i in range(1, plant.num_bodies()):  # all but the world
            body = plant.get_body(BodyIndex(i))
            m = body.get_mass(context)
            if m == 0.0:
                continue
            segment = _segment(body, parents, segment_of_joint, pelvis)
            X_PB = body.EvalPoseInWorld(context)
            p_BoBcm = body.CalcCenterOfMassInBodyFrame(context)
            p_PBcm = X_PB @ p_BoBcm
            M_BBcm_P = (
                body.CalcSpatialInertiaInBodyFrame(context)
                .Shift(p_BoBcm)
                .ReExpress(X_PB.rotation())
            )
            mass[segment] += m
            moment[segment] += m * p_PBcm
            inertia[segment] += M_BBcm_P.CalcRotationalInertia().CopyToFullMatrix3()
            inertia[segment] += m * _point_inertia(p_PBcm)
        self.total_mass = mass.sum()
        c = moment / np.where(mass > 0.0, mass, 1.0)[:, None]
        # About each segment's CoM (the parallel-axis theorem).
        inertia -= mass[:, None, None] * np.array([_point_inertia(ci) for ci in c])
        self._pelvis_moment = moment[0]
        self._pelvis_mass, self._pelvis_com = mass[0], c[0]
        self._leg_moments, self._legs = {}, {}
        for s, side in enumerate(SIDES):
            chain = chains[side]
            angles = np.array([[j.get_angle(context) for j in chain.joints]])
            poses = chain.poses(angles[:, chain.chain_to_role])
            rows = slice(1 + 6 * s, 7 + 6 * s)
            R_PM, p_PM = poses.R_M[:, 0], poses.p_F[:, 0]
            m_p = moment[rows] - mass[rows, None] * p_PM
            # m_i c_i in M_i: the CoM's first moment about the joint.
            self._leg_moments[side] = (
                mass[rows],
                np.einsum("kji,kj->ki", R_PM, m_p),
            )
            self._legs[side] = (
                mass[rows],
                np.einsum("kji,kj->ki", R_PM, c[rows] - p_PM),
                np.einsum("kji,kjl,klm->kim", R_PM, inertia[rows], R_PM),
            )

    def Calc(self, q_legs, p_WPelvis) -> np.ndarray:
        """(N, 3) p_WCom (m) for leg angles q_legs (N, 12; leg_joints order:
        LEG_ROLES, right leg then left; rad) and pelvis positions p_WPelvis
        (N, 3) (m), the pelvis level."""
        com = self.com_in_pelvis(self.leg_poses(q_legs))
        return np.asarray(p_WPelvis, dtype=float) + com

    def leg_poses(self, q_legs) -> dict:
        """{side: ChainPoses} of leg angles q_legs (N, 12, as ``Calc``)."""
        q_legs = np.asarray(q_legs, dtype=float)
        return {
            side: self.chains[side].poses(
                q_legs[:, 6 * s : 6 * s + 6][:, self.chains[side].chain_to_role]
            )
            for s, side in enumerate(SIDES)
        }

    def com_in_pelvis(self, poses) -> np.ndarray:
        """(N, 3) the CoM in the pelvis frame (m) for the legs' ``poses``
        ({side: ChainPoses})."""
        n = len(poses[SIDES[0]].p_Sole)
        moment = np.broadcast_to(self._pelvis_moment, (n, 3)).copy()
        for side in SIDES:
            m, m_c = self._leg_moments[side]
            moment += np.einsum("knij,kj->ni", poses[side].R_M, m_c, optimize=True)
            moment += np.tensordot(m, poses[side].p_F, axes=1)
        return moment / self.total_mass

    def com_jacobian(self, poses) -> dict:
        """{side: (N, 3, 6)} d com_in_pelvis / d q_chain of each leg (chain
        order): joint j moves the CoM of everything below it, a_j x (sum
        m_i (p_PCi - p_PMj)) / m over the segments i from j on."""
        out = {}
        for side in SIDES:
            chain, pose = self.chains[side], poses[side]
            m, m_c = self._leg_moments[side]
            m_p = (
                np.einsum("knij,kj->kni", pose.R_M, m_c, optimize=True)
                + m[:, None, None] * pose.p_F
            )
            tail = np.cumsum(m_p[::-1], axis=0)[::-1]
            tail_mass = np.cumsum(m[::-1])[::-1]
            a = np.einsum("knij,kj->kni", pose.R_F, chain.axes, optimize=True)
            lever = tail - tail_mass[:, None, None] * pose.p_F
            out[side] = np.transpose(np.cross(a, lever), (1, 2, 0)) / self.total_mass
        return out

    def CalcMomentum(self, q_legs, v_legs, p_WPelvis, v_WPelvis) -> np.ndarray:
        """(N, 6) the spatial momentum [L_O (N m s), P (kg m/s)] about the
        world origin, world axes, for leg angles and rates q_legs, v_legs
        (N, 12; as ``Calc``; rad, rad/s) and the level pelvis's position and
        velocity p_WPelvis, v_WPelvis (N, 3) (m, m/s)."""
        return self._momentum(self.leg_poses(q_legs), v_legs, p_WPelvis, v_WPelvis)

    def CalcComAndMomentum(self, q_legs, v_legs, p_WPelvis, v_WPelvis):
        """(``Calc``, ``CalcMomentum``) of the same samples, the legs' poses
        computed once."""
        poses = self.leg_poses(q_legs)
        p_WCom = np.asarray(p_WPelvis, dtype=float) + self.com_in_pelvis(poses)
        return p_WCom, self._momentum(poses, v_legs, p_WPelvis, v_WPelvis)

    def _momentum(self, leg_poses, v_legs, p_WPelvis, v_WPelvis) -> np.ndarray:
        p_WPelvis = np.asarray(p_WPelvis, dtype=float)
        v_WPelvis = np.asarray(v_WPelvis, dtype=float)
        p_WC0 = p_WPelvis + self._pelvis_com
        L = self._pelvis_mass * np.cross(p_WC0, v_WPelvis)
        P = self._pelvis_mass * v_WPelvis
        for s, side in enumerate(SIDES):
            chain, poses = self.chains[side], leg_poses[side]
            order = chain.chain_to_role
            qd = np.asarray(v_legs)[:, 6 * s : 6 * s + 6][:, order].T  # (6, N)
            twist = (
                np.einsum("knij,kj->kni", poses.R_F, chain.axes, optimize=True)
                * qd[..., None]
            )
            w = np.cumsum(twist, axis=0)
            # sum_j q'_j a_j x p_PMj, to subtract from w_i x p_PCi.
            offset = np.cumsum(np.cross(twist, poses.p_F), axis=0)
            m, c_M, I_M = self._legs[side]
            p_PC = np.einsum("knij,kj->kni", poses.R_M, c_M, optimize=True) + poses.p_F
            v_WC = v_WPelvis + np.cross(w, p_PC) - offset
            w_M = np.einsum("knji,knj->kni", poses.R_M, w, optimize=True)
            Iw = np.einsum(
                "knij,knj->kni",
                poses.R_M,
                np.einsum("kij,knj->kni", I_M, w_M, optimize=True),
            )
            L += np.sum(
                Iw + m[:, None, None] * np.cross(p_WPelvis + p_PC, v_WC), axis=0
            )
            P += np.tensordot(m, v_WC, axes=1)
        return np.hstack([L, P])


def _point_inertia(p) -> np.ndarray:
    """(3, 3) the rotational inertia of a unit mass at p about the origin,
    |p|^2 1 - p p^T."""
    return np.dot(p, p) * np.eye(3) - np.outer(p, p)
