"""Headless Chromium for the tests, driven over the DevTools protocol (a websocket).

Debian's `chromium` (.ci/run installs it) is started with a debugging port on the
loopback interface; the tests open pages, read element geometry, count the requests a
page makes, take screenshots of elements and print to PDF. Nothing leaves the machine.
"""

from __future__ import annotations

import base64
import contextlib
import io
import json
import os
import shutil
import subprocess
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest


def chromium() -> str:
    """The Chromium executable; skips the test where there is none (fails in CI)."""
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("CI must install Debian's chromium (see .ci/run)")
        pytest.skip("headless Chromium is not installed here (CI installs it)")
    return found


class Page:
    """A tab: protocol calls, and the events the browser sent meanwhile."""

    def __init__(self, socket: Any) -> None:
        self.socket = socket
        self.events: list[dict[str, Any]] = []
        self._next = 0

    def call(self, method: str, **params: Any) -> dict[str, Any]:
        """One protocol command; its result (events that arrive meanwhile are kept)."""
        self._next += 1
        self.socket.send(json.dumps({"id": self._next, "method": method, "params": params}))
        while True:
            message = json.loads(self.socket.recv(timeout=60))
            if message.get("id") == self._next:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message["result"]
            self.events.append(message)

    def evaluate(self, expression: str) -> Any:
        """The value of a JavaScript expression in the page (JSON-serialisable)."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            raise RuntimeError(result["exceptionDetails"]["text"])
        return result["result"].get("value")

    def open(self, path: Path, width: int = 1366, height: int = 768) -> None:
        """Load a file at a window size [CSS px] and wait until it has loaded."""
        self.call("Network.enable")
        self.call("Page.enable")
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)
        url = path.resolve().as_uri()
        self.call("Page.navigate", url=url)
        deadline = time.monotonic() + 60
        while self.evaluate("location.href + ' ' + document.readyState") != f"{url} complete":
            if time.monotonic() > deadline:
                raise TimeoutError(f"{url} did not load")
            time.sleep(0.05)

    def requests(self) -> list[str]:
        """The URL of every request the page made."""
        return [e["params"]["request"]["url"] for e in self.events
                if e.get("method") == "Network.requestWillBeSent"]

    def box(self, selector: str) -> list[dict[str, float]]:
        """The page-coordinate boxes [CSS px] of the elements a selector matches."""
        return self.evaluate(
            f"[...document.querySelectorAll({json.dumps(selector)})].map(e => {{"
            "const r = e.getBoundingClientRect(); return {x: r.x + scrollX, "
            "y: r.y + scrollY, width: r.width, height: r.height}})")

    def screenshot(self, box: dict[str, float]) -> Any:
        """A PIL image of a page region (rendered even below the window)."""
        from PIL import Image

        shot = self.call("Page.captureScreenshot", format="png", captureBeyondViewport=True,
                         clip={**box, "scale": 1})
        return Image.open(io.BytesIO(base64.b64decode(shot["data"]))).convert("RGB")


class Browser:
    """One headless Chromium with its own profile folder."""

    def __init__(self, folder: Path) -> None:
        profile = folder / "profile"
        self.process = subprocess.Popen(
            [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-background-networking", "--disable-component-update",
             "--disable-sync", "--disable-extensions", "--remote-debugging-address=127.0.0.1",
             "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = profile / "DevToolsActivePort"
        deadline = time.monotonic() + 60
        while not port_file.is_file() or not port_file.read_text().strip():
            if time.monotonic() > deadline or self.process.poll() is not None:
                self.close()
                raise RuntimeError("Chromium did not start")
            time.sleep(0.05)
        self.port = int(port_file.read_text().split()[0])

    @contextlib.contextmanager
    def page(self) -> Iterator[Page]:
        """A new tab, closed after the block."""
        from websockets.sync.client import connect

        request = urllib.request.Request(f"http://127.0.0.1:{self.port}/json/new?about:blank",
                                         method="PUT")
        with urllib.request.urlopen(request, timeout=30) as response:
            target = json.load(response)
        with connect(target["webSocketDebuggerUrl"], max_size=None) as socket:
            yield Page(socket)
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/json/close/{target['id']}",
                                    timeout=30):
            pass

    def close(self) -> None:
        """Stop the browser."""
        self.process.terminate()
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.process.kill()


def drawn_fraction(image) -> float:  # type: ignore[no-untyped-def]
    """The share of pixels that are not (near) white."""
    pixels = np.asarray(image)
    return float((pixels.min(axis=2) < 200).mean()) if pixels.size else 0.0
