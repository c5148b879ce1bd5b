"""``neurogel explore``: options and the address it serves."""

from __future__ import annotations

import socket

from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.explorer.server import address, free_port

runner = CliRunner()


def test_help_lists_port_and_host():
    res = runner.invoke(app, ["explore", "--help"])
    assert res.exit_code == 0
    assert "--port" in res.output and "--host" in res.output and "127.0.0.1" in res.output


def test_invalid_port_is_refused_before_serving():
    res = runner.invoke(app, ["explore", "--port", "70000"])
    assert res.exit_code == 2 and "--port" in res.output and "65535" in res.output


def test_free_port_is_bindable_on_localhost():
    port = free_port()
    with socket.socket() as s:
        s.bind(("127.0.0.1", port))
    assert address("127.0.0.1", port) == f"http://127.0.0.1:{port}/"
