"""A headless Chromium showing a meshcat server's page, for offscreen images (the machinery of snapshots).

`Browser(size)` starts a meshcat zmq server (its own process, on a free port picked at run time)
and a headless Chromium (software WebGL) pointed at it, and waits until the page connects.
`browser.vis` is the `meshcat.Visualizer` to draw with; `browser.capture()` returns the PNG the page
renders, exactly `size` pixels. Every wait is bounded and every failure is a `ViewerError` that says
what to do; `close()` (or leaving the `with` block, or garbage collection, or interpreter exit)
kills both processes and removes the browser's temporary profile. One `Browser` serves many
snapshots: the first image of a Panda takes ≈ 15 s with software WebGL, later ones far less.
"""

from __future__ import annotations

import ctypes
import io
import os
import re
import selectors
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import weakref
from collections import deque

import meshcat
import meshcat.visualizer
import umsgpack
import zmq
from meshcat.commands import CaptureImage
from PIL import Image

from cell.errors import SceneError, ViewerError

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
"""Executables tried, in order, when no `executable` is given (after $CELL_CHROMIUM)."""

CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--use-angle=swiftshader",
                  "--enable-unsafe-swiftshader", "--disable-background-networking",
                  "--disable-component-update", "--no-first-run", "--force-device-scale-factor=1",
                  "--hide-scrollbars", "--mute-audio", "--disable-breakpad", "--disable-crash-reporter")
"""Headless Chromium with software WebGL (SwiftShader): no GPU, no display, no network chatter."""

INSTALL_HINT = "install it with `apt-get install chromium` (Debian/Ubuntu) or set $CELL_CHROMIUM to a Chromium binary"

POLL = 0.05
"""s, the slice in which every wait checks that the server and the browser are still alive."""

SERVER_START_TIMEOUT = 30.0
"""s, bound on the meshcat server printing its URLs (a Python start-up: ~1 s, more on a loaded machine)."""

SERVER_PORT_TRIES = 5
"""zmq ports tried before giving up (a free port can be taken between picking and binding it)."""

APP_WINDOW_MARGIN = (0, 56)
"""px, window size minus page size of Chromium's headless app window (Chromium 156): the first guess;
a different page size is measured and the browser restarted once with the right window."""

_window_margin: dict[str, tuple[int, int]] = {}
"""Per executable: the margin measured in this process."""


def find_chromium(executable: str | os.PathLike | None = None) -> str:
    """Path of the Chromium to run: `executable`, else $CELL_CHROMIUM, else the first of `CHROMIUM_NAMES`
    on $PATH; `ViewerError` saying how to install it when there is none."""
    wanted = executable if executable is not None else os.environ.get("CELL_CHROMIUM")
    if wanted is not None:
        found = shutil.which(str(wanted))
        if found is None:
            raise ViewerError(f"Chromium executable {str(wanted)!r} not found or not executable; "
                              f"{INSTALL_HINT}")
        return found
    for name in CHROMIUM_NAMES:
        found = shutil.which(name)
        if found is not None:
            return found
    raise ViewerError(f"no Chromium found on $PATH (tried {', '.join(CHROMIUM_NAMES)}) for the "
                      f"offscreen snapshot; {INSTALL_HINT}")


class _Window(meshcat.visualizer.ViewerWindow):
    """meshcat's zmq client with every reply awaited at most `timeout` s (meshcat's own blocks forever)."""

    def __init__(self, zmq_url: str, web_url: str, timeout: float, alive):
        self.server_proc, self.zmq_url, self.web_url = None, zmq_url, web_url
        self.timeout, self._alive = timeout, alive
        self.connect_zmq()

    def connect_zmq(self):
        self.zmq_socket = self.context.socket(zmq.REQ)
        self.zmq_socket.setsockopt(zmq.LINGER, 0)
        self.zmq_socket.connect(self.zmq_url)

    def request(self, frames: list[bytes], what: str, timeout: float | None = None,
                late: str | None = None) -> bytes:
        """Send `frames`, return the reply; `ViewerError` if a process died, or after `timeout` s
        (with the message `late`, if given)."""
        timeout = self.timeout if timeout is None else timeout
        self.zmq_socket.send_multipart(frames)
        deadline = time.monotonic() + timeout
        while not self.zmq_socket.poll(int(POLL * 1000)):
            self._alive(what)
            if time.monotonic() > deadline:
                self.zmq_socket.close()  # a REQ socket left waiting cannot send again
                self.connect_zmq()
                raise ViewerError(late or f"the meshcat server did not answer {what} within {timeout:g} s")
        return self.zmq_socket.recv()

    def send(self, command):
        data = command.lower()
        self.request([data["type"].encode(), data["path"].encode(), umsgpack.packb(data)],
                     f"the command {data['type']} {data['path']}")

    def wait(self, timeout: float | None = None, late: str | None = None):
        return self.request([b"wait"], "the browser to connect", timeout, late).decode()

    def get_image(self, timeout: float | None = None) -> bytes:
        data = CaptureImage().lower()
        return self.request([data["type"].encode(), b"", umsgpack.packb(data)], "an image capture",
                            timeout)

    def close(self):
        self.zmq_socket.close()


