"""Safe by default: a process started without ``--listen`` has no listening socket on any
address but loopback (zenoh's own default is every interface)."""

from __future__ import annotations

import os
import socket
import struct
import time
from pathlib import Path

import pytest

from tests.supervision import scoopcell, stop, wait_for_text


def listening_addresses(pid: int) -> list[str]:
    """The local addresses of the TCP sockets process ``pid`` listens on (from /proc)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    found = []
    for table, family in (("/proc/net/tcp", socket.AF_INET), ("/proc/net/tcp6", socket.AF_INET6)):
        for line in Path(table).read_text().splitlines()[1:]:
            cols = line.split()
            local, state, inode = cols[1], cols[3], cols[9]
            if state != "0A" or inode not in inodes:  # 0A: LISTEN
                continue
            hex_ip, hex_port = local.split(":")
            raw = bytes.fromhex(hex_ip)
            if family == socket.AF_INET:
                ip = socket.inet_ntop(family, raw[::-1])
            else:  # four little-endian 32-bit words
                ip = socket.inet_ntop(
                    family, b"".join(struct.pack(">I", w) for w in struct.unpack("<4I", raw))
                )
            found.append(f"{ip}:{int(hex_port, 16)}")
    return found


@pytest.mark.parametrize(
    ("args", "ready"),
    [
        (("sim", "config/cells/dsg_ur5.yaml"), "serving arm"),
        (("serve", "config/tasks/tray_assembly.yaml"), "commands on scoopcell/"),
    ],
)
def test_without_listen_a_process_listens_on_loopback_only(
    tmp_path: Path, args: tuple[str, ...], ready: str
) -> None:
    log = tmp_path / "out.log"
    proc = scoopcell(*args, log=log)
    try:
        wait_for_text(log, ready)
        assert "loopback only" in log.read_text()
        deadline = time.monotonic() + 5.0
        addresses = listening_addresses(proc.pid)
        while not addresses and time.monotonic() < deadline:
            time.sleep(0.1)
            addresses = listening_addresses(proc.pid)
        assert addresses, "it listens nowhere: the test would prove nothing"
        outside = [a for a in addresses if not (a.startswith("127.") or a.startswith("::1:"))]
        assert outside == [], f"listening beyond loopback: {outside}"
    finally:
        stop(proc)
