"""Pushes: external forces on a body, the disturbance of push-recovery tests.

A push is a horizontal force (fx, fy) in the world frame, held for
``duration`` from ``time`` on and applied at the body's centre of mass, so it
adds no moment about it. ``PushSource`` outputs the pushes acting now as the
``std::vector<ExternallyAppliedSpatialForce>`` that a MultibodyPlant's
``applied_spatial_force`` input takes; ``AddPushes`` wires it. A discrete
plant samples that input at the start of each step, so a push whose time and
duration are multiples of the plant's step delivers exactly its nominal
impulse ``(fx, fy) duration``.

Where in the gait a push lands is read from the walk's ``ContactSchedule``
(``push_metrics``): the contact phase it starts in and, while walking, the
fraction of the step cycle (single support then the double support after it)
that has passed.
"""

import dataclasses

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

from zmpwalk.systems.planning.contact_schedule import PHASE_NAMES, SINGLE


@dataclasses.dataclass
class Push:
    """A horizontal push.

    Args:
        time: s, when it starts.
        fx, fy: N, the force in the world frame (x forward, y left).
        duration: s, how long it is held (> 0).
        force: N, a force along ``direction_deg``, added to (fx, fy): the
            polar form a push map searches the magnitude of.
        direction_deg: deg, its heading from +x toward +y.
    """

    time: float = 0.0
    fx: float = 0.0
    fy: float = 0.0
    duration: float = 0.1
    force: float = 0.0
    direction_deg: float = 0.0

    def force_xy(self) -> np.ndarray:
        """N, the world force [fx, fy] it holds."""
        heading = np.radians(self.direction_deg)
        return np.array([self.fx, self.fy]) + self.force * np.array(
            [np.cos(heading), np.sin(heading)]
        )

    @property
    def impulse(self) -> float:
        """N s, the magnitude of the impulse."""
        return float(np.hypot(*self.force_xy()) * self.duration)


class PushSource(LeafSystem):
    """The pushes on one body, as the plant's applied spatial forces.

    .. pydrake_system::

        name: PushSource
        output_ports:
        - spatial_forces

    Args:
        body_index: BodyIndex of the pushed body.
        p_BoBcm_B: m, its centre of mass in its own frame (where the force
            acts).
        pushes: the Push list; overlapping pushes add up.
    """

    def __init__(self, body_index, p_BoBcm_B, pushes):
        super().__init__()
        self._pushes = [dataclasses.replace(p) for p in pushes]
        self._forces = [p.force_xy() for p in self._pushes]
        for push in self._pushes:
            if not push.duration > 0.0:
                raise ValueError(f"a push's duration must be positive: {push}")
        self._force = ExternallyAppliedSpatialForce()
        self._force.body_index = body_index
        self._force.p_BoBq_B = np.asarray(p_BoBcm_B, dtype=float)
        self._spatial_forces_port = self.DeclareAbstractOutputPort(
            "spatial_forces",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self.CalcSpatialForces,
            prerequisites_of_calc={self.time_ticket()},
        )

    def get_spatial_forces_output_port(self):
        return self._spatial_forces_port

    def force_at(self, t: float) -> np.ndarray:
        """N, the world force [fx, fy, 0] acting at time ``t`` (s)."""
        f = np.zeros(3)
        for push, force in zip(self._pushes, self._forces):
            if push.time <= t < push.time + push.duration:
                f[:2] += force
        return f

    def CalcSpatialForces(self, context, output):
        self._force.F_Bq_W = SpatialForce(
            np.zeros(3), self.force_at(context.get_time())
        )
        output.set_value([self._force])


def AddPushes(builder, plant, body, pushes):
    """Adds a PushSource of ``pushes`` on ``body`` (at its default centre of
    mass) to ``builder`` and connects it to the plant's
    ``applied_spatial_force`` input. Returns it, or None when there is no
    push (the input stays unconnected)."""
    if not pushes:
        return None
    source = builder.AddNamedSystem(
        "push_source", PushSource(body.index(), body.default_com(), pushes)
    )
    builder.Connect(
        source.get_spatial_forces_output_port(),
        plant.get_applied_spatial_force_input_port(),
    )
    return source


def push_force_columns(pushes, t) -> dict:
    """The log columns ``push_force_x``, ``push_force_y`` (N) at the times
    ``t`` (s), or none without a push."""
    if not pushes:
        return {}
    t = np.asarray(t)
    f = np.zeros((2, len(t)))
    for p in pushes:
        on = (t >= p.time) & (t < p.time + p.duration)
        f[:, on] += p.force_xy()[:, None]
    return {"push_force_x": f[0], "push_force_y": f[1]}


def push_metrics(pushes, schedule=None) -> dict:
    """What a run reports of its pushes: ``push_impulse_Ns`` (the sum of
    their impulse magnitudes, 0 without a push) and, for the first push,
    ``push_time_s``, ``push_phase`` (the contact phase it starts in:
    ``stand``, ``double``, ``single-left`` or ``single-right``, the foot on
    the ground; ``stand`` without a ``schedule``), ``push_step`` (1 for the
    first single support, None while standing) and ``push_gait_phase`` (the
    fraction of that step's cycle, single support then the double support
    after it, that has passed, in [0, 1); None while standing)."""
    out = {
        "push_impulse_Ns": float(sum(p.impulse for p in pushes)),
        "push_time_s": None,
        "push_phase": None,
        "push_step": None,
        "push_gait_phase": None,
    }
    if not pushes:
        return out
    t = pushes[0].time
    out["push_time_s"] = float(t)
    out["push_phase"] = PHASE_NAMES[0]
    if schedule is None:
        return out
    singles = [p for p in schedule.phases if p.kind == SINGLE]
    phase = schedule.phase_at(t)
    if phase.kind == SINGLE:
        stance = "left" if phase.swing == "right" else "right"
        out["push_phase"] = f"single-{stance}"
    else:
        out["push_phase"] = PHASE_NAMES[phase.kind]
    started = [k for k, p in enumerate(singles) if p.t_start <= t]
    if not started:
        return out
    k = started[-1]
    starts = [p.t_start for p in singles]
    # The last step's cycle is as long as the one before it.
    cycles = np.diff(starts) if len(starts) > 1 else [singles[0].duration]
    cycle = cycles[min(k, len(cycles) - 1)]
    if t >= starts[k] + cycle:
        return out  # in the final stand
    out["push_step"] = k + 1
    out["push_gait_phase"] = float((t - starts[k]) / cycle)
    return out
