"""``python -m analysis.diagrams --out DIR``: the paper's Figs 1-3 as PNG files and one PDF.

Parses the options and writes the figures of :func:`analysis.diagrams.figures.diagram_figures`.
"""

from __future__ import annotations

import io
import sys
from typing import Sequence

from model.workbench.figures import pdf_bytes
from model.workbench.files import atomic_write_bytes
from model.workbench.outputs import check_output_folder

from analysis.diagrams.figures import diagram_figures
from analysis.options import command_parser

__all__ = ["main"]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m analysis.diagrams --out DIR``: write Figs 1-3 as PNG and one PDF.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0 (errors raise; :func:`model.workbench.cli.run_main` turns them into one
        line and exit code 2).
    """
    p = command_parser("analysis.diagrams", "Draw the paper's Figs 1-3 (vehicle, fuzzy "
                                            "controller, ABCF loop) as PNG files and one PDF.")
    p.add_argument("--out", default="reports/diagrams", help="output folder")
    p.add_argument("--dpi", type=int, default=110, help="resolution of the PNG files")
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    if not 20 <= args.dpi <= 600:
        raise ValueError(f"--dpi must be between 20 and 600, got {args.dpi}")
    out = check_output_folder(args.out, "--out")
    figures = diagram_figures()
    for name, fig in figures:
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=args.dpi)
        atomic_write_bytes(out / f"{name}.png", buf.getvalue())
    atomic_write_bytes(out / "diagrams.pdf", pdf_bytes([f for _, f in figures],
                                                      {"Title": "Figs 1-3 analogues"}))
    print(f"wrote {', '.join(n + '.png' for n, _ in figures)} and diagrams.pdf in {out}")
    return 0
