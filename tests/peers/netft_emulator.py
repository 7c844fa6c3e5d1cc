"""A Net F/T RDT peer on 127.0.0.1: answers start/stop requests and streams records at 1 kHz."""

from __future__ import annotations

import socket
import struct
import threading
import time

REQUEST = struct.Struct(">HHI")
RECORD = struct.Struct(">III6i")


class NetFtEmulator:
    def __init__(self) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.001)
        self.port = self.sock.getsockname()[1]
        self.counts = [0] * 6
        self.status = 0
        self.paused = False
        self.bad_requests = 0
        self._client: tuple[str, int] | None = None
        self._seq = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                data, addr = self.sock.recvfrom(64)
                if len(data) == REQUEST.size:
                    header, cmd, _ = REQUEST.unpack(data)
                    if header != 0x1234:
                        self.bad_requests += 1
                    elif cmd == 2:
                        self._client = addr
                    elif cmd == 0:
                        self._client = None
                else:
                    self.bad_requests += 1
            except TimeoutError:
                pass
            if self._client is not None and not self.paused:
                self._seq += 1
                self.sock.sendto(RECORD.pack(self._seq, self._seq, self.status, *self.counts), self._client)
            time.sleep(0.001)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(1.0)
        self.sock.close()
