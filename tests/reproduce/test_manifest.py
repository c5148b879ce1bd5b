"""The manifest's input keys: what invalidates a figure and what does not."""

from __future__ import annotations

import json

from neurogel.reproduce import manifest as mf


def _package(tmp_path):
    root = tmp_path / "pkg"
    (root / "cli").mkdir(parents=True)
    (root / "solver.py").write_text("X = 1\n")
    (root / "cli" / "command.py").write_text("Y = 1\n")
    (root / "reproduce").mkdir()
    (root / "reproduce" / "report.py").write_text("Z = 1\n")
    return root


def test_digest_follows_computing_code_only(tmp_path):
    root = _package(tmp_path)
    first = mf.source_digest(root)
    assert mf.source_digest(root) == first
    (root / "cli" / "command.py").write_text("Y = 2\n")
    (root / "reproduce" / "report.py").write_text("Z = 2\n")
    assert mf.source_digest(root) == first, "presentation code must not invalidate figures"
    (root / "solver.py").write_text("X = 2\n")
    assert mf.source_digest(root) != first


def test_key_changes_with_each_input():
    base = mf.figure_key("fig3", "caption", False, "d")
    assert base == mf.figure_key("fig3", "caption", False, "d")
    others = {mf.figure_key("fig4", "caption", False, "d"),
              mf.figure_key("fig3", "other caption", False, "d"),
              mf.figure_key("fig3", "caption", True, "d"),
              mf.figure_key("fig3", "caption", False, "e")}
    assert base not in others and len(others) == 4


def test_fresh_needs_key_and_every_file(tmp_path):
    (tmp_path / "f.png").write_bytes(b"x")
    entry = {"key": "k", "files": ["f.png", "f.pdf"]}
    assert not mf.is_fresh(entry, "k", tmp_path)  # pdf missing
    (tmp_path / "f.pdf").write_bytes(b"x")
    assert mf.is_fresh(entry, "k", tmp_path)
    assert not mf.is_fresh(entry, "other", tmp_path)
    assert not mf.is_fresh({"key": "k", "files": []}, "k", tmp_path)


def test_load_tolerates_missing_and_broken_manifests(tmp_path):
    assert mf.load(tmp_path) == {"figures": {}}
    (tmp_path / mf.MANIFEST_NAME).write_text("{not json")
    assert mf.load(tmp_path) == {"figures": {}}
    (tmp_path / mf.MANIFEST_NAME).write_text(json.dumps({"figures": []}))
    assert mf.load(tmp_path) == {"figures": {}}
    data = {"figures": {"fig3": {"key": "k"}}, "quick": True}
    mf.dump(data, tmp_path)
    assert mf.load(tmp_path) == data
