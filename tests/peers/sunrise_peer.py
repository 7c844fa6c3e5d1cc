"""A stand-in for the Sunrise application: the scoopcell-sunrise v1 protocol on 127.0.0.1,
with a robot whose moves take time, can be stopped, and can meet a contact force."""

from __future__ import annotations

import json
import socketserver
import threading
import time

import numpy as np
from scipy.spatial.transform import Rotation


class SunrisePeer:
    def __init__(self, kin, q0: np.ndarray, move_time_s: float = 0.3) -> None:
        self.kin, self.q = kin, q0.copy()
        self.T_base_world = np.linalg.inv(kin.T_world_base)
        self.move_time_s = move_time_s
        self.force = np.zeros(6)
        self.safety = "ok"
        self.log: list[dict] = []
        self._stop = threading.Event()
        peer = self

        class Handler(socketserver.StreamRequestHandler):
            def handle(self) -> None:
                line = self.rfile.readline()
                try:
                    msg = json.loads(line)
                    reply = peer.serve(msg)
                except Exception as e:  # the peer answers every request
                    reply = {"ok": False, "error": str(e)}
                self.wfile.write((json.dumps(reply) + "\n").encode())

        self.server = socketserver.ThreadingTCPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        self.port = self.server.server_address[1]
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def _pose(self) -> list[float]:
        T = self.T_base_world @ self.kin.fk(self.q)
        return [*T[:3, 3].tolist(), *Rotation.from_matrix(T[:3, :3]).as_quat().tolist()]

    def _run_motion(self, q_goal: np.ndarray, force_stop: float | None) -> str:
        self._stop.clear()
        q_start, t0 = self.q.copy(), time.monotonic()
        while (a := (time.monotonic() - t0) / self.move_time_s) < 1.0:
            if self._stop.is_set():
                return "stopped"
            if force_stop is not None and np.linalg.norm(self.force[:3]) > force_stop:
                return "contact"
            self.q = q_start + a * (q_goal - q_start)
            time.sleep(0.005)
        self.q = q_goal
        return "done"

    def serve(self, msg: dict) -> dict:
        self.log.append(msg)
        cmd = msg["cmd"]
        if cmd == "state":
            return {"ok": True, "q_rad": self.q.tolist(), "qd_rad_s": [0.0] * 7, "torque_nm": [0.0] * 7,
                    "tcp_pose": self._pose(), "tcp_force": self.force.tolist(), "safety": self.safety}  # fmt: skip
        if cmd == "stop":
            self._stop.set()
            return {"ok": True}
        if self.safety != "ok":
            return {"ok": False, "error": self.safety}
        if cmd == "ptp":
            return {"ok": True, "status": self._run_motion(np.asarray(msg["q_rad"]), None)}
        if cmd == "lin":
            p = msg["pose"]
            T = np.eye(4)
            T[:3, :3] = Rotation.from_quat(p[3:]).as_matrix()
            T[:3, 3] = p[:3]
            q_goal = self.kin.ik(self.kin.T_world_base @ T, self.q).q_rad
            return {"ok": True, "status": self._run_motion(q_goal, msg.get("force_stop_n"))}
        return {"ok": False, "error": f"unknown command {cmd!r}"}

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()
