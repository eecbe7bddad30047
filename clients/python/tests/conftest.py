"""Live servers for the client's tests: `imitate serve` on a port of 127.0.0.1 that the OS
picks, each with a fresh database in a temporary directory, one with a write token and one
without (the embedded default a newcomer starts), shared by the whole session and stopped
(SIGTERM, then SIGKILL) when it ends. The binary is $IMITATE_BIN (default target/debug/imitate).
"""

from __future__ import annotations

import os
import re
import secrets
import signal
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
START_TIMEOUT = 20.0


def strip_ansi(text: str) -> str:
    return re.sub(r"\x1b\[[0-9;]*m", "", text)


def _binary() -> Path:
    binary = Path(os.environ.get("IMITATE_BIN", "target/debug/imitate"))
    if not binary.is_absolute():
        binary = REPO / binary
    if not os.access(binary, os.X_OK):
        pytest.fail(f"no executable at {binary}: build it (cargo build) or set IMITATE_BIN")
    return binary


def _serve(tmp: Path, token: str | None):
    """Starts a server; yields (url, token); stops it."""
    args = [str(_binary()), "serve", "--bind", "127.0.0.1:0", "--db", str(tmp / "imitate.db")]
    args += ["--workers", "2", "--grace-secs", "2"]
    if token is not None:
        token_file = tmp / "token"
        token_file.write_text(token + "\n")
        token_file.chmod(0o600)
        args += ["--token-file", str(token_file)]
    log_path = tmp / "server.log"
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=log)
    try:
        # `INFO imitate::cli::serve: listening addr=127.0.0.1:PORT db=… auth=true`
        deadline = time.monotonic() + START_TIMEOUT
        url = None
        while url is None:
            for line in strip_ansi(log_path.read_text(errors="replace")).splitlines():
                found = re.search(r"addr=(127\.0\.0\.1:\d+)", line)
                if "listening" in line and found:
                    url = f"http://{found.group(1)}"
            if url is None:
                if proc.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"the server did not start:\n{log_path.read_text(errors='replace')}")
                time.sleep(0.05)
        yield url, token
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=5)


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    """(url, token) of a fresh server with a write token."""
    yield from _serve(tmp_path_factory.mktemp("imitate"), secrets.token_hex(16))


@pytest.fixture(scope="session")
def tokenless_server(tmp_path_factory):
    """(url, None) of a fresh server started without --token-file: writes need no token."""
    yield from _serve(tmp_path_factory.mktemp("imitate-tokenless"), None)


@pytest.fixture(autouse=True)
def no_client_environment(monkeypatch):
    """The caller's IMITATE_URL and IMITATE_TOKEN must not leak into a test."""
    monkeypatch.delenv("IMITATE_URL", raising=False)
    monkeypatch.delenv("IMITATE_TOKEN", raising=False)
