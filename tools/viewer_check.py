"""Open a recording in Rerun's real web viewer, screenshot it in headless Chromium, check the views are not empty.

    python tools/viewer_check.py out/three-havs/recording.rrd --out docs/figures/viewer_default.png
    python tools/viewer_check.py REC.rrd --out shot.png --region 0,0.05,0.5,0.6 --colour 66,133,244
    python tools/viewer_check.py REC.rrd --out follow.png --blueprint follow.rbl

What it does:
1. `rerun --serve-web REC.rrd` on loopback (127.0.0.1, free ports): the viewer's gRPC server holds the
   recording, its web server hosts the wasm viewer.
2. Chromium (Debian's `chromium`), headless, software WebGL (`--use-angle=swiftshader`), opens
   `http://127.0.0.1:W/?url=rerun+http://127.0.0.1:G/proxy&renderer=webgl`. It is driven over the DevTools
   protocol on a pipe (`--remote-debugging-pipe`: JSON messages ending in NUL on fds 3 and 4), so no
   browser-automation package is needed; a `--screenshot` flag alone fires before the wasm has loaded
   (the blank screenshots of an earlier attempt).
3. It waits in real time and takes screenshots until two in a row are nearly the same and the checks
   below pass (the viewer has loaded and laid out the recording; the welcome screen it shows while it
   connects is steady too), or the time is up, then saves the last.
4. Each `--region` (fractions x0,y0,x1,y1 of the window) must not be empty: the standard deviation of its
   grey levels must exceed `--min-std` (an empty Rerun view is one flat background colour, std < 1), and
   with `--colour`s at least `--min-pixels` of its pixels must be within 40 (RGB distance) of one of them:
   the simulators' colours show that the data is drawn, not only a plot's grid or a view's frame.

`--blueprint FILE.rbl` loads a blueprint beside the recording (e.g. one zoomed on a collision). The time
cursor stands at the end of the recording (a `#when=step@N` fragment on the data URL was tried and ignored
by the 0.41 web viewer).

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
import signal
import socket
import subprocess
import sys
import time
from contextlib import ExitStack, contextmanager, suppress
from pathlib import Path
from urllib.parse import quote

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
def serve_recording(rrd: Path, timeout: float = 30.0, blueprint: Path | None = None):
    """`rerun --serve-web` of one .rrd (and a blueprint .rbl) on loopback; yields the viewer URL (webgl
    renderer)."""
    rerun = find_rerun()
    grpc, web = free_port(), free_port()
    command = [rerun, "--serve-web", "--bind", "127.0.0.1", "--port", str(grpc), "--web-viewer-port", str(web),
               str(rrd), *([str(blueprint)] if blueprint else [])]
    # Its own process group: the `rerun` on PATH may be a Python launcher whose child is the viewer binary, and
    # stopping only the launcher would leave the server running (it did, serving at a core's worth of CPU).
    server = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        wait_for_port(grpc, timeout)
        wait_for_port(web, timeout)
        data = f"rerun+http://127.0.0.1:{grpc}/proxy"
        yield f"http://127.0.0.1:{web}/?url={quote(data, safe='')}&renderer=webgl"
    finally:
        stop_group(server)


def stop_group(process: subprocess.Popen, wait: float = 10.0) -> None:
    """SIGTERM to `process`'s whole process group, SIGKILL to what is left of it after `wait` seconds."""
    with suppress(ProcessLookupError):
        os.killpg(process.pid, signal.SIGTERM)
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline:
            process.poll()  # reap the launcher, so that only live members keep the group
            os.killpg(process.pid, 0)  # ProcessLookupError once every member has exited
            time.sleep(0.1)
        os.killpg(process.pid, signal.SIGKILL)
    with suppress(subprocess.TimeoutExpired):
        process.wait(wait)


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
        return base64.b64decode(self.call("Page.captureScreenshot", timeout=300.0, format="png")["data"])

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


def rgb(png: bytes):
    """(H, W, 3) float RGB of a PNG."""
    import numpy as np
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def grey(png: bytes):
    """(H, W) float grey levels of a PNG."""
    return rgb(png).mean(axis=-1)


def crop(image, region: tuple[float, float, float, float]):
    """The part of an (H, W, ...) image in region (x0, y0, x1, y1), fractions of the image."""
    h, w = image.shape[:2]
    x0, y0, x1, y1 = region
    return image[int(y0 * h):max(int(y1 * h), int(y0 * h) + 1), int(x0 * w):max(int(x1 * w), int(x0 * w) + 1)]


def region_std(image, region: tuple[float, float, float, float]) -> float:
    """Standard deviation of the grey levels in a region of an (H, W, 3) image."""
    return float(crop(image, region).mean(axis=-1).std())


def coloured_pixels(image, region, colours, tolerance: float = 40.0) -> int:
    """Pixels of the region within `tolerance` (Euclidean RGB distance) of any of `colours`."""
    import numpy as np

    part = crop(image, region)[..., None, :]
    distance = np.linalg.norm(part - np.asarray(colours, dtype=float)[None, None], axis=-1)
    return int((distance.min(axis=-1) <= tolerance).sum())


