"""Operator gates by autonomy level, as FlexBE does it.

Every transition of the task machine (a state's outcome, ``pick.succeeded``) requires an
autonomy level: ``off`` < ``low`` < ``high`` < ``full``. The cell runs at a level; a transition
is taken on its own only when the level it requires is *below* the cell's level. Otherwise the
cell says which outcome it wants to take, waits, and goes on when an operator confirms — or
takes another outcome the operator names (``override``). So at ``off`` every transition waits,
at ``full`` only those that require ``full`` do, and a transition that requires ``off`` waits
only when the cell runs at ``off``.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from enum import IntEnum


class Autonomy(IntEnum):
    """Autonomy levels, in FlexBE's order."""

    off = 0
    low = 1
    high = 2
    full = 3


@dataclass(frozen=True)
class AutonomyPolicy:
    """The cell's level and the level each transition requires (``"state.outcome"`` or
    ``"state"`` for all its outcomes; unnamed transitions require ``off``)."""

    level: Autonomy = Autonomy.full
    require: dict[str, Autonomy] = field(default_factory=dict)

    def required(self, state: str, outcome: str) -> Autonomy:
        """The level the transition ``state.outcome`` requires."""
        return self.require.get(f"{state}.{outcome}", self.require.get(state, Autonomy.off))

    def needs_confirmation(self, state: str, outcome: str) -> bool:
        """True when the cell's level is not above what the transition requires."""
        return not self.required(state, outcome) < self.level


@dataclass(frozen=True)
class GateRequest:
    """A transition waiting for an operator: the state, the outcome the cell wants, and the
    outcomes it may take instead."""

    state: str
    outcome: str
    allowed: tuple[str, ...]

    def as_dict(self) -> dict[str, object]:
        """As published in the cell's state."""
        return {"state": self.state, "outcome": self.outcome, "allowed": list(self.allowed)}


class OperatorGate:
    """Where a waiting transition meets the operator's ``confirm`` (thread-safe). The executor
    ``wait``s; a supervisor's ``confirm`` answers; ``cancel`` ends a wait when the cell leaves
    the state under it (abort, estop, fault)."""

    def __init__(self) -> None:
        self._cond = threading.Condition()
        self._pending: GateRequest | None = None
        self._answer: str | None = None
        self._cancelled = False

    @property
    def pending(self) -> GateRequest | None:
        """The transition now waiting, if any."""
        return self._pending

    def open(self, request: GateRequest) -> None:
        """Start waiting for ``request`` (the executor calls ``wait`` next)."""
        with self._cond:
            self._pending, self._answer, self._cancelled = request, None, False

    def wait(self, poll_s: float = 0.1) -> str | None:
        """Block until confirmed (returns the outcome to take) or cancelled (None)."""
        with self._cond:
            while self._answer is None and not self._cancelled:
                self._cond.wait(poll_s)
            answer = None if self._cancelled else self._answer
            self._pending = None
            return answer

    def confirm(self, override: str | None = None) -> str:
        """Answer the waiting transition: its own outcome, or ``override`` if it is allowed.
        ValueError (with the reason) when nothing waits or the override is not allowed."""
        with self._cond:
            req = self._pending
            if req is None or self._answer is not None:
                raise ValueError("nothing waits for a confirmation")
            chosen = req.outcome if override is None else override
            if chosen not in req.allowed:
                raise ValueError(
                    f"outcome {chosen!r} is not possible from {req.state} (possible: {', '.join(req.allowed)})"
                )
            self._answer = chosen
            self._cond.notify_all()
            return chosen

    def cancel(self) -> None:
        """End a wait without an answer."""
        with self._cond:
            if self._pending is not None:
                self._cancelled = True
                self._cond.notify_all()
