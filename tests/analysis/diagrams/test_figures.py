"""analysis.diagrams: the paper's Figs 1-3 drawn by code."""

import numpy as np
import pytest

from analysis.diagrams import diagram_figures, vehicle_figure
from analysis.diagrams.cli import main
from model.workbench.figures import page_problems
from model.parameters import Parameters


def test_three_figures_whose_text_fits_the_page():
    figures = diagram_figures()
    assert [n for n, _ in figures] == ["fig1_vehicle", "fig2_fuzzy", "fig3_abcf_loop"]
    for name, fig in figures:
        assert page_problems(fig) == [], name


def _crosses(box, xy):
    """Whether the polyline ``xy`` (display coordinates) enters ``box``."""
    for (x0, y0), (x1, y1) in zip(xy[:-1], xy[1:]):
        for t in np.linspace(0.0, 1.0, 50):
            if box.contains(x0 + t * (x1 - x0), y0 + t * (y1 - y0)):
                return True
    return False


def test_no_line_of_the_vehicle_crosses_a_corner_label():
    """The seat's spring, damper and actuator stand clear of the corner labels."""
    fig = vehicle_figure()
    fig.draw_without_rendering()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        labels = [t for t in ax.texts if t.get_text().startswith(("front", "rear", "left",
                                                                   "right"))]
        assert len(labels) == 2
        for label in labels:
            box = label.get_window_extent(renderer)
            for line in ax.get_lines():
                xy = line.get_transform().transform(line.get_xydata())
                assert not _crosses(box, xy), label.get_text()


def test_the_vehicle_is_drawn_from_its_parameters():
    def labels(fig):
        return {t.get_text() for ax in fig.axes for t in ax.texts}
    nominal = labels(vehicle_figure())
    longer = labels(vehicle_figure(Parameters().with_overrides({"l2": 2.5})))
    assert "l2 = 1.803 m" in nominal and "l2 = 2.5 m" in longer


def test_cli_writes_png_and_pdf(tmp_path, capsys):
    assert main(["--out", str(tmp_path), "--dpi", "30"]) == 0
    names = {p.name for p in tmp_path.iterdir() if p.name != ".lock"}
    assert names == {"fig1_vehicle.png", "fig2_fuzzy.png", "fig3_abcf_loop.png", "diagrams.pdf"}
    assert (tmp_path / "fig1_vehicle.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="--dpi"):
        main(["--out", str(tmp_path), "--dpi", "5"])


def test_a_folder_another_run_holds_is_refused_before_drawing(tmp_path, capsys):
    from model.workbench.cli import run_main
    from model.workbench.outputs import FolderLock
    with FolderLock(tmp_path):
        assert run_main(main, ["--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is in use by another run" in err[0]
    assert not (tmp_path / "diagrams.pdf").exists()