def settled_screenshot(tools: DevTools, min_wait: float, timeout: float, interval: float = 5.0,
                       ready=None, steady_shots: int = 3) -> bytes:
    """Screenshots every `interval` s after `min_wait` s until `steady_shots` in a row differ in < 0.5 % of
    the pixels and `ready(png)` holds for the last (the viewer has loaded the wasm and the recording and laid
    it out: the welcome screen it shows while it connects is steady too, hence `ready`; a large recording
    streams in for a while, hence several steady shots), or `timeout` s have passed."""
    time.sleep(min_wait)
    started = time.monotonic()
    shot, steady = tools.screenshot(), 0
    while time.monotonic() - started < timeout:
        time.sleep(interval)
        previous, shot = shot, tools.screenshot()
        a, b = grey(previous), grey(shot)
        steady = steady + 1 if a.shape == b.shape and (abs(a - b) > 8).mean() < 0.005 else 0
        if steady >= steady_shots - 1 and (ready is None or ready(shot)):
            break
    return shot


def capture(rrd: Path, out: Path, width: int = 1600, height: int = 1000, min_wait: float = 15.0,
            timeout: float = 240.0, blueprint: Path | None = None, ready=None) -> bytes:
    """Serve `rrd`, screenshot the web viewer once it has settled (and `ready(png)` holds, if given), write
    the PNG to `out`; returns it."""
    chromium = find_chromium()
    with ExitStack() as stack:
        url = stack.enter_context(serve_recording(rrd, blueprint=blueprint))
        tools = DevTools(chromium, width, height)
        stack.callback(tools.close)
        tools.open_page(url, width, height)
        png = settled_screenshot(tools, min_wait, timeout, ready=ready)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_bytes(png)
    return png


def parse_region(text: str) -> tuple[float, float, float, float]:
    values = tuple(float(v) for v in text.split(","))
    if len(values) != 4 or not all(0 <= v <= 1 for v in values) or values[0] >= values[2] or values[1] >= values[3]:
        raise argparse.ArgumentTypeError(f"--region must be x0,y0,x1,y1 fractions in [0, 1] with x0<x1, y0<y1; "
                                         f"got {text!r}")
    return values


def parse_colour(text: str) -> tuple[int, int, int]:
    values = tuple(int(v) for v in text.split(","))
    if len(values) != 3 or not all(0 <= v <= 255 for v in values):
        raise argparse.ArgumentTypeError(f"--colour must be R,G,B in [0, 255]; got {text!r}")
    return values


def check(png: bytes, regions, colours=(), min_std: float = 4.0, min_pixels: int = 30) -> list[tuple[bool, str]]:
    """(passed, one line) per region (the whole image if none)."""
    image = rgb(png)
    results = []
    for region in regions or [(0.0, 0.0, 1.0, 1.0)]:
        std = region_std(image, region)
        passed, line = std > min_std, f"grey std {std:.1f}"
        if colours:
            count = coloured_pixels(image, region, colours)
            passed &= count >= min_pixels
            line += f", {count} pixels in the given colours"
        results.append((passed, f"{'ok   ' if passed else 'EMPTY'} region {','.join(f'{v:g}' for v in region)}: "
                                f"{line}"))
    return results


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("rrd", type=Path, help="the recording")
    parser.add_argument("--out", type=Path, required=True, help="screenshot PNG to write")
    parser.add_argument("--region", type=parse_region, action="append", default=[],
                        help="x0,y0,x1,y1 (fractions of the window) that must not be empty; repeatable")
    parser.add_argument("--min-std", type=float, default=4.0, help="least grey-level std of a region (default 4)")
    parser.add_argument("--colour", type=parse_colour, action="append", default=[],
                        help="R,G,B a region must show (any of them, --min-pixels of it); repeatable")
    parser.add_argument("--min-pixels", type=int, default=30, help="least pixels in the --colours (default 30)")
    parser.add_argument("--blueprint", type=Path, help="a blueprint .rbl to load beside the recording")
    parser.add_argument("--size", default="1600x1000", help="window size WxH (default 1600x1000)")
    parser.add_argument("--wait", type=float, default=15.0, help="seconds before the first screenshot (default 15)")
    parser.add_argument("--timeout", type=float, default=240.0,
                        help="seconds to wait at most for the views to be drawn (default 240)")
    args = parser.parse_args(argv)
    if find_chromium() is None or find_rerun() is None:
        print("viewer check needs chromium (apt-get install -y chromium) and the rerun CLI (rerun-sdk)")
        return 2
    if not args.rrd.is_file():
        parser.error(f"rrd {str(args.rrd)!r} is not a file")
    width, height = (int(v) for v in args.size.lower().split("x"))

    def ready(png: bytes) -> bool:
        return all(passed for passed, _ in check(png, args.region, args.colour, args.min_std, args.min_pixels))

    png = capture(args.rrd, args.out, width, height, min_wait=args.wait, timeout=args.timeout,
                  blueprint=args.blueprint, ready=ready)
    results = check(png, args.region, args.colour, args.min_std, args.min_pixels)
    for _, line in results:
        print(line)
    print(f"screenshot: {args.out}")
    return 0 if all(passed for passed, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
