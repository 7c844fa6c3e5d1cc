"""A Dynamixel Protocol 2.0 bus on a pseudo-terminal: real packets for the real SDK.

Header FF FF FD 00, ID, length, instruction, parameters (byte-stuffed), CRC-16 (polynomial
0x8005); status packets with the error byte and its alert bit. Emulated MX-28 motors have a
control table, follow goal positions at their profile velocity when torque is on, report load,
and can be told to stop answering, to meet an obstacle, or to overload.
"""

from __future__ import annotations

import contextlib
import os
import pty
import select
import threading
import time
import tty
from dataclasses import dataclass, field

HEADER = b"\xff\xff\xfd\x00"
PING, READ, WRITE, REBOOT, STATUS = 0x01, 0x02, 0x03, 0x08, 0x55
ERR_INSTRUCTION, ERR_CRC, ERR_ACCESS, ALERT = 0x02, 0x03, 0x07, 0x80
ADDR = {"model": 0, "torque": 64, "hw_error": 70, "pwm": 100, "profile_vel": 112, "goal": 116, "moving": 122,
        "load": 126, "velocity": 128, "position": 132, "temperature": 146}  # fmt: skip


def crc16(data: bytes) -> int:
    """Dynamixel's CRC-16: polynomial 0x8005, initial value 0, MSB first."""
    crc = 0
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x8005) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def stuff(data: bytes) -> bytes:
    return data.replace(b"\xff\xff\xfd", b"\xff\xff\xfd\xfd")


def unstuff(data: bytes) -> bytes:
    return data.replace(b"\xff\xff\xfd\xfd", b"\xff\xff\xfd")


def status_packet(motor_id: int, error: int, params: bytes = b"") -> bytes:
    body = stuff(params)
    length = len(body) + 4
    pkt = HEADER + bytes([motor_id, length & 0xFF, length >> 8, STATUS, error]) + body
    c = crc16(pkt)
    return pkt + bytes([c & 0xFF, c >> 8])


@dataclass
class EmulatedMotor:
    """A Dynamixel position servo on the bus (an MX-28 unless ``model`` says otherwise)."""

    id: int
    position: float = 2048.0
    model: int = 30  # MX-28 (Protocol 2.0); an XM430-W350 is 1020
    answering: bool = True
    obstacle_ticks: float | None = None  # the position cannot pass below this (something is held)
    overload_after_s: float | None = None  # stalled at full load this long → overload error
    table: bytearray = field(default_factory=lambda: bytearray(256))
    _stalled_for_s: float = 0.0

    def __post_init__(self) -> None:
        self.put("model", 2, self.model)
        self.put("pwm", 2, 885)
        self.put("goal", 4, int(self.position))
        self.put("temperature", 1, 31)

    def put(self, name: str, size: int, value: int) -> None:
        a = ADDR[name]
        self.table[a : a + size] = (value & ((1 << (8 * size)) - 1)).to_bytes(size, "little")

    def get(self, name: str, size: int) -> int:
        a = ADDR[name]
        return int.from_bytes(self.table[a : a + size], "little")

    def step(self, dt: float) -> None:
        """Advance the motor model by ``dt`` seconds."""
        goal = self.get("goal", 4)
        torque = self.get("torque", 1) == 1 and self.get("hw_error", 1) == 0
        pv = self.get("profile_vel", 4) or 240
        speed = pv * 0.229 * 4096 / 60.0  # ticks/s
        load = 0.0
        moving = False
        if torque:
            target = float(goal)
            blocked = self.obstacle_ticks is not None and target < self.obstacle_ticks
            if blocked:
                target = float(self.obstacle_ticks)  # type: ignore[arg-type]
            d = target - self.position
            if abs(d) > 0.5:
                self.position += max(-speed * dt, min(speed * dt, d))
                moving = True
                load = 0.08 if d > 0 else -0.08
            if blocked and abs(self.position - target) <= 0.5:
                load = -self.get("pwm", 2) / 885.0  # pressing on the obstacle at its PWM limit
                self._stalled_for_s += dt
                if self.overload_after_s is not None and self._stalled_for_s >= self.overload_after_s:
                    self.put("hw_error", 1, 1 << 5)  # overload: the motor drops torque
                    self.put("torque", 1, 0)
            else:
                self._stalled_for_s = 0.0
        self.put("position", 4, round(self.position))
        self.put("moving", 1, int(moving))
        self.put("load", 2, round(load * 1000))


