"""Open a recording in Rerun's real web viewer, screenshot it in headless Chromium, check the views are not empty.

    python tools/viewer_check.py out/three-havs/recording.rrd --out docs/figures/viewer_default.png
    python tools/viewer_check.py REC.rrd --out shot.png --region 0,0.05,0.5,0.6 --region 0.5,0.05,1,0.6

What it does:
1. `rerun --serve-web REC.rrd` on loopback (127.0.0.1, free ports): the viewer's gRPC server holds the
   recording, its web server hosts the wasm viewer.
2. Chromium (Debian's `chromium`), headless, software WebGL (`--use-angle=swiftshader`), opens
   `http://127.0.0.1:W/?url=rerun+http://127.0.0.1:G/proxy&renderer=webgl`. It is driven over the DevTools
   protocol on a pipe (`--remote-debugging-pipe`: JSON messages ending in NUL on fds 3 and 4), so no
   browser-automation package is needed; a `--screenshot` flag alone fires before the wasm has loaded
   (the blank screenshots of an earlier attempt).
3. It waits in real time and takes screenshots until two in a row are nearly the same (the viewer has
   loaded and laid out the recording), then saves the last.
4. Each `--region` (fractions x0,y0,x1,y1 of the window) must not be empty: the standard deviation of its
   grey levels must exceed `--min-std` (an empty Rerun view is one flat background colour, std < 1).

Exit status 0 when every region passes, 1 otherwise (one line per region either way), 2 when Chromium or
the rerun CLI is missing. tests/test_viewer.py runs it; docs/figures/viewer_*.png are its screenshots.
"""

from __future__ import annotations

import argparse
import base64
import io
import json
import os
import shutil
import socket
import subprocess
import sys
import time
from contextlib import ExitStack, contextmanager
from pathlib import Path

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "chrome")
"""Executables tried in order for Chromium."""

CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                  "--ignore-gpu-blocklist", "--disable-dev-shm-usage", "--no-first-run", "--mute-audio",
                  "--hide-scrollbars")
"""Headless Chromium with software WebGL (SwiftShader), as on a machine without a GPU or display."""


def find_chromium() -> str | None:
    for name in CHROMIUM_NAMES:
        if path := shutil.which(name):
            return path
    return None


def find_rerun() -> str | None:
    candidate = Path(sys.executable).parent / "rerun"
    return str(candidate) if candidate.exists() else shutil.which("rerun")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port: int, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port} after {timeout:.0f} s")


@contextmanager
def serve_recording(rrd: Path, timeout: float = 30.0):
    """`rerun --serve-web` of one .rrd on loopback; yields the viewer URL (webgl renderer)."""
    rerun = find_rerun()
    grpc, web = free_port(), free_port()
    command = [rerun, "--serve-web", "--bind", "127.0.0.1", "--port", str(grpc), "--web-viewer-port", str(web),
               str(rrd)]
    server = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_for_port(grpc, timeout)
        wait_for_port(web, timeout)
        yield f"http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy&renderer=webgl"
    finally:
        server.terminate()
        try:
            server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()


class DevTools:
    """The Chrome DevTools protocol over `--remote-debugging-pipe` (we write fd 3, Chromium writes fd 4)."""

    def __init__(self, chromium: str, width: int, height: int):
        to_chrome_r, self._write_fd = os.pipe()
        self._read_fd, from_chrome_w = os.pipe()

        def child_fds():  # fd 3 = commands in, fd 4 = responses out, in the child only
            high_r, high_w = os.dup(to_chrome_r) + 100, os.dup(from_chrome_w) + 100
            os.dup2(to_chrome_r, high_r)  # out of the way of 3 and 4 first
            os.dup2(from_chrome_w, high_w)
            os.dup2(high_r, 3)
            os.dup2(high_w, 4)

        flags = [*CHROMIUM_FLAGS, f"--window-size={width},{height}", "--remote-debugging-pipe",
                 f"--user-data-dir={os.environ.get('TMPDIR', '/tmp')}/pj-viewer-check-{os.getpid()}", "about:blank"]
        self.process = subprocess.Popen([chromium, *flags], close_fds=False, preexec_fn=child_fds,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buffer = b""
        self._next_id = 0
        self.session: str | None = None

    def call(self, method: str, timeout: float = 60.0, **params):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params}
        if self.session is not None and not method.startswith("Target."):
            message["sessionId"] = self.session
        os.write(self._write_fd, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            reply = self._read_message(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise RuntimeError(f"DevTools {method}: {reply['error']}")
                return reply.get("result", {})
        raise TimeoutError(f"DevTools {method}: no reply in {timeout:.0f} s")

    def _read_message(self, deadline: float) -> dict:
        import select

        while b"\0" not in self._buffer:
            ready, _, _ = select.select([self._read_fd], [], [], max(0.0, deadline - time.monotonic()))
            if not ready:
                raise TimeoutError("DevTools: no message from Chromium")
            chunk = os.read(self._read_fd, 1 << 20)
            if not chunk:
                raise RuntimeError("DevTools: Chromium closed the pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def open_page(self, url: str, width: int, height: int) -> None:
        targets = self.call("Target.getTargets")["targetInfos"]
        page = next(t for t in targets if t["type"] == "page")
        self.session = self.call("Target.attachToTarget", targetId=page["targetId"], flatten=True)["sessionId"]
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)
        self.call("Page.enable")
        self.call("Page.navigate", url=url)

    def screenshot(self) -> bytes:
        return base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])

    def close(self) -> None:
        try:
            self.call("Browser.close", timeout=5)
        except (RuntimeError, TimeoutError, OSError):
            pass
        try:
            self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        os.close(self._write_fd)
        os.close(self._read_fd)


