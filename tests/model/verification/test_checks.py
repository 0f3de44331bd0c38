"""Tests of model.verification.checks and its command line: the file written, read back,
refused when of another subject."""

from __future__ import annotations

import json

import pytest

from model.verification.checks import SCHEMA_VERSION, SUBJECTS, checks_file, read_checks
from model.verification.cli import CHECK_SUBJECTS, main


def test_the_command_writes_the_comfort_checks_and_the_reader_reads_them(tmp_path, capsys):
    assert main(["comfort", "--out", str(tmp_path)]) == 0
    path = tmp_path / "comfort_checks.json"
    assert str(path) in capsys.readouterr().out
    data = read_checks(tmp_path, "comfort")
    assert data["schema"] == SCHEMA_VERSION and data["subject"] == "comfort"
    assert data["results"]["table3"]["Wk"]["bands"] == 23
    assert data == json.loads(path.read_text())
    with pytest.raises(ValueError, match="not a roads checks file"):
        read_checks(path, "roads")


def test_the_subjects_and_their_files():
    assert tuple(SUBJECTS) == CHECK_SUBJECTS
    assert checks_file("roads") == "roads_checks.json"
    with pytest.raises(ValueError, match="subject"):
        checks_file("tyres")
