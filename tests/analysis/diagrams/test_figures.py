"""analysis.diagrams: the paper's Figs 1-3 drawn by code."""

import pytest

from analysis.diagrams import diagram_figures, vehicle_figure
from analysis.diagrams.cli import main
from model.workbench.figures import overflowing_text
from model.parameters import Parameters


def test_three_figures_whose_text_fits_the_page():
    figures = diagram_figures()
    assert [n for n, _ in figures] == ["fig1_vehicle", "fig2_fuzzy", "fig3_abcf_loop"]
    for name, fig in figures:
        assert overflowing_text(fig) == [], name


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
