"""Safe output writing (neurogel.outputs): refuse before work, never follow links, never
empty a folder neurogel did not write, rename a finished temporary into place."""

from __future__ import annotations

import json

import pytest

from neurogel.outputs import OutputError, check_output, is_neurogel_store, write_output
from neurogel.parameters import ParameterError


def _store(path, attrs):
    path.mkdir()
    (path / "zarr.json").write_text(json.dumps({"zarr_format": 3, "node_type": "group",
                                                "attributes": attrs}))
    return path


def test_new_file_is_accepted_and_an_existing_one_refused_without_overwrite(tmp_path):
    target = tmp_path / "run.nc"
    assert check_output(target, option="--out") == target
    target.write_text("user data")
    with pytest.raises(OutputError, match="--out .*exists; pass --overwrite"):
        check_output(target, option="--out")
    assert issubclass(OutputError, ParameterError)
    assert target.read_text() == "user data"


def test_missing_folder_is_refused_naming_the_option(tmp_path):
    with pytest.raises(OutputError, match=r"--plot .*nodir.* does not exist"):
        check_output(tmp_path / "nodir" / "run.png", option="--plot")


def test_a_symbolic_link_is_never_followed(tmp_path):
    precious = tmp_path / "precious.nc"
    precious.write_text("keep me")
    link = tmp_path / "link.nc"
    link.symlink_to(precious)
    with pytest.raises(OutputError, match="symbolic link"):
        check_output(link, option="--out")
    write_output(link, lambda tmp: tmp.write_text("new"), option="--out", overwrite=True)
    assert precious.read_text() == "keep me"
    assert not link.is_symlink() and link.read_text() == "new"


def test_a_foreign_folder_is_never_emptied_even_with_overwrite(tmp_path):
    folder = tmp_path / "mydata.zarr"
    (folder / "sub").mkdir(parents=True)
    (folder / "sub" / "results.csv").write_text("1,2,3")
    with pytest.raises(OutputError, match="did not write"):
        check_output(folder, option="--out", overwrite=True)
    assert (folder / "sub" / "results.csv").read_text() == "1,2,3"
    foreign = _store(tmp_path / "other.zarr", {"creator": "someone else"})
    assert not is_neurogel_store(foreign)
    with pytest.raises(OutputError, match="did not write"):
        check_output(foreign, option="--out", overwrite=True)


def test_a_neurogel_store_is_replaced_with_overwrite_only(tmp_path):
    store = _store(tmp_path / "old.zarr", {"neurogel_version": "0"})
    assert is_neurogel_store(store)
    with pytest.raises(OutputError, match="exists"):
        check_output(store, option="--out")

    def write(tmp):
        tmp.mkdir()
        (tmp / "zarr.json").write_text("{}")

    write_output(store, write, option="--out", overwrite=True)
    assert (store / "zarr.json").read_text() == "{}"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.zarr"]


def test_a_failed_writer_leaves_the_target_and_no_temporary(tmp_path):
    target = tmp_path / "run.nc"
    target.write_text("before")

    def broken(tmp):
        tmp.write_text("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        write_output(target, broken, option="--out", overwrite=True)
    assert target.read_text() == "before"
    assert [p.name for p in tmp_path.iterdir()] == ["run.nc"]


def test_the_temporary_keeps_the_suffix_for_writers_that_choose_a_format_by_it(tmp_path):
    seen = []
    write_output(tmp_path / "fig.pdf", lambda tmp: (seen.append(tmp.suffix), tmp.touch()),
                 option="--plot")
    assert seen == [".pdf"] and (tmp_path / "fig.pdf").exists()


def test_a_folder_of_other_files_is_not_filled_unless_asked(tmp_path):
    from neurogel.outputs import check_output_folder

    assert check_output_folder(tmp_path / "new", option="--out", marker="manifest.json")
    assert check_output_folder(tmp_path, option="--out", marker="manifest.json")   # empty
    (tmp_path / "thesis.tex").write_text("mine")
    with pytest.raises(OutputError, match="did not write"):
        check_output_folder(tmp_path, option="--out", marker="manifest.json")
    assert check_output_folder(tmp_path, option="--out", marker="manifest.json",
                               overwrite=True)
    (tmp_path / "manifest.json").write_text("{}")
    assert check_output_folder(tmp_path, option="--out", marker="manifest.json")
    with pytest.raises(OutputError, match="not a folder"):
        check_output_folder(tmp_path / "thesis.tex", option="--out", marker="manifest.json")
