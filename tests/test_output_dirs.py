"""Output folders: a folder the project did not make is never deleted, a second writer is refused,
and a failed run leaves the old folder as it was."""

import os

import pytest

from smelldiff.cli import main
from smelldiff.output_dirs import MARKER, OutputFolderError, replaced_folder


def test_a_marked_folder_is_replaced_and_a_failed_run_changes_nothing(tmp_path):
    out = tmp_path / "report"
    with replaced_folder(out, "--out", "test") as stage:
        (stage / "a.txt").write_text("first")
    assert (out / "a.txt").read_text() == "first" and (out / MARKER).is_file()
    with replaced_folder(out, "--out", "test") as stage:  # ours: replaced as a whole
        (stage / "b.txt").write_text("second")
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "b.txt"]
    with pytest.raises(RuntimeError, match="boom"):
        with replaced_folder(out, "--out", "test") as stage:
            (stage / "c.txt").write_text("half")
            raise RuntimeError("boom")
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "b.txt"]
    assert not (tmp_path / "report.partial").exists()


def test_a_folder_the_project_did_not_make_is_refused_and_kept(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("years of work")
    with pytest.raises(OutputFolderError, match="was not made by smelldiff"):
        with replaced_folder(mine, "--out", "test"):
            pass
    assert (mine / "thesis.tex").read_text() == "years of work" and not (tmp_path / "mine.partial").exists()
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputFolderError, match="is not a folder"):
        with replaced_folder(tmp_path / "file", "--out", "test"):
            pass


def test_a_second_writer_is_refused(tmp_path):
    out = tmp_path / "report"
    with replaced_folder(out, "--out", "test") as stage:
        (stage / "a.txt").write_text("first")
        with pytest.raises(OutputFolderError, match="is being written by another run"):
            with replaced_folder(out, "--out", "test"):
                pass
    assert (out / "a.txt").read_text() == "first"


def test_demo_out_refuses_a_parent_of_the_working_folder_and_a_foreign_folder(tmp_path, capsys, monkeypatch):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    (tmp_path / "a" / "notes.txt").write_text("keep me")
    monkeypatch.chdir(work)
    assert main(["demo", "--out", ".."]) == 2
    assert "holds the working folder" in capsys.readouterr().err
    assert (tmp_path / "a" / "notes.txt").read_text() == "keep me" and work.is_dir()
    other = tmp_path / "c"
    other.mkdir()
    (other / "data.csv").write_text("1,2")
    assert main(["demo", "--out", str(other)]) == 2
    assert "was not made by smelldiff" in capsys.readouterr().err
    assert sorted(os.listdir(tmp_path / "a")) == ["b", "notes.txt"] and os.listdir(other) == ["data.csv"]


def test_a_suite_writes_only_into_its_own_folder_and_alone(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    from smelldiff.output_dirs import LOCK, claimed_folder

    root = Path(__file__).resolve().parents[1]
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "figure.png").write_bytes(b"not a suite's")
    proc = subprocess.run([sys.executable, "eval.py", "suite=world_maps", "suite.worlds=[reference_room]",
                           f"out_dir={foreign}", f"hydra.run.dir={tmp_path / 'hydra'}"], cwd=root,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "was not made by smelldiff" in proc.stderr
    assert os.listdir(foreign) == ["figure.png"] and (foreign / "figure.png").read_bytes() == b"not a suite's"
    out = tmp_path / "suite"
    with claimed_folder(out, "out_dir", "eval.py"):
        assert (out / LOCK).exists()
        with pytest.raises(OutputFolderError, match="being written by another run"):
            with claimed_folder(out, "out_dir", "eval.py"):
                pass
    assert not (out / LOCK).exists() and (out / MARKER).is_file()
    with claimed_folder(out, "out_dir", "eval.py"):  # the same folder again, once the first run has ended
        pass
