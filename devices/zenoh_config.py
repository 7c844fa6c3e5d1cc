"""The one place that builds zenoh session configurations, from the cell's transport settings."""

from __future__ import annotations

import json
from typing import Annotated, Literal

import zenoh
from pydantic import BaseModel, ConfigDict, Field


class ZenohSettings(BaseModel):
    """How a process joins the cell's zenoh network.

    ``listen`` / ``connect`` are zenoh endpoints (``tcp/127.0.0.1:7447``). With no ``listen`` a
    peer or router listens on loopback only (an ephemeral port on 127.0.0.1): nothing off this
    machine reaches a process unless an endpoint on another interface is named. Multicast
    scouting is off unless asked for. ``lease_ms`` bounds how long a vanished peer (and so a
    device's presence token) goes unnoticed. Device nodes publish their state every
    ``state_period_s`` and camera nodes a frame every ``frame_period_s`` (while subscribed); a client's non-motion calls time out after ``call_timeout_s``.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    mode: Literal["peer", "client", "router"] = "peer"
    listen: list[str] = []
    connect: list[str] = []
    multicast_scouting: bool = False
    lease_ms: Annotated[int, Field(ge=100, le=60_000)] = 1000
    state_period_s: Annotated[float, Field(gt=0.0, le=10.0)] = 0.05
    frame_period_s: Annotated[float, Field(gt=0.0, le=10.0)] = 0.1
    call_timeout_s: Annotated[float, Field(gt=0.0, le=60.0)] = 5.0

    def with_endpoints(
        self, listen: list[str] | None = None, connect: list[str] | None = None
    ) -> ZenohSettings:
        """These settings with the command line's endpoints (each list, where given, replaces
        the file's)."""
        update: dict[str, list[str]] = {}
        if listen:
            update["listen"] = list(listen)
        if connect:
            update["connect"] = list(connect)
        return self.model_copy(update=update)


LOOPBACK_LISTEN = ["tcp/127.0.0.1:0"]  # safe by default: zenoh's own default is every interface


def make_zenoh_config(s: ZenohSettings) -> zenoh.Config:
    """A zenoh.Config from the settings."""
    c = zenoh.Config()
    c.insert_json5("mode", json.dumps(s.mode))
    c.insert_json5("scouting/multicast/enabled", json.dumps(s.multicast_scouting))
    listen = s.listen or (LOOPBACK_LISTEN if s.mode != "client" else [])
    if listen:
        c.insert_json5("listen/endpoints", json.dumps(listen))
    if s.connect:
        c.insert_json5("connect/endpoints", json.dumps(s.connect))
    c.insert_json5("transport/link/tx/lease", json.dumps(s.lease_ms))
    c.insert_json5("transport/link/tx/keep_alive", json.dumps(4))
    # Timestamps on every sample: the controller's cached state publication needs them.
    c.insert_json5("timestamping/enabled", json.dumps({"router": True, "peer": True, "client": True}))
    return c


def loopback_settings(listen_port: int | None = None, connect_port: int | None = None) -> ZenohSettings:
    """A peer on 127.0.0.1 only (multicast scouting off): listening on ``listen_port`` (an
    ephemeral port when None), connecting to ``connect_port`` when given. For single-machine
    runs, tests and benchmarks."""
    return ZenohSettings(
        listen=[f"tcp/127.0.0.1:{listen_port or 0}"],
        connect=[f"tcp/127.0.0.1:{connect_port}"] if connect_port else [],
    )
