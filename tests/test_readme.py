"""Every command of README.md's shell blocks works as written.

The commands are read from the fenced ``bash`` blocks, in the README's order,
and run in a temporary folder through each command's ``main(argv)`` in this
process. The cheap ones (:data:`RUN`) run to the end at a tiny budget (the
words of :data:`BUDGET` appended; a later option wins in argparse) and must exit
0 and write the files of :data:`WRITES`; every other one is parsed by its own
parser (its options and values accepted), since running them costs seconds (the
vehicle's closed loop is built anew by each command) to hours (the README says how
long). The main job's ``reports/abc`` is stood in for by the paper's Table 3 written as a
result set (:func:`tuning.result_writer.write_point_result`): the job itself runs at a
small budget in ``tests/tuning/test_abc_cli.py`` and at its own in
``tests/tuning/test_regression.py``. For every command, each file under ``reports/`` it
reads must lie in the ``--out`` of a command above it in the README, so that
the README can be followed from top to bottom.
"""

from __future__ import annotations

import argparse
import importlib
import re
import shlex
from pathlib import Path

import pytest

from model.controllers.abcf import TABLE3
from model.workbench.cli import run_main
from tuning.result_writer import write_point_result
from tuning.settings import TuningSettings

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

ENTRY = {"tuning.pareto": "tuning.pareto.cli", "tuning.optimisers": "tuning.optimisers.cli",
         "analysis.diagrams": "analysis.diagrams.cli", "analysis.sweeps": "analysis.sweeps.cli",
         "analysis.sensitivity": "analysis.sensitivity.cli",
         "analysis.published": "analysis.published.cli",
         "model.verification": "model.verification.cli"}
"""The module holding ``main`` of each ``python -m`` package (the others hold it themselves)."""

DEFAULT_OUT = {"tuning.abc": "reports/abc"}
"""``--out`` of a README command that gives none (the main job's)."""

BUDGET: dict[str, tuple[str, ...]] = {"model.simulate": ("--duration", "0.3")}
"""The tiny budget substituted for each command that runs."""

RUN = (("tuning.abc", "--help"), ("tuning.export", "*"), ("model.simulate", "--help"))
"""Commands run to the end (a trailing ``"*"``: any further words): a second together on the
2-core machine; every other one costs from 1.5 s (one simulation of the passive vehicle at
a tiny budget, whose model is built anew: 5 s at load 14) or 5 s (the main job at a tiny
budget) to hours (``analysis.published``) and is parsed only."""

WRITES = {"model.simulate": ("result.json", "timeseries.csv", "timeseries.mat", "manifest.json")}
"""Files a run command writes into its ``--out`` (docs and README), by module; the exports:
:func:`_export_files`."""


def readme_commands(text: str) -> list[list[str]]:
    """The ``python -m`` commands of the fenced ``bash`` blocks, each as its words after
    ``python -m`` (comments dropped, ``pip`` and ``pytest`` left out)."""
    commands = []
    for block in re.findall(r"```bash\n(.*?)```", text, re.S):
        for line in block.splitlines():
            words = shlex.split(line, comments=True)
            part: list[str] = []
            for word in [*words, "&&"]:
                if word != "&&":
                    part.append(word)
                    continue
                if part[:2] == ["python", "-m"] and part[2] != "pytest":
                    commands.append(part[2:])
                part = []
    return commands


def _option(words: list[str], name: str) -> str | None:
    return words[words.index(name) + 1] if name in words else None


def _runs(words: list[str]) -> bool:
    for pattern in RUN:
        if pattern[-1] == "*" and tuple(words[:len(pattern) - 1]) == pattern[:-1]:
            return True
        if tuple(words) == pattern:
            return True
    return False


def _export_files(words: list[str]) -> tuple[str, ...]:
    fmt = _option(words, "--format") or "json"
    return {"fis": tuple(f"controller_{i}.fis" for i in range(1, 6)),
            "c": ("abcf_controllers.c", "abcf_controllers.h", "main.c"),
            "json": ("controllers.json",)}[fmt] + (f"export_{fmt}_manifest.json",)


