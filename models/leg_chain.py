"""A humanoid leg as a serial chain of six revolute joints, and its inverse
kinematics, vectorised over many poses.

``LegChain`` reads the chain from the finalized plant once: from the floating
base (the pelvis) down to the sole frame, the fixed transforms between the
joints (welds included) and each joint's axis. Forward kinematics is then a
product of the fixed transforms and Rodrigues rotations about the axes, for
all samples at once (``poses``, also the links' frames); the inverse
kinematics is a damped Newton iteration on all samples together, with one
(N, 6, 6) batched solve per iteration and no Python loop over samples.
Joint order along the chain, axis directions and offsets are whatever the
model has; results are in ``LEG_ROLES`` order.
"""

import dataclasses

import numpy as np

from zmpwalk.models.robot_file import LEG_ROLES

# The direction in the pelvis frame a role's axis points along, up to sign.
ROLE_AXES = {
    "hip_yaw": 2,
    "hip_roll": 0,
    "hip_pitch": 1,
    "knee": 1,
    "ankle_pitch": 1,
    "ankle_roll": 0,
}


def _homogeneous(X):
    return np.asarray(X.GetAsMatrix4(), dtype=float)


def _cross_matrix(axis):
    """K with K v = axis x v."""
    return np.array(
        [[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]]
    )


def _times(R, A):
    """R @ A for rotations R (N, 3, 3) and one matrix A (3, 3) or vector A
    (3,), as a single (3N, 3) @ A product (a stacked matmul is slower)."""
    return (R.reshape(-1, 3) @ A).reshape(R.shape[:2] + A.shape[1:])


@dataclasses.dataclass
class ChainPoses:
    """Poses in the pelvis frame along a leg, for N sets of leg angles.

    Args:
        R_F: (6, N, 3, 3) each joint's frame on its parent before its
            rotation (chain order).
        R_M: (6, N, 3, 3) the same after it (rigid with the joint's child).
        p_F: (6, N, 3) the joint origins (m), common to both.
        R_Sole, p_Sole: (N, 3, 3) and (N, 3) the sole frame's.
    """

    R_F: np.ndarray
    R_M: np.ndarray
    p_F: np.ndarray
    R_Sole: np.ndarray
    p_Sole: np.ndarray

    def rows(self, mask) -> "ChainPoses":
        """The poses of the samples where the boolean ``mask`` (N,) holds."""
        return ChainPoses(
            self.R_F[:, mask],
            self.R_M[:, mask],
            self.p_F[:, mask],
            self.R_Sole[mask],
            self.p_Sole[mask],
        )


