"""An MJPEG-over-HTTP server on 127.0.0.1 as the usual ESP32-CAM firmware serves it
(``multipart/x-mixed-replace``), streaming synthetic frames whose content encodes their number."""

from __future__ import annotations

import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import cv2
import numpy as np

BOUNDARY = "123456789000000000000987654321"


def synthetic_frame(n: int, width: int = 320, height: int = 240) -> np.ndarray:
    """A frame with a white square whose column encodes ``n`` (mod the width)."""
    img = np.full((height, width, 3), 40, np.uint8)
    x = (n * 7) % (width - 20)
    img[100:120, x : x + 20] = 255
    return img


class MjpegServer:
    """Serves ``/stream`` at ``fps`` until ``stop``; ``url`` is the stream address."""

    def __init__(self, port: int = 0, fps: float = 30.0) -> None:
        self.fps = fps
        self.sent = 0
        self._stop = threading.Event()
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *args: object) -> None:
                pass

            def do_GET(self) -> None:
                if self.path != "/stream":
                    self.send_error(404)
                    return
                self.send_response(200)
                self.send_header("Content-Type", f"multipart/x-mixed-replace;boundary={BOUNDARY}")
                self.end_headers()
                try:
                    while not outer._stop.is_set():
                        _ok, jpg = cv2.imencode(".jpg", synthetic_frame(outer.sent))
                        data = jpg.tobytes()
                        self.wfile.write(
                            f"--{BOUNDARY}\r\nContent-Type: image/jpeg\r\nContent-Length: {len(data)}\r\n\r\n".encode()
                        )
                        self.wfile.write(data + b"\r\n")
                        outer.sent += 1
                        time.sleep(1.0 / outer.fps)
                except (BrokenPipeError, ConnectionResetError):
                    pass

        self._httpd = ThreadingHTTPServer(("127.0.0.1", port), Handler)
        self._httpd.daemon_threads = True
        self.port = self._httpd.server_address[1]
        self.url = f"http://127.0.0.1:{self.port}/stream"
        self._thread = threading.Thread(target=self._httpd.serve_forever, daemon=True)
        self._thread.start()

    def stop(self) -> None:
        """Drop every stream and stop listening."""
        self._stop.set()
        self._httpd.shutdown()
        self._httpd.server_close()