def grey(png: bytes):
    """(H, W) float grey levels of a PNG."""
    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=float)


def region_std(image, region: tuple[float, float, float, float]) -> float:
    """Standard deviation of the grey levels in region (x0, y0, x1, y1), fractions of the image."""
    h, w = image.shape
    x0, y0, x1, y1 = region
    crop = image[int(y0 * h):max(int(y1 * h), int(y0 * h) + 1), int(x0 * w):max(int(x1 * w), int(x0 * w) + 1)]
    return float(crop.std())


def settled_screenshot(tools: DevTools, min_wait: float, timeout: float, interval: float = 3.0) -> bytes:
    """Screenshots every `interval` s after `min_wait` s, until two in a row differ in < 0.5 % of the
    pixels (the viewer has loaded the wasm, the recording and laid it out) or `timeout` s have passed."""
    time.sleep(min_wait)
    started, previous = time.monotonic(), None
    shot = tools.screenshot()
    while time.monotonic() - started < timeout:
        time.sleep(interval)
        previous, shot = shot, tools.screenshot()
        a, b = grey(previous), grey(shot)
        if a.shape == b.shape and (abs(a - b) > 8).mean() < 0.005 and grey(shot).std() > 5:
            break
    return shot


def capture(rrd: Path, out: Path, width: int = 1600, height: int = 1000, min_wait: float = 15.0,
            timeout: float = 120.0) -> bytes:
    """Serve `rrd`, screenshot the web viewer once it has settled, write the PNG to `out`; returns it."""
    chromium = find_chromium()
    with ExitStack() as stack:
        url = stack.enter_context(serve_recording(rrd))
        tools = DevTools(chromium, width, height)
        stack.callback(tools.close)
        tools.open_page(url, width, height)
        png = settled_screenshot(tools, min_wait, timeout)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(png)
    return png


def parse_region(text: str) -> tuple[float, float, float, float]:
    values = tuple(float(v) for v in text.split(","))
    if len(values) != 4 or not all(0 <= v <= 1 for v in values) or values[0] >= values[2] or values[1] >= values[3]:
        raise argparse.ArgumentTypeError(f"--region must be x0,y0,x1,y1 fractions in [0, 1] with x0<x1, y0<y1; "
                                         f"got {text!r}")
    return values


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("rrd", type=Path, help="the recording")
    parser.add_argument("--out", type=Path, required=True, help="screenshot PNG to write")
    parser.add_argument("--region", type=parse_region, action="append", default=[],
                        help="x0,y0,x1,y1 (fractions of the window) that must not be empty; repeatable")
    parser.add_argument("--min-std", type=float, default=4.0, help="least grey-level std of a region (default 4)")
    parser.add_argument("--size", default="1600x1000", help="window size WxH (default 1600x1000)")
    parser.add_argument("--wait", type=float, default=15.0, help="seconds before the first screenshot (default 15)")
    args = parser.parse_args(argv)
    if find_chromium() is None or find_rerun() is None:
        print("viewer check needs chromium (apt-get install -y chromium) and the rerun CLI (rerun-sdk)")
        return 2
    if not args.rrd.is_file():
        parser.error(f"rrd {str(args.rrd)!r} is not a file")
    width, height = (int(v) for v in args.size.lower().split("x"))
    image = grey(capture(args.rrd, args.out, width, height, min_wait=args.wait))
    ok = True
    for region in args.region or [(0.0, 0.0, 1.0, 1.0)]:
        std = region_std(image, region)
        passed = std > args.min_std
        ok &= passed
        print(f"{'ok  ' if passed else 'EMPTY'} region {','.join(f'{v:g}' for v in region)}: grey std {std:.1f}")
    print(f"screenshot: {args.out}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
