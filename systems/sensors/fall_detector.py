"""The fall detector: ends a simulation when the robot falls.

A fall (a trunk tipping over or sinking, hundreds of milliseconds) takes far
longer than a control period, so the trunk is checked every
FALL_CHECK_PERIOD, from the plant's state vector (no body poses copied into
Python), and a fall ends the run from inside the diagram: the check's event
handler returns ``EventStatus.ReachedTermination``, and the Simulator's
``AdvanceTo`` returns early with ``kReachedTerminationCondition``.
"""

import math

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

# s: each check is a Python callback; a fall is seen within 25 ms of its
# threshold crossing, five of the walks' control periods.
FALL_CHECK_PERIOD = 0.025


class FallDetector(LeafSystem):
    """Records the time of a fall, the trunk below ``min_height`` or tilted
    past ``max_tilt``, and ends the simulation there.

    .. pydrake_system::

        name: FallDetector
        input_ports:
        - plant_state

    plant_state: the plant's [q; v].

    Args:
        num_states: the size of plant_state.
        trunk_pose: x -> (height m, tilt rad) of the trunk, from the plant's
            state x = [q; v] (its positions first: ``QuaternionBaseTrunkPose``,
            or a planar robot's).
        min_height: m.
        max_tilt: rad.
        period: s, how often it looks.
    """

    def __init__(self, num_states, trunk_pose, min_height, max_tilt, period):
        super().__init__()
        self._trunk_pose = trunk_pose
        self._min_height, self._max_tilt = float(min_height), float(max_tilt)
        self._state_port = self.DeclareVectorInputPort("plant_state", num_states)
        self._fall_time = self.DeclareDiscreteState(np.array([math.nan]))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._check)

    def get_plant_state_input_port(self):
        return self._state_port

    def fall_time(self, context) -> float | None:
        """s, when the robot fell in ``context`` (this system's), or None."""
        t = context.get_discrete_state(self._fall_time).GetAtIndex(0)
        return None if math.isnan(t) else t

    def _check(self, context, discrete_state):
        height, tilt = self._trunk_pose(self._state_port.Eval(context))
        if height < self._min_height or abs(tilt) > self._max_tilt:
            discrete_state.get_mutable_vector(self._fall_time).SetAtIndex(
                0, context.get_time()
            )
            return EventStatus.ReachedTermination(self, "the robot fell")
        return EventStatus.Succeeded()


def QuaternionBaseTrunkPose(position_start):
    """q -> (height, tilt) of a body on a quaternion floating joint whose
    positions [qw, qx, qy, qz, x, y, z] start at ``position_start``: its
    height z and the angle between its z axis and the world's, arccos R_zz,
    R_zz = (qw^2 - qx^2 - qy^2 + qz^2) / |q|^2 (the state's quaternion need
    not be unit)."""
    i = int(position_start)

    def trunk_pose(q):
        # Python floats: numpy's scalars would cost more than the arithmetic.
        w, x, y, z, _, _, height = q[i : i + 7].tolist()
        r_zz = (w * w - x * x - y * y + z * z) / (w * w + x * x + y * y + z * z)
        return height, math.acos(min(1.0, max(-1.0, r_zz)))

    return trunk_pose


def AddFallDetector(
    builder, plant, trunk_pose, min_height, max_tilt, period=FALL_CHECK_PERIOD
):
    """Adds a FallDetector ("fall_detector") reading ``plant``'s state."""
    detector = builder.AddNamedSystem(
        "fall_detector",
        FallDetector(
            plant.num_multibody_states(), trunk_pose, min_height, max_tilt, period
        ),
    )
    builder.Connect(
        plant.get_state_output_port(), detector.get_plant_state_input_port()
    )
    return detector