class _Parsed(BaseException):
    """Raised once a command's arguments are parsed: the command stops there."""


def _main(module: str):
    return importlib.import_module(ENTRY.get(module, module)).main


def _parse_only(main, argv: list[str], monkeypatch) -> None:
    parse = argparse.ArgumentParser.parse_args

    def parsed(self, args=None, namespace=None):
        parse(self, args, namespace)
        raise _Parsed

    with monkeypatch.context() as m:
        m.setattr(argparse.ArgumentParser, "parse_args", parsed)
        with pytest.raises(_Parsed):
            main(argv)


INPUT_SUFFIXES = (".json", ".fis", ".toml", ".csv", ".mat")


def _reads(words: list[str]) -> list[str]:
    """The files and folders a command reads: words under ``reports/`` or naming a file
    (not its ``--out``)."""
    out = _option(words, "--out")
    return [w for w in words[1:] if w != out and not w.startswith("-")
            and (w.startswith("reports/") or w.endswith(INPUT_SUFFIXES))]


def test_readme_commands_are_found():
    commands = readme_commands(README.read_text(encoding="utf-8"))
    assert ["tuning.abc"] in commands and len(commands) > 40
    assert all(c[0].split(".")[0] in ("tuning", "analysis", "model", "bench") for c in commands)
    assert readme_commands("```bash\npip install -e . && python -m x --a 'b c'  # d\n```\n") \
        == [["x", "--a", "b c"]]
    assert _reads(["tuning.export", "--import", "c1.fis", "--out", "reports/i"]) == ["c1.fis"]
    assert _reads(["analysis.compare", "--abc", "reports/a/abc_result.json", "--out",
                   "reports/c"]) == ["reports/a/abc_result.json"]


NO_OUT = {("tuning.abc",), ("analysis.published",), ("analysis.published", "--quick"),
          ("bench.bench_model",)}
"""README commands that name no ``--out``: the main job (``reports/abc``, which the analysis
examples read), the published chain (``reports/published/``) and a benchmark that only prints."""


def test_every_readme_example_names_its_own_out():
    for words in readme_commands(README.read_text(encoding="utf-8")):
        if "--help" not in words and tuple(words) not in NO_OUT:
            assert "--out" in words, f"python -m {shlex.join(words)} names no --out"


def test_every_readme_command_works_as_written(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    write_point_result(tmp_path / DEFAULT_OUT["tuning.abc"], "abcf",
                       TuningSettings.main_job().to_dict(), {"kind": "Table 3"}, TABLE3)
    commands = readme_commands(README.read_text(encoding="utf-8"))
    outs: list[str] = []
    ran = 0
    for words in commands:
        module, argv = words[0], words[1:]
        for path in _reads(words):
            assert any(path == o or path.startswith(o.rstrip("/") + "/") for o in outs), (
                f"python -m {shlex.join(words)} reads {path}, which no command above it "
                "in README.md writes")
        out = _option(words, "--out") or DEFAULT_OUT.get(module)
        main = _main(module)
        if not _runs(words):
            _parse_only(main, argv, monkeypatch)
        elif "--help" in argv:
            with pytest.raises(SystemExit) as stop:
                main(argv)
            assert stop.value.code == 0
        else:
            code = run_main(main, [*argv, *BUDGET.get(module, ())])
            err = capsys.readouterr().err
            assert code == 0, f"python -m {shlex.join(words)}: exit {code}: {err[-400:]}"
            written = _export_files(words) if module == "tuning.export" else WRITES[module]
            missing = [n for n in written if not (tmp_path / out / n).is_file()]
            assert not missing, f"python -m {shlex.join(words)} did not write {missing}"
            ran += 1
        if out is not None:
            outs.append(out)
    assert ran >= 4
