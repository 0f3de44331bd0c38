"""Output folders: checks, locks, sealed documents and result sets (model/workbench/outputs.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest

from model.workbench.cli import output_claim, output_file
from model.workbench.outputs import (LOCK_NAME, Claim, FolderLock, check_output_folder, seal,
                                     unseal, verify_file_set, write_file_set)


def test_output_folder_that_is_a_file_or_under_a_file_is_refused(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(ValueError, match="is a file, not a folder"):
        check_output_folder(f)
    with pytest.raises(ValueError, match="lies under .* which is a file"):
        check_output_folder(f / "sub" / "dir")
    assert check_output_folder(tmp_path / "new" / "dir").is_dir()


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_unwritable_output_folder_is_refused(tmp_path):
    d = tmp_path / "ro"
    d.mkdir(mode=0o500)
    with pytest.raises(ValueError, match="not writable"):
        check_output_folder(d)


@pytest.mark.slow
def test_second_lock_on_a_folder_is_refused_and_released_on_exit(tmp_path):
    with FolderLock(tmp_path):
        # another process cannot take it
        code = textwrap.dedent(f"""
            from model.workbench.outputs import FolderLock
            try:
                with FolderLock({str(tmp_path)!r}):
                    print("got it")
            except ValueError as exc:
                print(exc)
        """)
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True).stdout
        assert "in use by another run" in out and f"pid {os.getpid()}" in out
    with FolderLock(tmp_path):  # released: can be taken again
        pass


def test_a_result_of_other_settings_is_refused_without_overwrite(tmp_path):
    mine, other = Claim("r.json", ("cmd", "--a", "1")), Claim("r.json", ("cmd", "--a", "2"))
    with FolderLock(tmp_path, claim=other):  # an empty folder: any settings
        pass
    with FolderLock(tmp_path, claim=mine):  # no result of that kind yet: claimed anew
        (tmp_path / "r.json").write_text("{}")
    with FolderLock(tmp_path, claim=mine):  # the same settings replace their own result
        pass
    with FolderLock(tmp_path):  # a lock without a claim keeps the record
        pass
    with pytest.raises(ValueError) as info:
        with FolderLock(tmp_path, "--out", Claim("r.json", other.settings, flag="--overwrite")):
            pass
    line = str(info.value)
    assert line == (f"--out {tmp_path} holds a result of other settings (r.json, made by: cmd "
                    "--a 1); give --overwrite to replace it, or choose another --out")
    with FolderLock(tmp_path, claim=Claim("s.json", other.settings)):  # another kind: free
        (tmp_path / "s.json").write_text("{}")
    with FolderLock(tmp_path, claim=Claim("r.json", other.settings, overwrite=True)) as lock:
        lock.keep_previous()  # wrote nothing: the folder still holds the first result
    with FolderLock(tmp_path, claim=mine):
        pass
    with pytest.raises(KeyboardInterrupt):  # stopped part-way: its claim stays, to resume
        with FolderLock(tmp_path, claim=Claim("r.json", other.settings, overwrite=True)):
            raise KeyboardInterrupt
    with FolderLock(tmp_path, claim=other):
        pass
    with FolderLock(tmp_path, claim=Claim("r.json", mine.settings, overwrite=True)):
        pass
    with FolderLock(tmp_path, claim=Claim("r.json", other.settings, overwrite=True)):
        pass
    with pytest.raises(ValueError, match="made by: cmd --a 2"):
        with FolderLock(tmp_path, claim=mine):
            pass
    (tmp_path / LOCK_NAME).write_bytes(b"\xff\x00 12")  # damaged or older: no record
    with pytest.raises(ValueError, match="made without a record of its settings"):
        with FolderLock(tmp_path, claim=mine):
            pass
    glob = Claim("k.json", ("a",), present=("seed_*/r.json",))
    (tmp_path / "seed_0").mkdir()
    (tmp_path / "seed_0" / "r.json").write_text("{}")
    with pytest.raises(ValueError, match="k.json, made without a record"):
        with FolderLock(tmp_path, claim=glob):
            pass


def test_the_settings_of_a_claim_leave_out_where_and_how_it_runs():
    words = ["--cycles", "3", "--out=x", "--workers", "2", "--quiet", "--resume", "--no-pdf",
             "--scheduler", "tcp://h:1", "--scheduler-timeout", "3", "--overwrite", "--seed", "1"]
    claim = output_claim("tuning.abc", words, "abc_manifest.json", True)
    assert claim.settings == ("tuning.abc", "--cycles", "3", "--seed", "1")
    assert claim.overwrite and claim.flag == "--overwrite" and claim.kind == "abc_manifest.json"
    assert output_file("fronts.png").as_posix() == "reports/fronts.png"
    assert output_file("a/fronts.png").as_posix() == "a/fronts.png"
    assert output_file("/tmp/fronts.png").as_posix() == "/tmp/fronts.png"


@pytest.mark.slow
def test_lock_of_a_killed_process_does_not_block(tmp_path):
    code = textwrap.dedent(f"""
        import os, signal
        from model.workbench.outputs import FolderLock
        lock = FolderLock({str(tmp_path)!r}).__enter__()
        os.kill(os.getpid(), signal.SIGKILL)
    """)
    subprocess.run([sys.executable, "-c", code], capture_output=True)
    with FolderLock(tmp_path):
        pass


def test_seal_detects_any_edit():
    doc = seal({"population": [[1.0, 2.0]], "cycle": 3, "rng": {"state": 12}})
    assert unseal(json.loads(json.dumps(doc)), "ck.json")["cycle"] == 3
    for key, value in (("cycle", 4), ("population", [[1e9, 2.0]]), ("rng", {"state": 13})):
        edited = dict(doc, **{key: value})
        with pytest.raises(ValueError, match="ck.json: content does not match its digest"):
            unseal(edited, "ck.json")
    with pytest.raises(ValueError, match="no content digest"):
        unseal({"cycle": 3}, "ck.json")
    with pytest.raises(ValueError, match="expected a JSON object, got list"):
        unseal([1, 2], "ck.json")


def test_result_set_mixture_is_detected(tmp_path):
    write_file_set(tmp_path, {"a.json": b"{}\n", "b.csv": b"x\n1\n"}, "manifest.json",
                   info={"seed": 0})
    assert verify_file_set(tmp_path, "manifest.json")["seed"] == 0
    # a later run killed after rewriting only b.csv
    (tmp_path / "b.csv").write_bytes(b"x\n2\n")
    with pytest.raises(ValueError, match="b.csv does not belong to the result set"):
        verify_file_set(tmp_path, "manifest.json")
    (tmp_path / "b.csv").unlink()
    with pytest.raises(ValueError, match="b.csv of the result set is missing"):
        verify_file_set(tmp_path, "manifest.json")
    with pytest.raises(ValueError, match="holds no complete result set"):
        verify_file_set(tmp_path / "nothing", "manifest.json")


def test_result_files_are_ordinary_readable_files(tmp_path):
    from model.workbench.files import atomic_write_bytes, _umask
    path = atomic_write_bytes(tmp_path / "a.json", b"{}")
    assert path.stat().st_mode & 0o777 == 0o666 & ~_umask()  # not mkstemp's 0600
