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


def test_missing_panel_gives_an_install_hint(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_panel(name, *args, **kwargs):
        if name == "panel":
            raise ImportError("No module named 'panel'")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_panel)
    res = runner.invoke(app, ["explore", "--port", "0"])
    assert res.exit_code == 2 and "neurogel[explorer]" in res.output
