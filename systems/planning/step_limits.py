"""What a step adjustment may do: its parameters and where a landing may be."""

import dataclasses

import numpy as np


@dataclasses.dataclass
class StepAdjustmentParams:
    """The step adjuster's parameters (``step_adjuster``).

    Args:
        deadband: m, per axis, the DCM deviation from the adjusted plan left
            to the stabilizer: above the estimate's error in an unpushed
            walk (at most 1.1 cm on the default walk), below a push worth a
            step. Above it the axis engages; it disengages below half of it.
        freeze_time: s, before touchdown: the landing no longer moves, and
            the swing foot's offset has reached it.
        home_share: the share of a landing's offset the next step keeps
            (in [0, 1)): the plan goes home geometrically, translated while
            it does, so a robot behind its plan is not asked to catch up in
            one step.
        max_stance_width: m, the widest lateral distance between the soles'
            origins a step may make; None: the foot separation and 40 % of
            the robot's max_step_length.
        max_reach: m, how far ahead of or behind the CoM request at
            touchdown a foot may land (the swing leg's reach, the knee bent
            enough to take the landing); None: 35 % of the robot's
            max_step_length.
    """

    deadband: float = 0.03
    freeze_time: float = 0.1
    home_share: float = 0.7
    max_stance_width: float | None = None
    max_reach: float | None = None

    def check(self, fail):
        for name in ("deadband", "freeze_time"):
            if not getattr(self, name) >= 0.0:
                fail(name, f"must be >= 0, got {getattr(self, name)}")
        if not 0.0 <= self.home_share < 1.0:
            fail("home_share", f"must be in [0, 1), got {self.home_share}")
        for name in ("max_stance_width", "max_reach"):
            value = getattr(self, name)
            if value is not None and not value > 0.0:
                fail(name, f"must be > 0 m, got {value}")


@dataclasses.dataclass(frozen=True)
class StepBounds:
    """Where a landing may be, and how far the ankle can move the ZMP.

    Args:
        max_length: m, along x from the stance sole's origin.
        max_reach: m, along x from the CoM request at touchdown.
        min_width, max_width: m, the lateral distance from the stance sole's
            origin (min_width: no crossing, no swing-foot collision).
        ankle_room: m, [back, front, lateral] the ZMP's room on the stance
            sole from its origin, a margin in from the edges.
        stand_lateral: m, its lateral room standing on both soles, from
            their midpoint.
    """

    max_length: float
    max_reach: float
    min_width: float
    max_width: float
    ankle_room: tuple
    stand_lateral: float

    def clip(self, landing, planned, stance, swing_is_left, com) -> np.ndarray:
        """``landing`` [x, y] (m) moved inside the bounds, for the swing
        foot planned to land at ``planned``, the stance sole at ``stance``
        and the CoM request ``com`` at touchdown. The planned landing is
        always allowed: the bounds only limit how far a step moves."""
        side = 1.0 if swing_is_left else -1.0
        low = max(stance[0] - self.max_length, com[0] - self.max_reach)
        high = min(stance[0] + self.max_length, com[0] + self.max_reach)
        x = np.clip(landing[0], min(low, planned[0]), max(high, planned[0]))
        width = side * (planned[1] - stance[1])
        dy = np.clip(
            side * (landing[1] - stance[1]),
            min(self.min_width, width),
            max(self.max_width, width),
        )
        return np.array([x, stance[1] + side * dy])