def rotation_log(R) -> np.ndarray:
    """(N, 3) rotation vectors (axis times angle, rad) of rotations (N, 3, 3)."""
    w = np.stack(
        [R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]],
        axis=1,
    )
    cos = np.clip((np.trace(R, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    sin = np.sin(angle)
    # angle / (2 sin angle) -> 1/2 as the angle -> 0 (the series' first terms).
    scale = np.where(
        sin > 1e-6, angle / (2.0 * np.maximum(sin, 1e-12)), 0.5 + angle**2 / 12
    )
    return w * scale[:, None]


def damped_step(J, rhs, damping=1e-8) -> np.ndarray:
    """Damped least squares J^T (J J^T + damping 1)^-1 rhs for Jacobians J
    (N, 6, 6) and right-hand sides rhs (N, 6, k)."""
    JJt = J @ np.transpose(J, (0, 2, 1)) + damping * np.eye(J.shape[1])
    return np.einsum("nji,njk->nik", J, np.linalg.solve(JJt, rhs), optimize=True)


class LegChain:
    """One leg of a humanoid (``HumanoidHandles``) as a serial chain.

    Args:
        plant: the finalized plant of ``handles``.
        handles: HumanoidHandles.
        side: "right" or "left".

    Attributes:
        joints: the six joints in LEG_ROLES order.
        signs: (6,) +1 or -1, the sign of each joint's axis along its role's
            direction in the pelvis frame (x for roll, y for pitch and knee,
            z for yaw) at the zero configuration.
        lower, upper: (6,) joint limits (rad), LEG_ROLES order.
        link_lengths: m, distances between consecutive joint origins along
            the chain, the hip's to the ankle's (at zero they are the thigh
            and shank when the hip and ankle axes intersect).
    """

    def __init__(self, plant, handles, side):
        robot = handles.robot_file
        names = robot.leg(side).joint_names()
        by_name = {j.name(): j for j in handles.leg_joints if j.name() in names}
        chain = self._path(plant, handles.foot_frame[side].body(), handles.pelvis)
        revolute = [j for j in chain if j.num_velocities() > 0]
        if sorted(j.name() for j in revolute) != sorted(names):
            raise robot.error(
                f"{side}_leg",
                "its joints are not the revolute joints between the floating base "
                f"and the sole frame ({', '.join(j.name() for j in revolute)})",
            )
        # Fixed transforms between the axes: fixed[i] precedes the i-th joint.
        fixed, current = [], np.eye(4)
        self.axes, chain_names = [], []
        for joint in chain:
            current = current @ _homogeneous(
                joint.frame_on_parent().GetFixedPoseInBodyFrame()
            )
            if joint.num_velocities() == 0:
                current = current @ _homogeneous(joint.X_FM())
            else:
                fixed.append(current)
                self.axes.append(np.asarray(joint.revolute_axis(), dtype=float))
                chain_names.append(joint.name())
                current = np.eye(4)
            current = current @ _homogeneous(
                joint.frame_on_child().GetFixedPoseInBodyFrame().inverse()
            )
        fixed.append(
            current @ _homogeneous(handles.foot_frame[side].GetFixedPoseInBodyFrame())
        )
        fixed = np.array(fixed)
        self.fixed = fixed
        self._fixed_R, self._fixed_p = fixed[:, :3, :3], fixed[:, :3, 3]
        self.axes = np.array(self.axes)
        self._K = np.array([_cross_matrix(a) for a in self.axes])
        self._KK = self._K @ self._K
        # Chain position of each role, and back.
        self.role_to_chain = np.array([chain_names.index(n) for n in names])
        self.chain_to_role = np.argsort(self.role_to_chain)
        self.joints = [by_name[n] for n in names]
        self.lower = np.array([j.position_lower_limits()[0] for j in self.joints])
        self.upper = np.array([j.position_upper_limits()[0] for j in self.joints])
        zero = self.poses(np.zeros((1, 6)))
        axes_P = np.einsum("kij,kj->ki", zero.R_F[:, 0], self.axes)
        self.signs = np.array(
            [
                np.sign(axes_P[self.role_to_chain[i], ROLE_AXES[role]])
                for i, role in enumerate(LEG_ROLES)
            ]
        )
        origins = zero.p_F[:, 0]
        self.link_lengths = np.linalg.norm(np.diff(origins, axis=0), axis=1)
        self.side = side

    @staticmethod
    def _path(plant, body, base):
        """The joints from ``base`` down to ``body``, base first."""
        parent_joint = {}
        for index in plant.GetJointIndices():
            joint = plant.get_joint(index)
            parent_joint[int(joint.child_body().index())] = joint
        path = []
        while body.index() != base.index():
            joint = parent_joint[int(body.index())]
            path.append(joint)
            body = joint.parent_body()
        return path[::-1]

    def poses(self, q_chain) -> ChainPoses:
        """The ChainPoses of chain-order angles q_chain (N, 6): products of
        the fixed transforms and Rodrigues' rotations R (I + s K + (1 - c)
        K^2) about the axes, rotations and translations apart."""
        n = len(q_chain)
        s, c = np.sin(q_chain), np.cos(q_chain)
        R_F, R_M, p_F = (
            np.empty((6, n, 3, 3)),
            np.empty((6, n, 3, 3)),
            np.empty((6, n, 3)),
        )
        R = np.broadcast_to(self._fixed_R[0], (n, 3, 3))
        p = np.broadcast_to(self._fixed_p[0], (n, 3))
        for i in range(6):
            if i > 0:
                p = _times(R, self._fixed_p[i]) + p
                R = _times(R, self._fixed_R[i])
            R_F[i], p_F[i] = R, p
            R = (
                R
                + s[:, i, None, None] * _times(R, self._K[i])
                + (1.0 - c[:, i, None, None]) * _times(R, self._KK[i])
            )
            R_M[i] = R
        p_Sole = _times(R, self._fixed_p[6]) + p
        return ChainPoses(R_F, R_M, p_F, _times(R, self._fixed_R[6]), p_Sole)

    def forward(self, q) -> np.ndarray:
        """(N, 4, 4) X_PelvisSole for leg angles q (N, 6), LEG_ROLES order."""
        poses = self.poses(np.asarray(q, dtype=float)[:, self.chain_to_role])
        X = np.zeros((len(q), 4, 4))
        X[:, :3, :3], X[:, :3, 3], X[:, 3, 3] = poses.R_Sole, poses.p_Sole, 1.0
        return X

    @staticmethod
    def pose_error(poses: ChainPoses, p_PelvisSole, R_PelvisSole) -> np.ndarray:
        """(N, 6) [rotation vector (rad); position (m)] from the sole's pose
        in ``poses`` to the target (the pelvis frame's axes)."""
        R_error = R_PelvisSole @ np.transpose(poses.R_Sole, (0, 2, 1))
        return np.concatenate(
            [rotation_log(R_error), p_PelvisSole - poses.p_Sole], axis=1
        )

    def jacobian(self, poses: ChainPoses) -> np.ndarray:
        """(N, 6, 6) the Jacobian in q_chain of the sole's pose (angular and
        linear velocity per unit joint rate, pelvis axes; minus that of
        ``pose_error``)."""
        w = np.transpose(
            np.einsum("knij,kj->kni", poses.R_F, self.axes, optimize=True), (1, 0, 2)
        )
        r = poses.p_Sole[:, None] - np.transpose(poses.p_F, (1, 0, 2))
        return np.concatenate([w, np.cross(w, r)], axis=2).transpose(0, 2, 1)

    def default_guess(self) -> np.ndarray:
        """(6,) a bent-knee guess in LEG_ROLES order: the knee forward, the
        hip and ankle pitched back, whatever the axis signs."""
        bend = {"hip_pitch": -0.3, "knee": 0.6, "ankle_pitch": -0.3}
        return np.array(
            [bend.get(role, 0.0) * s for role, s in zip(LEG_ROLES, self.signs)]
        )

    def solve(
        self,
        p_PelvisSole,
        R_PelvisSole=None,
        q_guess=None,
        tolerance=1e-10,
        max_iterations=50,
    ) -> np.ndarray:
        """Leg angles (N, 6), LEG_ROLES order, that put the sole frame at
        p_PelvisSole (N, 3) (m) with orientation R_PelvisSole (N, 3, 3)
        (identity if None) in the pelvis frame.

        Damped Newton on all samples at once, from ``q_guess`` ((6,) or
        (N, 6); ``default_guess`` if None), until every sample's position
        (m) and orientation (rad) error is below ``tolerance``.

        Raises:
            ValueError: samples that do not converge (out of reach) or whose
                angles leave the joint limits.
        """
        p = np.atleast_2d(np.asarray(p_PelvisSole, dtype=float))
        n = len(p)
        R = (
            np.broadcast_to(np.eye(3), (n, 3, 3))
            if R_PelvisSole is None
            else R_PelvisSole
        )
        guess = self.default_guess() if q_guess is None else np.asarray(q_guess, float)
        q = np.array(np.broadcast_to(guess, (n, 6)))[:, self.chain_to_role]
        for _ in range(max_iterations):
            poses = self.poses(q)
            error = self.pose_error(poses, p, R)
            worst = np.max(np.abs(error))
            if worst < tolerance:
                break
            q = q + damped_step(self.jacobian(poses), error[:, :, None])[:, :, 0]
        else:
            bad = np.max(np.abs(error), axis=1) >= tolerance
            reach = np.linalg.norm(p[bad] - self.fixed[0][:3, 3], axis=1).max()
            raise ValueError(
                f"{self.side} leg IK: {bad.sum()} of {n} poses did not converge "
                f"(farthest {reach:.3f} m from the hip, "
                f"leg {self.link_lengths.sum():.3f} m)"
            )
        q = q[:, self.role_to_chain]
        self.check_limits(q)
        return q

    def check_limits(self, q) -> None:
        """Raises ValueError naming the first joint whose angles in q (N, 6,
        LEG_ROLES order) leave its limits."""
        for i, joint in enumerate(self.joints):
            low, high = q[:, i].min(), q[:, i].max()
            if low < self.lower[i] or high > self.upper[i]:
                raise ValueError(
                    f"{self.side} leg IK: joint {joint.name()} reaches "
                    f"[{low:.3f}, {high:.3f}] rad, outside its limits "
                    f"[{self.lower[i]:.3f}, {self.upper[i]:.3f}]"
                )
