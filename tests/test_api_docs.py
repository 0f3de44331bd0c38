"""The python snippets of docs/api.md run, in order, in one namespace."""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "api.md"
IMPORTS = re.compile(r"^\s*(?:import|from)\s+([\w.]+)", re.M)


def python_blocks(text: str) -> list[str]:
    """The fenced ``python`` code blocks of a Markdown page, in order."""
    return re.findall(r"^```python\n(.*?)^```", text, re.S | re.M)


def test_the_page_has_snippets_and_a_tuning_section():
    text = PAGE.read_text()
    assert len(python_blocks(text)) >= 4
    assert "\n## Tuning and analysis\n" in text


def test_the_snippets_import_only_the_package_namespaces():
    imported = {m for block in python_blocks(PAGE.read_text()) for m in IMPORTS.findall(block)}
    assert imported - sys.stdlib_module_names == {"model", "fuzzy", "tuning", "analysis"}


def test_the_snippets_run(capsys):
    namespace: dict = {}
    for k, block in enumerate(python_blocks(PAGE.read_text())):
        exec(compile(block, f"{PAGE.name}, snippet {k + 1}", "exec"), namespace)
    out = capsys.readouterr().out
    assert "ABCF with Table 3" in out
    assert namespace["closed"].t.size == namespace["road"].t.size
    assert "ISE" in out and namespace["result"].centres.shape == (5, 7)
    assert namespace["passive_linear"].nstates == 16
    assert "body modes [Hz]" in out