class Browser:
    """A meshcat server and a headless Chromium showing it, `size` = (width, height) px.

    executable : Chromium to run (default: $CELL_CHROMIUM, then `CHROMIUM_NAMES` on $PATH)
    port : preferred zmq port of the server; if it is taken another free one is used
    timeout : s, bound on the page connecting and on each command and capture (the server's start
              is bounded by `SERVER_START_TIMEOUT`)
    """

    def __init__(self, size=(480, 360), *, executable=None, port: int | None = None,
                 timeout: float = 60.0):
        self.size = _check_size(size)
        if not (isinstance(timeout, (int, float)) and timeout > 0):
            raise SceneError(f"timeout must be a positive number of seconds, got {timeout!r}")
        self.timeout = float(timeout)
        self.executable = find_chromium(executable)
        self._procs: dict[str, subprocess.Popen] = {}
        self._logs: dict[str, deque] = {}
        self._profile = tempfile.mkdtemp(prefix="cell-chromium-")
        self._finalizer = weakref.finalize(self, _cleanup, self._procs, self._profile)
        try:
            self._start(port)
        except BaseException:
            self.close()
            raise

    # --- lifecycle -------------------------------------------------------------------------------
    def _start(self, port):
        margin = _window_margin.get(self.executable, APP_WINDOW_MARGIN)
        for _ in range(2):  # the app window's frame may take some pixels: measure, restart once
            self.vis = meshcat.Visualizer(window=_Window(*self._start_server(port), self.timeout,
                                                         self._check_alive))
            self._start_browser(margin)
            page = self._page_size()
            if page == self.size:
                _window_margin[self.executable] = margin
                return
            margin = (margin[0] + self.size[0] - page[0], margin[1] + self.size[1] - page[1])
            self._stop()
        raise ViewerError(f"{self.executable} renders {page[0]}x{page[1]} px instead of the "
                          f"{self.size[0]}x{self.size[1]} asked; ask for a larger size")

    def _start_server(self, port) -> tuple[str, str]:
        """Start meshcat's server on `port` if free, else on another free port → (zmq_url, web_url)."""
        tried = []
        for _ in range(SERVER_PORT_TRIES):
            free = port is not None and port not in tried and _is_free(port)
            tried.append(port if free else _free_port())
            proc = _spawn([sys.executable, "-u", "-m", "meshcat.servers.zmqserver", "--zmq-url",
                           f"tcp://127.0.0.1:{tried[-1]}"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
            self._procs["server"] = proc
            urls, output = _server_urls(proc, SERVER_START_TIMEOUT)
            if urls is not None:
                self._drain("server", proc)
                return urls
            _kill(proc)
            if "Address already in use" not in output:
                raise ViewerError(f"the meshcat server did not start within {SERVER_START_TIMEOUT:g} s: "
                                  f"{output[-800:].strip() or 'no output'}")
        raise ViewerError(f"the meshcat server could not bind any of the ports {tried}")

    def _start_browser(self, margin):
        width, height = self.size[0] + margin[0], self.size[1] + margin[1]
        proc = _spawn([self.executable, *CHROMIUM_FLAGS, f"--user-data-dir={self._profile}",
                       f"--window-size={width},{height}", f"--app={self.vis.url()}"],
                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                      env=dict(os.environ, XDG_CONFIG_HOME=self._profile, XDG_CACHE_HOME=self._profile))
        self._procs["browser"] = proc
        self._drain("browser", proc)
        self.vis.window.wait(self.timeout, f"{self.executable} did not connect to the meshcat page "
                                           f"{self.vis.url()} within {self.timeout:g} s (raise `timeout` "
                                           f"on a slow machine)")

    def _page_size(self) -> tuple[int, int]:
        with Image.open(io.BytesIO(self.vis.window.get_image(self.timeout))) as image:
            return image.size

    def _drain(self, name: str, proc: subprocess.Popen):
        """Keep the last lines a process writes (for error messages) without letting its pipe fill."""
        log = self._logs.setdefault(name, deque(maxlen=20))
        stream = proc.stderr if proc.stderr is not None else proc.stdout

        def pump():
            try:
                for line in iter(stream.readline, b""):
                    log.append(line.decode(errors="replace"))
            except (ValueError, OSError):  # the pipe was closed when the process was stopped
                pass
        threading.Thread(target=pump, daemon=True).start()

    def _check_alive(self, what: str):
        for name, proc in self._procs.items():
            if proc.poll() is not None:
                tail = "".join(self._logs.get(name, ()))[-800:].strip()
                raise ViewerError(f"the {name} process ({proc.args[0]}) exited with code {proc.returncode} "
                                  f"while waiting for {what}" + (f":\n{tail}" if tail else ""))

    def _stop(self):
        if getattr(self, "vis", None) is not None:
            self.vis.window.close()
        for proc in self._procs.values():
            _kill(proc)
        self._procs.clear()

    def close(self):
        """Stop the browser and the server and remove the temporary profile (idempotent)."""
        self._stop()
        self._finalizer()

    @property
    def closed(self) -> bool:
        return not self._finalizer.alive

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc):
        self.close()

    # --- use ----------------------------------------------------------------------------------------
    def capture(self) -> bytes:
        """PNG bytes of what the page shows now, `size` px (waits at most `timeout` s)."""
        if self.closed:
            raise ViewerError("this Browser is closed; make a new one")
        return self.vis.window.get_image(self.timeout)

    @property
    def pids(self) -> dict[str, int]:
        """Process ids of the running server and browser."""
        return {name: proc.pid for name, proc in self._procs.items()}

    def __repr__(self):
        state = "closed" if self.closed else self.vis.url()
        return f"Browser({self.size[0]}x{self.size[1]}, {state})"


def _die_with_parent():
    """Runs in the child before exec: Linux sends it SIGKILL when the Python that started it dies,
    even by SIGKILL (no finaliser runs then), so no server or browser outlives its owner."""
    _PRCTL(_PR_SET_PDEATHSIG, signal.SIGKILL)


try:  # resolved before any fork: the child only makes the call
    _PRCTL, _PR_SET_PDEATHSIG = ctypes.CDLL(None, use_errno=True).prctl, 1
except (OSError, AttributeError):  # not Linux: the finaliser and atexit still clean up
    _PRCTL = None


def _spawn(args: list, **kwargs) -> subprocess.Popen:
    """Start a process in its own session (Ctrl-C goes to us, who clean up), tied to our life."""
    return subprocess.Popen(args, stdin=subprocess.DEVNULL, start_new_session=True,
                            preexec_fn=_die_with_parent if _PRCTL is not None else None, **kwargs)


def _check_size(size) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in size)
        ok = (width, height) == tuple(size) and width >= 16 and height >= 16
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise SceneError(f"size must be (width, height) in whole pixels, each >= 16, got {size!r}")
    return width, height


