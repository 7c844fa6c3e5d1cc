"""The panel's zenoh side: one session that follows a cell (state, events, camera frames) and
sends it the commands ``scoopcell ctl`` sends — the panel is a zenoh client like ``ctl``, with no
second path into the controller."""

from __future__ import annotations

import asyncio
import threading
from collections import deque
from pathlib import Path
from typing import Any

import zenoh

from scoopcell.app.services.supervision import VERBS, CellWatch, send
from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config

Message = tuple[str, dict[str, Any]]  # ("state" | "event", payload)


class PanelBridge:
    """Follows cell ``cell_id`` through the service at ``connect`` and fans what it hears out
    to the open pages (one asyncio queue each, fed from zenoh's threads).

    Keeps the newest state, the last ``events_kept`` events (a page opened late sees them) and
    the newest JPEG frame of each camera. Camera frames are subscribed to only while a page is
    open: a camera node renders only while someone subscribes.
    """

    def __init__(
        self,
        connect: list[str],
        cell_id: str,
        events_kept: int = 200,
        timeout_s: float = 5.0,
        zenoh_config: str | None = None,
    ):
        self.cell_id = cell_id
        self.timeout_s = timeout_s
        z = ZenohSettings(
            connect=connect,
            listen=["tcp/127.0.0.1:0"],
            config_file=Path(zenoh_config) if zenoh_config else None,
        )
        self.session = zenoh.open(make_zenoh_config(z))
        self.state: dict[str, Any] | None = None
        self.events: deque[dict[str, Any]] = deque(maxlen=events_kept)
        self.frames: dict[str, bytes] = {}
        self._lock = threading.Lock()
        self._pages: set[tuple[asyncio.AbstractEventLoop, asyncio.Queue[Message]]] = set()
        self._watch = CellWatch(self.session, cell_id, self._on_state, self._on_event)
        self._frame_watch: CellWatch | None = None

    # -- what the cell says (zenoh's threads) ---------------------------------------------
    def _on_state(self, state: dict[str, Any]) -> None:
        with self._lock:  # (no ordering by seq: a restarted service counts from 0 again)
            self.state = state
        self._fan_out(("state", state))

    def _on_event(self, event: dict[str, Any]) -> None:
        with self._lock:
            self.events.append(event)
        self._fan_out(("event", event))

    def _on_frame(self, device: str, jpeg: bytes) -> None:
        self.frames[device] = jpeg

    def _fan_out(self, msg: Message) -> None:
        with self._lock:
            pages = list(self._pages)
        for loop, queue in pages:
            loop.call_soon_threadsafe(_put_dropping_oldest, queue, msg)

    # -- pages --------------------------------------------------------------------------
    def open_page(self) -> asyncio.Queue[Message]:
        """A queue of what the cell says from now on, for one page (call on the server's loop)."""
        queue: asyncio.Queue[Message] = asyncio.Queue(maxsize=1000)
        with self._lock:
            self._pages.add((asyncio.get_running_loop(), queue))
            if self._frame_watch is None:
                self._frame_watch = CellWatch(
                    self.session, self.cell_id, lambda s: None, lambda e: None, on_frame=self._on_frame
                )
        return queue

    def close_page(self, queue: asyncio.Queue[Message]) -> None:
        """The page went away; the last one stops the camera frames."""
        with self._lock:
            self._pages = {p for p in self._pages if p[1] is not queue}
            if not self._pages and self._frame_watch is not None:
                self._frame_watch.close()
                self._frame_watch = None

    # -- commands -----------------------------------------------------------------------
    def command(self, verb: str, body: dict[str, Any] | None) -> dict[str, Any] | None:
        """One ``cmd/<verb>`` query, as ``ctl`` sends it: the controller's reply (with its
        refusal and reason), None when no controller answered. Blocks up to ``timeout_s``."""
        if verb not in VERBS:
            raise ValueError(f"unknown command {verb!r}; the commands are {', '.join(VERBS)}")
        return send(self.session, self.cell_id, verb, body, self.timeout_s)

    def close(self) -> None:
        """Stop following and close the session."""
        self._watch.close()
        if self._frame_watch is not None:
            self._frame_watch.close()
        self.session.close()


def _put_dropping_oldest(queue: asyncio.Queue[Message], msg: Message) -> None:
    """A page that reads too slowly loses its oldest messages, never stalls the others."""
    if queue.full():
        queue.get_nowait()
    queue.put_nowait(msg)
