"""The source fingerprint: every file below a folder counts, subpackages included."""

from model.workbench.fingerprint import source_fingerprint


def test_a_change_in_a_subpackage_changes_the_fingerprint(tmp_path):
    (tmp_path / "pkg" / "sub").mkdir(parents=True)
    (tmp_path / "pkg" / "a.py").write_text("a = 1\n")
    (tmp_path / "pkg" / "sub" / "b.py").write_text("b = 1\n")
    (tmp_path / "one.py").write_text("c = 1\n")
    before = source_fingerprint(tmp_path, ("pkg",), ("one.py", "missing.py"))
    assert len(before) == 16 and int(before, 16) >= 0
    (tmp_path / "pkg" / "sub" / "b.py").write_text("b = 2\n")
    after = source_fingerprint(tmp_path, ("pkg",), ("one.py", "missing.py"))
    assert after != before
    (tmp_path / "one.py").write_text("c = 2\n")
    assert source_fingerprint(tmp_path, ("pkg",), ("one.py",)) != after


def test_the_fingerprint_does_not_depend_on_where_the_tree_lies(tmp_path):
    for root in (tmp_path / "x", tmp_path / "y"):
        (root / "pkg").mkdir(parents=True)
        (root / "pkg" / "a.py").write_text("a = 1\n")
    assert source_fingerprint(tmp_path / "x", ("pkg",)) == source_fingerprint(tmp_path / "y", ("pkg",))
