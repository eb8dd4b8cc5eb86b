"""The planned joint references, re-solved where a step adjustment moved the
CoM or the feet.

While the step adjuster leaves the plan alone, the joints get the planned
references (the whole-body IK of the plan with its compliance feed-forward)
at no cost. While it adjusts, the whole-body IK (``SolveBatch``, Newton from
the plan's own solution) is solved for the adjusted CoM and feet, and the
change of the leg angles it makes, q_IK(adjusted) - q_IK(planned), is added
to the planned references: the feed-forward of the plan stays on. A request
the legs can't reach, or that leaves a joint's limits, holds the last
solution that could.
"""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from zmpwalk.models.robot_file import SIDES

N_LEGS = 12


class AdjustedJointPattern(LeafSystem):
    """The planned leg references plus the IK's change for the adjusted CoM
    and feet.

    .. pydrake_system::

        name: AdjustedJointPattern
        input_ports:
        - planned_state
        - com_ref
        - right_foot
        - left_foot
        - adjusting
        output_ports:
        - desired_state

    ``planned_state`` is the plan's [q_d (12), v_d (12)] (rad, rad/s);
    ``com_ref`` and the feet [x, y, z] (m) are the adjusted requests;
    ``adjusting`` is 1 while they differ from the plan. ``desired_state``
    is ``planned_state`` plus the change [dq, (dq - dq_last) / period].

    Args:
        ik: the nominal robot's HumanoidCentroidalIk.
        planned_q: (M, nq) the plan's whole-body positions at ``period``,
            as the IK solved them.
        period: s.
    """

    def __init__(self, ik, planned_q, period):
        super().__init__()
        self._ik, self._planned_q, self._period = ik, planned_q, period
        self._legs = [joint.position_start() for joint in ik.robot.leg_joints]
        self._last = len(planned_q) - 1
        self._planned_port = self.DeclareVectorInputPort("planned_state", 2 * N_LEGS)
        self._com_port = self.DeclareVectorInputPort("com_ref", 3)
        self._foot_ports = {
            side: self.DeclareVectorInputPort(f"{side}_foot", 3) for side in SIDES
        }
        self._adjusting_port = self.DeclareVectorInputPort("adjusting", 1)
        # [dq (12), its rate (12)]
        self._state = self.DeclareDiscreteState(2 * N_LEGS)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self._desired_port = self.DeclareVectorOutputPort(
            "desired_state",
            BasicVector(2 * N_LEGS),
            self._CalcDesired,
            prerequisites_of_calc={
                self._planned_port.ticket(),
                self.xd_ticket(),
            },
        )

    def get_planned_state_input_port(self):
        return self._planned_port

    def get_com_ref_input_port(self):
        return self._com_port

    def get_foot_input_port(self, side):
        return self._foot_ports[side]

    def get_adjusting_input_port(self):
        return self._adjusting_port

    def get_desired_state_output_port(self):
        return self._desired_port

    def _CalcDesired(self, context, output):
        change = context.get_discrete_state(self._state).get_value()
        output.SetFromVector(self._planned_port.Eval(context) + change)

    def _Update(self, context, discrete_state):
        state = context.get_discrete_state(self._state).get_value().copy()
        change = np.zeros(N_LEGS)
        if self._adjusting_port.Eval(context)[0] > 0.5:
            k = min(int(round(context.get_time() / self._period)), self._last)
            planned = self._planned_q[k]
            guess = planned.copy()
            guess[self._legs] += state[:N_LEGS]
            feet = {
                side: port.Eval(context)[None]
                for side, port in self._foot_ports.items()
            }
            try:
                q = self._ik.SolveBatch(
                    self._com_port.Eval(context)[None], feet, 1e-6, guess[None], 1e-8
                )[0]
                change = q[self._legs] - planned[self._legs]
            except (RuntimeError, ValueError):  # out of reach: hold
                change = state[:N_LEGS]
        state[N_LEGS : 2 * N_LEGS] = (change - state[:N_LEGS]) / self._period
        state[:N_LEGS] = change
        discrete_state.get_mutable_vector(self._state).SetFromVector(state)