def _is_free(port: int) -> bool:
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _server_urls(proc: subprocess.Popen, timeout: float) -> tuple[tuple[str, str] | None, str]:
    """The (zmq_url, web_url) meshcat's server prints when it is ready, or None if it exits or stays
    silent for `timeout` s; with everything it printed."""
    output, deadline = b"", time.monotonic() + timeout
    with selectors.DefaultSelector() as sel:
        sel.register(proc.stdout, selectors.EVENT_READ)
        while time.monotonic() < deadline:
            text = output.decode(errors="replace")
            found = [re.search(rf"^{key}=(\S+)$", text, re.M) for key in ("zmq_url", "web_url")]
            if all(found):
                return (found[0].group(1), found[1].group(1)), text
            if sel.select(POLL):
                chunk = os.read(proc.stdout.fileno(), 4096)
                if not chunk:  # the server exited
                    break
                output += chunk
    return None, output.decode(errors="replace")


def _kill(proc: subprocess.Popen):
    """Kill a process we started, with its children (its own session), and reap it."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            proc.kill()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        pass
    for stream in (proc.stdout, proc.stderr):
        if stream is not None:
            stream.close()


def _cleanup(procs: dict, profile: str):
    for proc in procs.values():
        _kill(proc)
    procs.clear()
    shutil.rmtree(profile, ignore_errors=True)


