"""A wrong ``--scheduler`` is bad input: exit 2 within 15 s, the address and the reason, no
traceback (nothing listening, something that answers but is no Dask scheduler, a silent
listener, not an address)."""

from __future__ import annotations

import http.server
import socket
import subprocess
import sys
import threading
import time

import pytest

from twin.cli import main

STUDY = "studies/tolerance.toml"


class _Silent(http.server.BaseHTTPRequestHandler):
    def log_message(self, *args) -> None:  # the test's output stays clean
        pass


@pytest.fixture
def http_port():
    """An HTTP server on a free local port: it answers, but not as a Dask scheduler."""
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Silent)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server.server_address[1]
    server.shutdown()
    server.server_close()


@pytest.fixture
def silent_port():
    """A socket that accepts connections and never says a word."""
    with socket.socket() as listener:
        listener.bind(("127.0.0.1", 0))
        listener.listen(8)
        yield listener.getsockname()[1]


def _run(root, tmp_path, address, capsys) -> tuple[int, str, float]:
    t0 = time.monotonic()
    code = main(["study", str(root / STUDY), "--out", str(tmp_path / "out"), "--scheduler",
                 address, "--no-progress"])
    return code, capsys.readouterr().err, time.monotonic() - t0


@pytest.mark.parametrize("kind", ["refused", "http", "silent", "not a url", "bad port"])
def test_a_wrong_scheduler_exits_2_naming_the_address_and_why(root, tmp_path, capsys, kind,
                                                              request):
    address = {
        "refused": "tcp://127.0.0.1:1",
        "not a url": "not a url",
        "bad port": "tcp://127.0.0.1:port",
    }.get(kind)
    if kind == "http":
        address = f"tcp://127.0.0.1:{request.getfixturevalue('http_port')}"
    elif kind == "silent":
        address = f"tcp://127.0.0.1:{request.getfixturevalue('silent_port')}"
    code, err, seconds = _run(root, tmp_path, address, capsys)
    assert code == 2, err
    assert seconds < 15, seconds
    assert err.startswith("twin: bad input: --scheduler: ") and repr(address) in err, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    reason = {"refused": "refused", "http": "Dask scheduler's reply",
              "silent": "Dask scheduler's reply", "not a url": "not an address",
              "bad port": "not an address"}[kind]
    assert reason in err, err
    assert not (tmp_path / "out").exists(), "nothing is computed or stored before connecting"


def test_the_command_line_exits_2_within_15_s_without_a_traceback(root, tmp_path):
    """`twin study ... --scheduler tcp://127.0.0.1:1` as a user runs it, start-up included."""
    t0 = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "twin.cli", "study", STUDY, "--out",
                           str(tmp_path / "out"), "--scheduler", "tcp://127.0.0.1:1"],
                          cwd=root, capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 2, done.stderr
    assert time.monotonic() - t0 < 15
    assert "Traceback" not in done.stderr and "tcp://127.0.0.1:1" in done.stderr
