"""Limits at the device for the hands: the closing effort a gripper's or a scoop hand's own node
accepts, whoever sends the command (the cell file's ``max_close_effort`` / ``max_effort``)."""

from __future__ import annotations

from typing import Any

from scoopcell.devices.errors import MotionRejected


def _check(effort: float, max_effort: float, what: str) -> None:
    if not 0.0 < effort <= max_effort:
        raise MotionRejected(
            f"{what}: effort {effort} is outside (0, {max_effort}], the cell's limit for this hand"
        )


class LimitedGripper:
    """A Double-Scoop Gripper backend whose ``close`` refuses an effort above ``max_effort``
    (a fraction of the servos' stall torque); everything else is the backend's."""

    def __init__(self, gripper: Any, max_effort: float) -> None:
        self._gripper = self.inner = gripper
        self._max = max_effort

    def close(self, effort: float = 1.0, wait: bool = True) -> Any:
        """The backend's ``close`` once the effort is within the limit (the default asks for the limit)."""
        _check(effort, self._max, "close")
        return self._gripper.close(effort, wait)

    def __getattr__(self, name: str) -> Any:  # open, state, stop, health, …
        return getattr(self._gripper, name)


class LimitedScoopHand:
    """A Soft ScoopGripper hand backend whose ``flex_fingers`` and ``close_scoop`` refuse an
    effort above ``max_effort``; everything else is the backend's."""

    def __init__(self, hand: Any, max_effort: float) -> None:
        self._hand = self.inner = hand
        self._max = max_effort

    def flex_fingers(self, effort: float = 1.0, wait: bool = True) -> Any:
        """The backend's ``flex_fingers`` once the effort is within the limit."""
        _check(effort, self._max, "flex_fingers")
        return self._hand.flex_fingers(effort, wait)

    def close_scoop(self, effort: float = 1.0, wait: bool = True) -> Any:
        """The backend's ``close_scoop`` once the effort is within the limit."""
        _check(effort, self._max, "close_scoop")
        return self._hand.close_scoop(effort, wait)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._hand, name)
