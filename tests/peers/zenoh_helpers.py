"""Loopback zenoh sessions for tests: fixed 127.0.0.1 endpoints, multicast scouting off."""

from __future__ import annotations

import socket

import zenoh

from scoopcell.devices.zenoh_config import loopback_settings, make_zenoh_config


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def listening_session(port: int) -> zenoh.Session:
    return zenoh.open(make_zenoh_config(loopback_settings(listen_port=port)))


def connecting_session(port: int) -> zenoh.Session:
    return zenoh.open(make_zenoh_config(loopback_settings(connect_port=port)))
