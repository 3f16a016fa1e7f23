"""The meshcat server: a child process serving the scene on 127.0.0.1 only.

Meshcat's own server would also listen on every other interface; this one is
meshcat's ZMQ/websocket bridge with its web server bound to the loopback
interface.  The parent starts it with ``python -m pkm_dhj.viewer --serve``,
reads the two URLs it prints, and stops it by closing its standard input (the
child also stops by itself when the parent goes away).
"""

from __future__ import annotations

import contextlib
import os
import queue
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

LOCALHOST = "127.0.0.1"
SERVER_START_TIMEOUT = 30.0  # [s]


class Server:
    """A meshcat server in a child process, listening on 127.0.0.1 only.

    Attributes:
        proc: the child process.
        zmq_url: where the Python side sends commands (``tcp://127.0.0.1:PORT``).
        web_url: the page to open (``http://127.0.0.1:PORT/static/``).
    """

    def __init__(self, port: int | None = None):
        cmd = [sys.executable, "-u", "-m", "pkm_dhj.viewer", "--serve"]
        if port is not None:
            check_port(int(port))
            cmd += ["--port", str(int(port))]
        env = dict(os.environ)
        src = str(Path(__file__).resolve().parents[2])  # the directory holding the pkm_dhj package
        env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        self._stderr = _TempLog()
        self.proc = subprocess.Popen(
            cmd,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self._stderr.file,
            env=env,
            start_new_session=True,
        )
        try:
            self.zmq_url, self.web_url = self._read_urls(port)
        except BaseException:  # Ctrl-C during the start too: no server is left behind
            self.stop()
            raise

    def _read_urls(self, port: int | None) -> tuple[str, str]:
        lines: queue.Queue = queue.Queue()
        threading.Thread(target=_forward_lines, args=(self.proc.stdout, lines), daemon=True).start()
        urls: dict[str, str] = {}
        deadline = time.monotonic() + SERVER_START_TIMEOUT
        while len(urls) < 2:
            left = deadline - time.monotonic()
            if left <= 0:
                break
            try:
                line = lines.get(timeout=min(left, 0.5))
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            if line is None:  # end of output: the server exited
                break
            key, _, value = line.partition("=")
            if key in ("zmq_url", "web_url"):
                urls[key] = value
        if len(urls) < 2:
            if self.proc.poll() is None:
                self.proc.kill()
            self.proc.wait()
            from ..errors import ViewerError

            where = f" on port {port} (option --port)" if port is not None else ""
            told = [line.strip() for line in self._stderr.text().splitlines() if line.strip()]
            said = told[-1][-500:] if told else "no message"  # the child's last line says why
            raise ViewerError(f"the meshcat server did not start{where} (exit code {self.proc.returncode}): {said}")
        return urls["zmq_url"], urls["web_url"]

    @property
    def running(self) -> bool:
        return self.proc.poll() is None

    def stop(self) -> None:
        """Stop the child (end of input, then SIGTERM, then SIGKILL) and close its pipes; idempotent."""
        proc = self.proc
        if proc.poll() is None:
            if proc.stdin is not None:
                with contextlib.suppress(OSError):
                    proc.stdin.close()  # the server's watchdog exits on end of input
            try:
                proc.wait(timeout=3)
            except subprocess.TimeoutExpired:
                proc.terminate()
                try:
                    proc.wait(timeout=3)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
        for stream in (proc.stdin, proc.stdout):
            if stream is not None:
                with contextlib.suppress(OSError, ValueError):
                    stream.close()
        self._stderr.close()


def check_port(port: int) -> None:
    """Refuse a web port that is already taken on 127.0.0.1 (ViewerError naming --port), before any child starts."""
    import errno
    import socket

    from ..errors import ViewerError

    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the web server binds it
        try:
            probe.bind((LOCALHOST, port))
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                raise ViewerError(
                    f"port {port} (option --port) is already in use on {LOCALHOST}: choose another port, or leave "
                    "out --port to take a free one"
                ) from None
            raise ViewerError(f"cannot listen on port {port} (option --port): {exc.strerror}") from None


class _TempLog:
    """The server's standard error, kept in a temporary file for error messages."""

    def __init__(self):
        self.file = tempfile.TemporaryFile()

    def text(self) -> str:
        with contextlib.suppress(OSError, ValueError):
            self.file.seek(0)
            return self.file.read().decode("utf-8", "replace")
        return ""

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.file.close()


def _forward_lines(stream, lines: queue.Queue) -> None:
    """Pass the server's output lines to ``lines`` (None at the end), so that its pipe never fills."""
    with contextlib.suppress(OSError, ValueError):
        for raw in stream:
            lines.put(raw.decode("utf-8", "replace").strip())
    lines.put(None)


def serve(argv=None) -> None:
    """The child process: meshcat's ZMQ/websocket bridge with its web server on 127.0.0.1 only."""
    import argparse
    import warnings

    with warnings.catch_warnings():  # meshcat 0.3.2 imports the deprecated zmq.eventloop.ioloop
        warnings.simplefilter("ignore", DeprecationWarning)
        from meshcat.servers.zmqserver import ZMQWebSocketBridge

    parser = argparse.ArgumentParser(prog="python -m pkm_dhj.viewer --serve")
    parser.add_argument("--serve", action="store_true")
    parser.add_argument("--port", type=int, default=None)
    args = parser.parse_args(argv)

    class LoopbackBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen = app.listen

            def listen_on_loopback(port, address=None, **kwargs):
                return listen(port, address=LOCALHOST, **kwargs)

            app.listen = listen_on_loopback
            return app

    def watchdog():  # stop when the parent goes away (end of standard input)
        with contextlib.suppress(Exception):
            while sys.stdin.buffer.read(1024):
                pass
        os._exit(0)

    try:
        bridge = LoopbackBridge(host=LOCALHOST, port=args.port)
    except OSError as exc:  # one line for the parent's message, not a traceback
        print(f"cannot listen on {LOCALHOST} port {args.port}: {exc.strerror or exc}", file=sys.stderr, flush=True)
        raise SystemExit(3) from None
    threading.Thread(target=watchdog, daemon=True).start()
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    with contextlib.suppress(KeyboardInterrupt):
        bridge.run()
