"""model.roads.files: road CSV files read with a byte order mark, refused in one message
naming the file when damaged."""

import os

import numpy as np
import pytest

from tests.guards import within


def test_road_csv_with_huge_header_field_names_the_file(tmp_path):
    from model.roads.files import load_road_csv
    path = tmp_path / "road.csv"
    path.write_text("t," + "z" * 140_000 + "\n0,0\n")
    with pytest.raises(ValueError, match=r"road CSV '.*road.csv' is not a readable CSV file"):
        load_road_csv(path)


def test_road_csv_with_byte_order_mark_is_read(tmp_path):
    from model.roads.files import load_road_csv, save_road_csv
    from model.roads.profiles import square_road
    from model.roads.profile import time_grid
    road = square_road(time_grid(1.0, 1e-2))
    path = save_road_csv(road, tmp_path / "road.csv")
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    got = load_road_csv(bom)
    np.testing.assert_array_equal(got.height, road.height)
    # and without the comment lines (the BOM before the header itself)
    lines = path.read_text().splitlines()[2:]
    bom.write_bytes(b"\xef\xbb\xbf" + ("\n".join(lines) + "\n").encode())
    np.testing.assert_array_equal(load_road_csv(bom).t, road.t)


@pytest.mark.parametrize("kind,message", [
    ("latin1", "is not UTF-8 text"),
    ("folder", "is a folder, not a file"),
    ("empty", "expected 5 columns"),
    ("fifo", "is not a regular file (a pipe)"),
    ("loop", "is a loop of symbolic links"),
    ("deep", "is nested 60000 levels deep"),
])
def test_bad_road_csv_names_the_file(tmp_path, kind, message):
    from model.roads.files import load_road_csv
    path = tmp_path / "road.csv"
    if kind == "folder":
        path.mkdir()
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "loop":
        path.symlink_to(path)
    elif kind == "deep":  # the settings comment save_road_csv writes, nested too deeply
        path.write_text("# settings: " + "[" * 60_000 + "]" * 60_000 + "\nt,z1,z2,z3,z4\n0,0,0,0,0\n")
    elif kind == "latin1":
        path.write_bytes(b"t,z1,z2,z3,z4\n0,0,0,0,0\n1,0,0,0,\xe9\n")
    else:
        path.write_bytes(b"")
    try:
        within(10, lambda: load_road_csv(path))
    except ValueError as exc:
        assert str(path) in str(exc) and message in str(exc)
    else:
        pytest.fail("accepted")
