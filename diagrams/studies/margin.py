"""Margin searches: the largest value of one parameter that a job survives.

``Bisection`` is the search of one point of a study, as a state machine the
study's scheduler drives: ``next_values()`` gives the values to run next (the
two ends of [low, high] first, then ``probes`` values per round evenly
spaced inside the bracket), ``record(value, survived)`` takes their
verdicts. Survival is assumed monotone (it holds up to some value and fails
beyond). The search ends when even ``low`` fails (no margin), when ``high``
survives (the margin is at least ``high``), or when the bracket is no wider
than the tolerance; with ``probes`` p a round divides it by p + 1.
"""

import dataclasses
import math


@dataclasses.dataclass(frozen=True)
class Margin:
    """The result of a search.

    Args:
        value: the largest value seen to survive; None if even ``low`` fails.
        bounded: False if ``high`` survives too (the margin is at least
            ``value`` = high).
        low, high: the final bracket (``high`` failed; None when unbounded).
    """

    value: float | None
    bounded: bool = True
    low: float | None = None
    high: float | None = None

    def __str__(self) -> str:
        if self.value is None:
            return "None"
        return f"{self.value:.4g}" if self.bounded else f">= {self.value:.4g}"


class Bisection:
    """The search of [low, high] to ``tolerance`` with ``probes`` runs per
    round (MarginSearch's fields)."""

    def __init__(self, low: float, high: float, tolerance: float, probes: int = 1):
        self.low, self.high = float(low), float(high)
        self.tolerance, self.probes = float(tolerance), int(probes)
        self._pending: dict[float, bool | None] = {}
        self._ends_known = False
        self.result: Margin | None = None
        self.runs = 0
        # The most runs the search can take: the two ends and every round.
        rounds = 0
        if self.high - self.low > self.tolerance:
            ratio = math.log((self.high - self.low) / self.tolerance)
            rounds = math.ceil(ratio / math.log(self.probes + 1) - 1e-9)
        self.max_runs = 2 + rounds * self.probes

    @property
    def done(self) -> bool:
        return self.result is not None

    def next_values(self) -> list[float]:
        """The values to run now; empty while a round's runs are out or when
        the search is done."""
        if self.done or self._pending:
            return []
        if not self._ends_known:
            values = [self.low, self.high]
        else:
            width = self.high - self.low
            n = self.probes + 1
            values = [self.low + width * k / n for k in range(1, n)]
        self._pending = dict.fromkeys(values)
        return values

    def record(self, value: float, survived: bool) -> None:
        """The verdict of a run of ``value`` (one of ``next_values``)."""
        self._pending[value] = bool(survived)
        self.runs += 1
        if any(v is None for v in self._pending.values()):
            return
        verdicts, self._pending = self._pending, {}
        if not self._ends_known:
            self._ends_known = True
            if not verdicts[self.low]:
                self.result = Margin(None, low=None, high=self.low)
            elif verdicts[self.high]:
                self.result = Margin(self.high, bounded=False, low=self.high)
            return self._finish_if_narrow()
        for v in sorted(verdicts):
            if verdicts[v]:
                self.low = v
            else:
                self.high = v
                break
        self._finish_if_narrow()

    def _finish_if_narrow(self) -> None:
        if not self.done and self.high - self.low <= self.tolerance * (1 + 1e-9):
            self.result = Margin(self.low, low=self.low, high=self.high)
