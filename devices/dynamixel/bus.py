"""A Protocol 2.0 Dynamixel bus over dynamixel-sdk, with typed errors.

Register reads and writes go through the SDK's packet handler on a serial port (a USB-TTL
adapter, or a pseudo-terminal in tests). A motor that does not answer raises DeviceLost; a
status packet with its alert bit set raises MotorHardwareError naming the motor and the fault.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

from dynamixel_sdk import COMM_SUCCESS, PacketHandler, PortHandler

from scoopcell.devices.dynamixel.control_table import Register, describe_hardware_error
from scoopcell.devices.errors import DeviceError, DeviceLost, DeviceNotConnectedError

ALERT_BIT = 0x80


class MotorHardwareError(DeviceError):
    """A motor reports a hardware error (overload, overheating, …) in its status packets."""

    def __init__(self, motor_id: int, status: int) -> None:
        super().__init__(f"motor {motor_id}: hardware error: {describe_hardware_error(status)}")
        self.motor_id = motor_id
        self.status = status


@dataclass(frozen=True)
class BusConfig:
    """Where the motors are: serial port, baud rate, protocol version; how often a read whose
    answer was lost is asked again."""

    port: str
    baud_rate: int = 57600
    protocol: float = 2.0
    read_retries: int = 2


class DynamixelBus:
    """Typed register access to the motors on one serial bus (thread-safe)."""

    def __init__(self, config: BusConfig, addresses: dict[Register, tuple[int, int]] | None = None) -> None:
        self.config = config
        self._addr = {r: r.value for r in Register} | (addresses or {})
        self._port = PortHandler(config.port)
        self._packets = PacketHandler(config.protocol)
        self._lock = threading.Lock()
        self._open = False

    def open(self) -> None:
        """Open the serial port at the configured baud rate."""
        try:
            ok = self._port.openPort() and self._port.setBaudRate(self.config.baud_rate)
        except Exception as e:  # pyserial raises its own errors for a missing device
            raise DeviceNotConnectedError(f"cannot open {self.config.port}: {e}") from e
        if not ok:
            raise DeviceNotConnectedError(f"cannot open {self.config.port} at {self.config.baud_rate} baud")
        self._open = True

    def close(self) -> None:
        """Close the serial port."""
        if self._open:
            self._port.closePort()
            self._open = False

    def _check(self, motor_id: int, what: str, comm: int, error: int) -> None:
        if comm != COMM_SUCCESS:
            raise DeviceLost(f"motor {motor_id} did not answer {what}: {self._packets.getTxRxResult(comm)}")
        if error & ALERT_BIT:
            raise MotorHardwareError(
                motor_id, self.read(motor_id, Register.HARDWARE_ERROR_STATUS, check_alert=False)
            )
        if error:
            raise DeviceError(f"motor {motor_id} refused {what}: {self._packets.getRxPacketError(error)}")

    def read(self, motor_id: int, reg: Register, check_alert: bool = True) -> int:
        """Read a register (unsigned value)."""
        if not self._open:
            raise DeviceNotConnectedError("the Dynamixel bus is not open")
        addr, size = self._addr[reg]
        with self._lock:
            fn = {
                1: self._packets.read1ByteTxRx,
                2: self._packets.read2ByteTxRx,
                4: self._packets.read4ByteTxRx,
            }[size]
            # A read is asked again when its status packet was lost or garbled (a busy host, a
            # noisy bus); a motor that answers none of the tries is lost.
            for _ in range(1 + self.config.read_retries):
                value, comm, error = fn(self._port, motor_id, addr)
                if comm == COMM_SUCCESS:
                    break
                self._port.clearPort()
        if check_alert:
            self._check(motor_id, f"read {reg.name}", comm, error)
        elif comm != COMM_SUCCESS:
            raise DeviceLost(
                f"motor {motor_id} did not answer read {reg.name}: {self._packets.getTxRxResult(comm)}"
            )
        return int(value)

    def read_signed(self, motor_id: int, reg: Register) -> int:
        """Read a register as a two's-complement signed value."""
        v = self.read(motor_id, reg)
        bits = 8 * self._addr[reg][1]
        return v - (1 << bits) if v >= 1 << (bits - 1) else v

    def write(self, motor_id: int, reg: Register, value: int) -> None:
        """Write a register."""
        if not self._open:
            raise DeviceNotConnectedError("the Dynamixel bus is not open")
        addr, size = self._addr[reg]
        value &= (1 << (8 * size)) - 1
        with self._lock:
            fn = {
                1: self._packets.write1ByteTxRx,
                2: self._packets.write2ByteTxRx,
                4: self._packets.write4ByteTxRx,
            }[size]
            comm, error = fn(self._port, motor_id, addr, value)
        self._check(motor_id, f"write {reg.name}", comm, error)

    def ping(self, motor_id: int) -> int:
        """The motor's model number (DeviceLost if it does not answer)."""
        with self._lock:
            model, comm, _error = self._packets.ping(self._port, motor_id)
        if comm != COMM_SUCCESS:
            raise DeviceLost(f"motor {motor_id} did not answer ping: {self._packets.getTxRxResult(comm)}")
        return int(model)

    def reboot(self, motor_id: int) -> None:
        """Reboot a motor (clears a hardware error; torque comes back disabled)."""
        with self._lock:
            comm, _error = self._packets.reboot(self._port, motor_id)
        if comm != COMM_SUCCESS:
            raise DeviceLost(f"motor {motor_id} did not answer reboot: {self._packets.getTxRxResult(comm)}")
