"""A real headless Chromium for tests, driven over the DevTools protocol on a pipe
(``--remote-debugging-pipe``: commands on fd 3, replies on fd 4, each message ending in a NUL
byte), so no extra library and no TCP port are needed.

:func:`find_chromium` gives the browser's path or None; :class:`Browser` loads a page and
reports what a reviewer would check by hand: every request it made (URL and whether it
failed), console messages and uncaught exceptions, the images and links in the DOM, and a
PNG screenshot.
"""

from __future__ import annotations

import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-dev-shm-usage",
    "--hide-scrollbars",
    "--mute-audio",
)


def _high(fd: int) -> int:
    """``fd`` moved to a number of at least 10 (the original is closed)."""
    import fcntl

    new = fcntl.fcntl(fd, fcntl.F_DUPFD, 10)
    os.close(fd)
    return new


def find_chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@dataclass
class PageLoad:
    url: str
    requests: list[str] = field(default_factory=list)  # every URL the page asked for
    failed: list[tuple[str, str]] = field(default_factory=list)  # (url, error text)
    console: list[tuple[str, str]] = field(default_factory=list)  # (level, text)
    exceptions: list[str] = field(default_factory=list)
    images: list[dict] = field(default_factory=list)  # src, complete, naturalWidth
    links: list[str] = field(default_factory=list)  # resolved hrefs
    screenshot: bytes = b""
    text: str = ""  # document.body.innerText

    @property
    def errors(self) -> list[str]:
        """Console errors, failed loads and exceptions: what makes a page broken."""
        out = [f"console {lvl}: {t}" for lvl, t in self.console if lvl in ("error", "assert")]
        out += [f"failed to load {u}: {e}" for u, e in self.failed]
        return out + [f"exception: {e}" for e in self.exceptions]


class Browser:
    """One headless Chromium with a fresh profile; use as a context manager."""

    def __init__(self, executable: str, width: int = 1280, height: int = 900) -> None:
        self.profile = tempfile.mkdtemp(prefix="paastar-chromium-")
        cmd_r, self._cmd_w = os.pipe()
        self._resp_r, resp_w = os.pipe()
        # The child's ends above fd 9, so that the shell's "3<&N 4>&M" cannot clobber them.
        cmd_r, resp_w = (_high(fd) for fd in (cmd_r, resp_w))
        args = [
            executable,
            *FLAGS,
            f"--user-data-dir={self.profile}",
            f"--window-size={width},{height}",
            "--remote-debugging-pipe",
            "about:blank",
        ]
        # fd 3 and 4 in the child: bash's redirections put the pipe ends there (dash cannot
        # name fds above 9).
        script = f'exec "$@" 3<&{cmd_r} 4>&{resp_w}'
        self.proc = subprocess.Popen(
            ["bash", "-c", script, "bash", *args],
            pass_fds=(cmd_r, resp_w),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(cmd_r)
        os.close(resp_w)
        self._buf = b""
        self._id = 0
        self._events: list[dict] = []
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)[
            "sessionId"
        ]
        for domain in ("Page", "Runtime", "Network", "Log"):
            self.call(f"{domain}.enable", session=True)

    # protocol -----------------------------------------------------------------------------

    def _send(self, msg: dict) -> None:
        os.write(self._cmd_w, json.dumps(msg).encode() + b"\0")

    def _read(self, deadline: float) -> dict:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("Chromium did not answer in time")
            ready, _, _ = select.select([self._resp_r], [], [], left)
            if ready:
                chunk = os.read(self._resp_r, 1 << 20)
                if not chunk:
                    raise RuntimeError("Chromium closed the DevTools pipe")
                self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, session: bool = False, timeout: float = 30.0, **params):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        self._send(msg)
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read(deadline)
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self._events.append(reply)

    def _wait_for(self, method: str, timeout: float = 30.0) -> None:
        deadline = time.monotonic() + timeout
        while not any(e.get("method") == method for e in self._events):
            self._events.append(self._read(deadline))

    def evaluate(self, expression: str):
        r = self.call(
            "Runtime.evaluate", session=True, expression=expression, returnByValue=True
        )
        return r["result"].get("value")

    # pages ------------------------------------------------------------------------------

    def load(self, url: str, timeout: float = 30.0, javascript: bool = True) -> PageLoad:
        """Navigate to ``url``, wait for its load event, and collect what happened
        (``javascript`` False: with the page's scripts disabled, as a reader who turned them
        off would see it)."""
        self.call("Emulation.setScriptExecutionDisabled", session=True, value=not javascript)
        self._events = []
        self.call("Page.navigate", session=True, url=url)
        self._wait_for("Page.loadEventFired", timeout)
        # Let late console messages and resource failures arrive.
        settle = time.monotonic() + 0.3
        while time.monotonic() < settle:
            try:
                self._events.append(self._read(settle))
            except TimeoutError:
                break
        out = PageLoad(url)
        urls: dict[str, str] = {}
        for e in self._events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Network.requestWillBeSent":
                urls[p["requestId"]] = p["request"]["url"]
                out.requests.append(p["request"]["url"])
            elif m == "Network.loadingFailed":
                rid = p.get("requestId", "")
                out.failed.append((urls.get(rid, rid), p.get("errorText", "")))
            elif m == "Runtime.consoleAPICalled":
                text = " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"])
                out.console.append((p["type"], text))
            elif m == "Log.entryAdded":
                entry = p["entry"]
                out.console.append((entry["level"], f"{entry.get('text')} {entry.get('url', '')}"))
            elif m == "Runtime.exceptionThrown":
                out.exceptions.append(json.dumps(p["exceptionDetails"])[:500])
        out.images = self.evaluate(
            "Array.from(document.images).map(i => ({src: i.src, complete: i.complete,"
            " naturalWidth: i.naturalWidth}))"
        )
        out.links = self.evaluate("Array.from(document.links).map(a => a.href)")
        out.text = self.evaluate("document.body ? document.body.innerText : ''")
        shot = self.call("Page.captureScreenshot", session=True, format="png")
        out.screenshot = base64.b64decode(shot["data"])
        return out

    def close(self) -> None:
        try:
            self.call("Browser.close", timeout=5.0)
        except (OSError, RuntimeError, TimeoutError):
            pass  # already gone: the wait below reaps it
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._cmd_w)
        os.close(self._resp_r)
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self) -> Browser:  # noqa: PYI034 - not subclassed
        return self

    def __exit__(self, *exc) -> None:
        self.close()
