"""Open the report in headless Chromium, as a reader would, without extra dependencies.

Talks the Chrome DevTools Protocol over ``--remote-debugging-pipe`` (file descriptors
3 and 4, NUL-separated JSON), so neither a WebDriver binary nor a Python package is
needed: only the Debian ``chromium`` package. Used by ``tests/test_browser.py`` and for
screenshots::

    python -m gwpaper.report.browser report/index.html --screenshot shot.png \\
        [--click 'table-3.2/M_sup/two/E']
"""
from __future__ import annotations

import argparse
import base64
import fcntl
import json
import os
import select
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome")


def find_chromium() -> str | None:
    env = os.environ.get("GWPAPER_CHROMIUM")
    if env:
        return env if shutil.which(env) or Path(env).exists() else None
    for name in CANDIDATES:
        path = shutil.which(name)
        if path:
            return path
    return None


class CDPError(RuntimeError):
    pass


class Browser:
    """One headless Chromium with one page; ``with Browser() as b: b.open(path)``."""

    def __init__(self, executable: str | None = None, *, width: int = 1280, height: int = 900,
                 timeout: float = 60.0) -> None:
        self.executable = executable or find_chromium()
        if not self.executable:
            raise CDPError("no chromium executable found (Debian package: chromium)")
        self.width, self.height, self.timeout = width, height, timeout
        self._id = 0
        self._buf = b""
        self.events: list[dict] = []
        self.session: str | None = None

    # -- process and transport ------------------------------------------------------
    def __enter__(self) -> "Browser":
        self._profile = tempfile.TemporaryDirectory(prefix="gwpaper-chromium-")
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def wire():  # in the child: the pipes become fds 3 (commands) and 4 (replies)
            a = fcntl.fcntl(to_child_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_child_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [self.executable, "--headless=new", "--remote-debugging-pipe", "--no-sandbox",
                "--disable-gpu", "--disable-dev-shm-usage", "--no-first-run",
                "--no-default-browser-check", "--disable-extensions", "--disable-sync",
                "--disable-background-networking", "--disable-component-update",
                "--mute-audio", "--hide-scrollbars",
                f"--user-data-dir={self._profile.name}",
                f"--window-size={self.width},{self.height}", "about:blank"]
        self._log = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=self._log,
                                     stderr=self._log, pass_fds=(3, 4), preexec_fn=wire,
                                     close_fds=True)
        os.close(to_child_r)
        os.close(from_child_w)
        try:
            target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            self.session = self.call("Target.attachToTarget",
                                     {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                self.call(f"{domain}.enable")
            self.call("Emulation.setDeviceMetricsOverride",
                      {"width": self.width, "height": self.height, "deviceScaleFactor": 1,
                       "mobile": False})
        except Exception:
            self.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, *exc) -> None:
        try:
            if self.proc.poll() is None:
                try:
                    self._send({"id": self._next(), "method": "Browser.close"})
                    self.proc.wait(timeout=10)
                except Exception:
                    pass
            if self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
        finally:
            for fd in (self._to_child, self._from_child):
                try:
                    os.close(fd)
                except OSError:
                    pass
            self._log.close()
            self._profile.cleanup()

    def _next(self) -> int:
        self._id += 1
        return self._id

    def _send(self, msg: dict) -> None:
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self._to_child, data)
            data = data[n:]

    def _read(self, deadline: float) -> dict:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CDPError("timed out waiting for Chromium")
            ready, _, _ = select.select([self._from_child], [], [], min(left, 1.0))
            if ready:
                chunk = os.read(self._from_child, 1 << 16)
                if not chunk:
                    self._log.seek(0)
                    raise CDPError("Chromium closed the pipe: "
                                   + self._log.read()[-2000:].decode(errors="replace"))
                self._buf += chunk
            elif self.proc.poll() is not None:
                raise CDPError(f"Chromium exited with status {self.proc.returncode}")
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, params: dict | None = None, *, timeout: float | None = None) -> dict:
        mid = self._next()
        msg: dict[str, Any] = {"id": mid, "method": method, "params": params or {}}
        if self.session and not method.startswith(("Target.", "Browser.")):
            msg["sessionId"] = self.session
        self._send(msg)
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            reply = self._read(deadline)
            if reply.get("id") == mid:
                if "error" in reply:
                    raise CDPError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            if "method" in reply:
                self.events.append(reply)

    def wait_event(self, method: str, timeout: float | None = None) -> dict:
        for i, ev in enumerate(self.events):
            if ev.get("method") == method:
                return self.events.pop(i)
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            ev = self._read(deadline)
            if ev.get("method") == method:
                return ev
            if "method" in ev:
                self.events.append(ev)

    # -- page helpers ---------------------------------------------------------------
    def open(self, path: str | os.PathLike) -> None:
        url = Path(path).resolve().as_uri()
        self.events.clear()
        self.call("Page.navigate", {"url": url})
        self.wait_event("Page.loadEventFired")
        self.evaluate("new Promise(r => setTimeout(r, 200))", await_promise=True)

    def evaluate(self, expression: str, *, await_promise: bool = False) -> Any:
        res = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                             "awaitPromise": await_promise})
        if "exceptionDetails" in res:
            raise CDPError(f"page script failed: {res['exceptionDetails']}")
        return res.get("result", {}).get("value")

    def console_errors(self) -> list[str]:
        """Console errors, uncaught exceptions, error log entries and failed loads so far."""
        # drain pending events without blocking
        while True:
            ready, _, _ = select.select([self._from_child], [], [], 0.05)
            if not ready and b"\0" not in self._buf:
                break
            ev = self._read(time.monotonic() + 5)
            if "method" in ev:
                self.events.append(ev)
        out = []
        for ev in self.events:
            m, p = ev.get("method"), ev.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console." + p["type"] + ": " + " ".join(
                    str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("exception: " + str(d.get("exception", {}).get("description", d.get("text"))))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                e = p["entry"]
                out.append(f"log: {e.get('text')} {e.get('url', '')}".strip())
            elif m == "Network.loadingFailed" and not p.get("canceled"):
                out.append(f"load failed: {p.get('errorText')} ({p.get('type')})")
        return out

    def images(self) -> list[dict]:
        return self.evaluate(
            "Array.from(document.images).map(i => ({src: i.getAttribute('src'), "
            "complete: i.complete, width: i.naturalWidth, height: i.naturalHeight}))")

    def click_selector(self, selector: str) -> None:
        """A real mouse click (press + release) at the centre of the first match."""
        rect = self.evaluate(
            "(() => { const e = document.querySelector(%s); if (!e) return null;"
            " e.scrollIntoView({block: 'center'}); const r = e.getBoundingClientRect();"
            " const x = r.left + r.width / 2, y = r.top + r.height / 2;"
            " const hit = document.elementFromPoint(x, y);"
            " return {x: x, y: y, hit: !!hit && (hit === e || e.contains(hit)),"
            " on: hit ? hit.tagName + (hit.id ? '#' + hit.id : '') : null}; })()" % json.dumps(selector))
        if rect is None:
            raise CDPError(f"no element matches {selector}")
        if not rect["hit"]:  # a reader could not click it either
            raise CDPError(f"{selector} is covered by {rect['on']}")
        for kind in ("mouseMoved", "mousePressed", "mouseReleased"):
            params = {"type": kind, "x": rect["x"], "y": rect["y"]}
            if kind != "mouseMoved":
                params.update(button="left", clickCount=1)
            self.call("Input.dispatchMouseEvent", params)
        self.evaluate("new Promise(r => setTimeout(r, 100))", await_promise=True)

    def click_cell(self, cell_id: str) -> None:
        self.click_selector(f'[data-cell-id="{_css_string(cell_id)}"]')

    def screenshot(self, path: str | os.PathLike, *, full_page: bool = False) -> Path:
        params: dict[str, Any] = {"format": "png"}
        if full_page:
            size = self.evaluate("({w: document.documentElement.scrollWidth,"
                                 " h: document.documentElement.scrollHeight})")
            params.update(captureBeyondViewport=True,
                          clip={"x": 0, "y": 0, "width": size["w"], "height": size["h"], "scale": 1})
        data = self.call("Page.captureScreenshot", params)["data"]
        path = Path(path)
        path.write_bytes(base64.b64decode(data))
        return path


def _css_string(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Open an HTML report in headless Chromium.")
    ap.add_argument("html")
    ap.add_argument("--screenshot", help="write a PNG of the viewport (after --click)")
    ap.add_argument("--full-page", action="store_true")
    ap.add_argument("--click", metavar="CELL_ID", help="click this table cell first")
    ap.add_argument("--scroll-to", metavar="ELEMENT_ID", help="scroll this element to the top")
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=900)
    args = ap.parse_args(argv)
    with Browser(width=args.width, height=args.height) as b:
        b.open(args.html)
        bad = [i for i in b.images() if not i["complete"] or not i["width"]]
        if args.click:
            b.click_cell(args.click)
        if args.scroll_to:
            b.evaluate("document.getElementById(%s).scrollIntoView()" % json.dumps(args.scroll_to))
        if args.screenshot:
            b.screenshot(args.screenshot, full_page=args.full_page)
        errors = b.console_errors()
    for e in errors:
        print("error:", e)
    for i in bad:
        print("image not loaded:", i["src"])
    print(f"{len(errors)} console errors, {len(bad)} images not loaded")
    return 1 if errors or bad else 0


if __name__ == "__main__":
    sys.exit(main())
