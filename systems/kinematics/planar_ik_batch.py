"""planar10's whole-walk IK in closed form: the waist and the soles given at
every sample, the trunk upright and the feet flat.

With the waist (the hip axes' point, the base joint's [x, z]) as the first
task and the trunk pitch fixed, each leg is a two-link chain from the hip to
the ankle axis, which sits ANKLE_HEIGHT above the sole point S of a flat
foot; ``planar10.leg_ik`` solves it with the knee bent forward. This is the
solution the prioritised Newton iteration of ``planar_ik.PlanarIkSolver``
(task point ``waist``) converges to on a reachable target, where all nine
task rows are met (tests/test_planar_ik_batch.py checks one against the
other), without its per-sample iterations: a 20 s walk at 5 ms solves in a
fraction of a second, which is what the offline pattern
(``systems/pattern/planar_pattern``) needs in each of its correction passes.
"""

import numpy as np

from zmpwalk.models.planar10 import ANKLE_HEIGHT, Planar10, leg_ik

_LEGS = ("left", "right")  # JOINT_NAMES order: three joints per leg.


class PlanarWaistIk:
    """The closed-form IK of one planar10 in ``plant`` for a whole walk.

    It has the calling convention of the humanoid's batch IK
    (``whole_body_motion.SolveWholeBodyMotion``): ``plant``,
    ``CreateScratchContext()`` and ``SolveBatch``.

    Args:
        plant: a finalized plant holding planar10 alone.
        robot: its handles.
        trunk_pitch: rad, the trunk's pitch about world -y at every sample.
    """

    def __init__(self, plant, robot: Planar10, trunk_pitch: float = 0.0):
        self.plant = plant
        self.robot = robot
        self.trunk_pitch = float(trunk_pitch)
        self._base = robot.floating_joint.position_start()
        joints = [joint.position_start() for joint in robot.leg_joints]
        self._leg_rows = {
            side: joints[3 * i : 3 * i + 3] for i, side in enumerate(_LEGS)
        }
        self._lower = plant.GetPositionLowerLimits()
        self._upper = plant.GetPositionUpperLimits()

    def CreateScratchContext(self):
        return self.plant.CreateDefaultContext()

    def SolveBatch(self, p_WWaist, p_WFeet) -> np.ndarray:
        """Plant positions (M, 9) with the waist at ``p_WWaist`` and each
        sole point S at ``p_WFeet[side]``, feet flat.

        Args:
            p_WWaist: (M, 3) the waist point [x, y, z] (m); y is ignored.
            p_WFeet: {"left": (M, 3), "right": (M, 3)} the sole points (m),
                as ``swing_foot.sample_feet`` gives them; y is ignored.

        Raises:
            ValueError: an ankle out of the leg's reach, or a joint past the
                plant's limits.
        """
        p_WWaist = np.asarray(p_WWaist, dtype=float)
        q = np.zeros((len(p_WWaist), self.plant.num_positions()))
        q[:, self._base] = p_WWaist[:, 0]
        q[:, self._base + 1] = p_WWaist[:, 2]
        q[:, self._base + 2] = self.trunk_pitch
        for side, rows in self._leg_rows.items():
            p_HA = np.column_stack(
                [
                    p_WFeet[side][:, 0] - p_WWaist[:, 0],
                    p_WFeet[side][:, 2] + ANKLE_HEIGHT - p_WWaist[:, 2],
                ]
            )
            q[:, rows] = [leg_ik(p, self.trunk_pitch) for p in p_HA]
        outside = (q < self._lower) | (q > self._upper)
        if outside.any():
            k, i = np.argwhere(outside)[0]
            raise ValueError(
                f"PlanarWaistIk: position {i} = {q[k, i]:.4f} past its limits "
                f"at sample {k}"
            )
        return q