class DynamixelBusEmulator:
    """Serves emulated motors on a pty; ``port`` is the path the driver opens."""

    def __init__(self, motors: list[EmulatedMotor]) -> None:
        self.motors = {m.id: m for m in motors}
        self._master, self._slave = pty.openpty()
        tty.setraw(self._slave)
        self.port = os.ttyname(self._slave)
        self._buf = b""
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self.packets_seen = 0
        self.crc_errors = 0
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._last = time.monotonic()
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            r, _, _ = select.select([self._master], [], [], 0.002)
            now = time.monotonic()
            with self._lock:
                for m in self.motors.values():
                    m.step(now - self._last)
            self._last = now
            if r:
                try:
                    self._buf += os.read(self._master, 4096)
                except OSError:
                    return
                self._parse()

    def _parse(self) -> None:
        while True:
            i = self._buf.find(HEADER)
            if i < 0:
                self._buf = self._buf[-3:]
                return
            self._buf = self._buf[i:]
            if len(self._buf) < 7:
                return
            length = self._buf[5] | (self._buf[6] << 8)
            total = 7 + length
            if len(self._buf) < total:
                return
            pkt, self._buf = self._buf[:total], self._buf[total:]
            self.packets_seen += 1
            motor_id, inst = pkt[4], pkt[7]
            if crc16(pkt[:-2]) != (pkt[-2] | (pkt[-1] << 8)):
                self.crc_errors += 1
                if motor_id in self.motors:
                    self._send(status_packet(motor_id, ERR_CRC))
                continue
            params = unstuff(pkt[8:-2])
            with self._lock:
                self._handle(motor_id, inst, params)

    def _send(self, data: bytes) -> None:
        os.write(self._master, data)

    def _handle(self, motor_id: int, inst: int, params: bytes) -> None:
        m = self.motors.get(motor_id)
        if m is None or not m.answering:
            return  # silence: the driver times out
        alert = ALERT if m.get("hw_error", 1) else 0
        if inst == PING:
            self._send(
                status_packet(m.id, alert, bytes([m.model & 0xFF, m.model >> 8, 1]))
            )  # model, firmware 1
        elif inst == READ:
            addr, size = params[0] | (params[1] << 8), params[2] | (params[3] << 8)
            self._send(status_packet(m.id, alert, bytes(m.table[addr : addr + size])))
        elif inst == WRITE:
            addr = params[0] | (params[1] << 8)
            data = params[2:]
            if addr == ADDR["model"] or addr + len(data) > 256:
                self._send(status_packet(m.id, ERR_ACCESS | alert))
                return
            torque_on = m.get("torque", 1) == 1
            if addr == 11 and torque_on:  # operating mode is locked while torque is on
                self._send(status_packet(m.id, ERR_ACCESS | alert))
                return
            m.table[addr : addr + len(data)] = data
            self._send(status_packet(m.id, alert))
        elif inst == REBOOT:
            m.put("hw_error", 1, 0)
            m.put("torque", 1, 0)
            m._stalled_for_s = 0.0
            self._send(status_packet(m.id, 0))
        else:
            self._send(status_packet(m.id, ERR_INSTRUCTION | alert))

    def close(self) -> None:
        """Stop serving and close the pty."""
        self._stop.set()
        self._thread.join(1.0)
        for fd in (self._master, self._slave):
            with contextlib.suppress(OSError):
                os.close(fd)
