"""model.workbench.files: jsonable and json_bytes against the plain reference conversion and json.dumps."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from model.workbench.files import json_bytes, jsonable


def reference_jsonable(obj):
    """The conversion element by element (the definition jsonable's fast paths must equal)."""
    if isinstance(obj, dict):
        return {str(k): reference_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [reference_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return reference_jsonable(obj.tolist())
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        if math.isfinite(v):
            return v
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(obj, Path):
        return str(obj)
    return obj


def _random_value(rng, depth=0):
    kind = rng.integers(0, 14 if depth < 4 else 8)
    if kind == 0:
        return float(rng.choice([0.0, -0.0, 1e308, -5e-324, math.inf, -math.inf, math.nan,
                                 rng.normal() * 10.0 ** rng.integers(-300, 300)]))
    if kind == 1:
        return int(rng.integers(-2**62, 2**62)) * int(rng.integers(1, 2**40))
    if kind == 2:
        return str(rng.choice(["", "a", "é ü", "\u2603 snow", 'q"uote\\', "tab\tnl\n", "\x00"]))
    if kind == 3:
        return bool(rng.integers(0, 2))
    if kind == 4:
        return None
    if kind == 5:
        return np.float64(rng.normal())
    if kind == 6:
        return np.int32(rng.integers(-1000, 1000))
    if kind == 7:
        return Path("/tmp") / "x"
    n = int(rng.integers(0, 6))
    if kind == 8:
        return [_random_value(rng, depth + 1) for _ in range(n)]
    if kind == 9:
        return tuple(_random_value(rng, depth + 1) for _ in range(n))
    if kind == 10:
        return {str(rng.integers(0, 99)) + "k": _random_value(rng, depth + 1) for _ in range(n)}
    if kind == 11:
        return [float(x) for x in rng.normal(size=n)] + [int(x) for x in rng.integers(0, 9, n)]
    shape = tuple(int(s) for s in rng.integers(0, 4, size=int(rng.integers(0, 3))))
    a = np.asarray(rng.normal(size=shape))
    ints, bools = (a * 100).astype(np.int64), np.asarray(a > 0)
    if kind == 12 and a.size:
        a.flat[int(rng.integers(0, a.size))] = rng.choice([np.inf, -np.inf, np.nan])
    return [a, a.astype(np.float32), ints, bools][int(rng.integers(0, 4))]


@pytest.mark.parametrize("seed", range(40))
def test_jsonable_equals_the_reference_and_json_bytes_equals_json_dumps(seed):
    rng = np.random.default_rng(seed)
    data = {"a": _random_value(rng), "b": [_random_value(rng) for _ in range(8)],
            "c": {"d": _random_value(rng), "e": _random_value(rng)}}
    ref = reference_jsonable(data)
    got = jsonable(data)
    # equal as text (repr keeps -0.0 apart from 0.0 and each float's every bit)
    assert repr(got) == repr(ref)
    expected = (json.dumps(ref, indent=2, allow_nan=False) + "\n").encode()
    assert json_bytes(data) == expected


def test_json_bytes_edge_cases_equal_json_dumps():
    for data in ({}, [], [[]], [{}], {"x": []}, 0, -0.0, "s", None, True, [True, 1, 1.0],
                 [1, 2.5, -0.0, 10**30], {"ü": {"é": [1e-320, 5e-324]}}, (1, (2, (3,)))):
        assert json_bytes(data) == (json.dumps(data, indent=2, allow_nan=False) + "\n").encode()


def test_json_bytes_still_refuses_what_json_refuses():
    class Odd:
        pass
    with pytest.raises(TypeError):
        json_bytes({"x": Odd()})
    assert json_bytes({1: 2.0}) == b'{\n  "1": 2.0\n}\n'   # keys made strings by jsonable


# --------------------------------------------------------------------------
# The bounded reader: regular files only, size and nesting limits


def test_reader_refuses_a_fifo_at_once(tmp_path):
    import os
    from model.workbench.reading import read_file_bytes, read_json_file
    from tests.guards import within
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    for read in (read_file_bytes, read_json_file):
        with pytest.raises(ValueError, match=rf"^checkpoint {fifo} is not a regular file \(a pipe\)"):
            within(10, lambda: read(fifo, "checkpoint"))
    with pytest.raises(ValueError, match="is not a regular file"):  # missing_ok: still refused
        within(10, lambda: read_file_bytes(fifo, "cache file", missing_ok=True))


@pytest.mark.parametrize("kind,message", [
    ("device", "is not a regular file (a device)"),
    ("folder", "is a folder, not a file"),
    ("loop", "is a loop of symbolic links, not a file"),
    ("missing", "does not exist"),
    ("large", "is 2049 bytes, larger than 2 KiB: too large for a record"),
])
def test_reader_refuses_what_is_not_a_small_regular_file(tmp_path, kind, message):
    from model.workbench.reading import read_file_bytes
    from tests.guards import within
    path = {"device": Path("/dev/zero"), "folder": tmp_path}.get(kind, tmp_path / "f")
    if kind == "loop":
        (tmp_path / "g").symlink_to(path)
        path.symlink_to(tmp_path / "g")
    elif kind == "large":
        path.write_bytes(b"x" * 2049)
    with pytest.raises(ValueError, match="^record " + re.escape(f"{path} {message}")):
        within(10, lambda: read_file_bytes(path, "record", 2048))


def test_reader_reads_a_regular_file_and_a_missing_one_is_none_when_allowed(tmp_path):
    from model.workbench.reading import read_file_bytes, read_text_file
    path = tmp_path / "a.json"
    path.write_bytes(b"\xef\xbb\xbf{}")
    assert read_file_bytes(path, "record", 5) == b"\xef\xbb\xbf{}"
    assert read_text_file(path, "record") == "{}"  # byte-order mark dropped
    (tmp_path / "link").symlink_to(path)  # a link to a regular file is read
    assert read_text_file(tmp_path / "link", "record") == "{}"
    assert read_file_bytes(tmp_path / "none", "record", missing_ok=True) is None
    with pytest.raises(ValueError, match="^no record at x$"):
        read_file_bytes(tmp_path / "none", "record", missing="no record at x")


@pytest.mark.parametrize("text,depth", [
    ('{}', 1), ('[]', 1), ('1', 0), ('{"a": [1, {"b": [2]}]}', 4),
    ('{"a": "[[[[[[[["}', 1), (r'["\"[[[["]', 1), ('', 0),
])
def test_nesting_depth_counts_brackets_outside_strings(text, depth):
    from model.workbench.reading import nesting_depth
    assert nesting_depth(text) == depth


def test_deeply_nested_json_and_toml_are_one_line_naming_the_file(tmp_path):
    import sys
    from model.workbench.reading import MAX_NESTING, parse_json, parse_toml, read_json_file
    deep = "[" * 100_000 + "]" * 100_000
    assert 100_000 > sys.getrecursionlimit()
    for data in (deep, deep.encode(), '{"a": ' * 5000 + "1" + "}" * 5000):
        with pytest.raises(ValueError, match=r"^checkpoint c\.json is nested \d+ levels deep, "
                                             rf"more than the {MAX_NESTING}"):
            parse_json(data, "checkpoint", "c.json")
    ok = "[" * MAX_NESTING + "]" * MAX_NESTING
    assert parse_json(ok, "checkpoint", "c.json") is not None
    path = tmp_path / "deep.json"
    path.write_text(deep)
    with pytest.raises(ValueError, match=f"^Pareto file {path} is nested"):
        read_json_file(path, "Pareto file")
    for toml in ("a = " + "[" * 5000 + "]" * 5000, "a = " + "{b = " * 2000 + "1" + "}" * 2000):
        with pytest.raises(ValueError, match=r"^config file p\.toml is nested \d+ levels deep"):
            parse_toml(toml, "config file", "p.toml")
    assert parse_toml("a = '[[[[' # [[[[\nb = [[1], [2]]\n", "config file", "p.toml") == \
        {"a": "[[[[", "b": [[1], [2]]}
    with pytest.raises(ValueError, match=r"^config file p\.toml is not valid TOML"):
        parse_toml("a = = 1", "config file", "p.toml")
    with pytest.raises(ValueError, match=r"^checkpoint c\.json is not JSON"):
        parse_json("{", "checkpoint", "c.json")


@pytest.mark.parametrize("data,key,kinds,kw,message", [
    ({"seed": None}, "seed", int, {}, "field 'seed' must be an integer, got null"),
    ({"seed": True}, "seed", int, {}, "field 'seed' must be an integer, got true or false"),
    ({"budget": [1]}, "budget", int, {}, "field 'budget' must be an integer, got a list"),
    ({}, "settings", dict, {}, "field 'settings' is missing"),
    ([], "settings", dict, {}, "expected a JSON object, got a list"),
    ({"x": "a"}, "x", (int, float), {}, "field 'x' must be an integer or a number, got a string"),
])
def test_require_field_names_the_file_and_the_field(data, key, kinds, kw, message):
    from model.workbench.reading import require_field
    with pytest.raises(ValueError, match="^Pareto file p.json: " + re.escape(message)):
        require_field(data, key, kinds, "Pareto file", "p.json", **kw)
    assert require_field({"s": None}, "s", dict, "f", "p", allow_none=True) is None
    assert require_field({"s": 2}, "s", int, "f", "p") == 2


# --- writers on a full disk ------------------------------------------------------------------

class _FullDisk:
    """``os.statvfs`` of a file system with ``free`` bytes left in 4 KiB blocks."""

    def __init__(self, free: int) -> None:
        self.free = free

    def __call__(self, path):
        import os
        return os.statvfs_result((4096, 4096, 1000, self.free // 4096, self.free // 4096,
                                  100, 10, 10, 0, 255))


def _no_temporary(folder: Path) -> bool:
    return not [p for p in folder.iterdir() if p.name.endswith(".tmp")]


def test_a_file_larger_than_the_free_space_is_refused_before_writing(tmp_path, monkeypatch):
    from model.workbench.errors import DiskFullError
    from model.workbench.files import write_json
    target = tmp_path / "result.json"
    write_json(target, {"old": 1})
    before = target.read_bytes()
    monkeypatch.setattr("model.workbench.files.os.statvfs", _FullDisk(8192))
    with pytest.raises(DiskFullError) as info:
        write_json(target, {"new": list(range(5000))})
    message = str(info.value)
    assert message.startswith(f"no space left on device for {target} (") and "\n" not in message
    assert re.search(r"\(needs \d+ KiB, 8 KiB free\): nothing was written or replaced$", message)
    assert info.value.filename == str(target)
    assert target.read_bytes() == before and _no_temporary(tmp_path)
    write_json(target, {"new": 2})  # a file that fits is written
    assert json.loads(target.read_text()) == {"new": 2}


@pytest.mark.parametrize("where", ["write", "fsync"])
def test_a_write_that_meets_a_full_disk_leaves_the_old_file(where, tmp_path, monkeypatch):
    """ENOSPC (or a quota's EDQUOT) while the bytes go to the disk: one line naming the file,
    the temporary file removed, the file it would have replaced intact."""
    import errno
    import os

    from model.workbench.errors import DiskFullError
    from model.workbench.files import write_csv
    target = tmp_path / "centres.csv"
    write_csv(target, {"a": [1.0, 2.0]})
    before = target.read_bytes()

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC if where == "write" else errno.EDQUOT, "No space left")

    if where == "fsync":
        monkeypatch.setattr("model.workbench.files.os.fsync", full)
    else:
        monkeypatch.setattr("model.workbench.files.os.fdopen",
                            lambda fd, mode: type("F", (), {
                                "__enter__": lambda self: self, "__exit__":
                                lambda self, *a: os.close(fd), "write": full,
                                "flush": lambda self: None, "fileno": lambda self: fd})())
    with pytest.raises(DiskFullError, match=f"^no space left on device for {re.escape(str(target))}"):
        write_csv(target, {"a": [3.0, 4.0]})
    monkeypatch.undo()
    assert target.read_bytes() == before and _no_temporary(tmp_path)


def test_a_result_set_whose_manifest_does_not_fit_leaves_the_earlier_set_whole(tmp_path,
                                                                                monkeypatch):
    """The disk fills up at the set's last file, its manifest: the earlier set is still
    the one a reader sees, whole."""
    import errno
    import os

    from model.workbench.errors import DiskFullError
    from model.workbench.outputs import verify_file_set, write_file_set
    write_file_set(tmp_path, {"a.json": b"1\n", "b.csv": b"x\n1\n"}, "manifest.json")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    real = os.fsync

    def fsync(fd):
        if '"complete": true' in os.pread(fd, 1 << 16, 0).decode(errors="replace") and \
                "manifest" in os.readlink(f"/proc/self/fd/{fd}"):
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(fd)

    monkeypatch.setattr("model.workbench.files.os.fsync", fsync)
    with pytest.raises(DiskFullError, match="manifest.json"):
        write_file_set(tmp_path, {"a.json": b"2\n", "b.csv": b"x\n2\n"}, "manifest.json")
    monkeypatch.undo()
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert set(verify_file_set(tmp_path, "manifest.json")["files"]) == {"a.json", "b.csv"}


def test_a_command_on_a_full_disk_says_one_line_and_exits_2(tmp_path, monkeypatch, capsys):
    from model.workbench.cli import run_main
    from model.workbench.files import write_json
    monkeypatch.setattr("model.workbench.files.os.statvfs", _FullDisk(0))
    assert run_main(lambda argv: write_json(tmp_path / "x.json", [1]) and 0, []) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: no space left on device for {tmp_path / 'x.json'} (") \
        and err.count("\n") == 1 and "0 B free" in err, err
