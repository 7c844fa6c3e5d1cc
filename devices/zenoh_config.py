"""The one place that builds zenoh session configurations, from the cell's transport settings."""

from __future__ import annotations

import json
from pathlib import Path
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
    # A native zenoh JSON5 config (TLS, user-password authentication, access control — set as
    # zenoh documents them) that these settings are merged over; see make_zenoh_config.
    config_file: Path | None = None

    def with_endpoints(
        self,
        listen: list[str] | None = None,
        connect: list[str] | None = None,
        config_file: Path | str | None = None,
    ) -> ZenohSettings:
        """These settings with the command line's endpoints and zenoh config file (each, where
        given, replaces the file's)."""
        update: dict[str, object] = {}
        if listen:
            update["listen"] = list(listen)
        if connect:
            update["connect"] = list(connect)
        if config_file:
            update["config_file"] = Path(config_file)
        return self.model_copy(update=update)


LOOPBACK_LISTEN = ["tcp/127.0.0.1:0"]  # safe by default: zenoh's own default is every interface


# Paths a zenoh config may hold: read relative to the config file, not to the working directory.
_PATH_KEYS = (
    "transport/auth/usrpwd/dictionary_file",
    "transport/link/tls/root_ca_certificate",
    "transport/link/tls/listen_private_key",
    "transport/link/tls/listen_certificate",
    "transport/link/tls/connect_private_key",
    "transport/link/tls/connect_certificate",
)


class ZenohConfigError(ValueError):
    """A zenoh config file that zenoh cannot read; the message names the file."""


def _base_config(path: Path | None) -> tuple[zenoh.Config, bool]:
    """The user's zenoh config (or zenoh's defaults) and whether it names listen endpoints."""
    if path is None:
        return zenoh.Config(), False
    if not path.is_file():
        raise ZenohConfigError(f"{path}: no such zenoh config file")
    try:
        c = zenoh.Config.from_file(str(path))
    except Exception as e:  # zenoh raises its own ZError on a bad file
        raise ZenohConfigError(f"{path}: zenoh cannot read it: {e}") from None
    for key in _PATH_KEYS:
        value = json.loads(c.get_json(key))
        if isinstance(value, str) and value and not Path(value).is_absolute():
            c.insert_json5(key, json.dumps(str((path.parent / value).resolve())))
    names_listen = c.get_json("listen/endpoints") != zenoh.Config().get_json("listen/endpoints")
    return c, names_listen


def make_zenoh_config(s: ZenohSettings) -> zenoh.Config:
    """A zenoh.Config from the settings, over the user's zenoh config file when one is named
    (ours win where both say something: mode, endpoints, scouting, lease, timestamps). With no
    listen endpoint in either, a peer or router listens on loopback only."""
    c, file_listens = _base_config(s.config_file)
    c.insert_json5("mode", json.dumps(s.mode))
    c.insert_json5("scouting/multicast/enabled", json.dumps(s.multicast_scouting))
    listen = s.listen or (LOOPBACK_LISTEN if s.mode != "client" and not file_listens else [])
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
