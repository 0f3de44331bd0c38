"""SettingError: a library message names the settings a Python caller passes; the
command line says the same in its flags (model.workbench.cli.flags_in_errors)."""

import argparse
import pickle

import pytest

from model.workbench.cli import flag_words
from model.workbench.errors import SettingError, prefixed
from tests.cli import one_error_line, run_in_process


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser()
    p.add_argument("--index", type=int)
    p.add_argument("--min", dest="minimum")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--no-pdf", action="store_true")
    p.add_argument("--actuator")
    p.add_argument("file")
    return p


def test_flag_words_come_from_the_parser():
    words = flag_words(_parser())
    assert words["index"] == "--index" and words["minimum"] == "--min"
    assert words["resume"] == words["resume=True"] == "--resume"
    assert words["pdf=False"] == "--no-pdf"
    assert "file" not in words and "help" not in words


def test_reworded_replaces_only_the_named_settings():
    words = flag_words(_parser())
    e = SettingError("index must be an integer in 0..4, got 7", "index")
    assert str(e) == "index must be an integer in 0..4, got 7"
    assert e.reworded(words) == "--index must be an integer in 0..4, got 7"
    e = SettingError("seed 3 failed; continue with resume=True, or pdf=False", "resume", "pdf")
    assert e.reworded(words) == "seed 3 failed; continue with --resume, or --no-pdf"
    e = SettingError("controller='pd' commands forces: use actuator='force'.", "controller",
                     "actuator")
    assert e.reworded(words) == "controller='pd' commands forces: use --actuator force."
    # a name inside a path, or a longer word, is left alone; so is a setting not listed
    e = SettingError("out /tmp/index/x: the indexes of index differ (minimum)", "index")
    assert e.reworded(words) == "out /tmp/index/x: the indexes of --index differ (minimum)"


def test_prefixed_keeps_the_settings_and_pickles():
    e = prefixed(SettingError("resume=True continues", "resume"), "seed 2: ")
    assert isinstance(e, SettingError) and str(e) == "seed 2: resume=True continues"
    again = pickle.loads(pickle.dumps(e))
    assert again.settings == ("resume",) and str(again) == str(e)
    plain = prefixed(ValueError("bad"), "seed 2: ")
    assert type(plain) is ValueError and str(plain) == "seed 2: bad"
    named = prefixed(ValueError("bad"), "abc x: ", "abc")
    assert isinstance(named, SettingError) and named.settings == ("abc",)


def test_output_folder_names_out_in_python_and_the_flag_in_the_command(tmp_path, capsys):
    from model.simulate import main
    from model.workbench.outputs import check_output_folder
    f = tmp_path / "a_file"
    f.write_text("x")
    with pytest.raises(ValueError, match=f"^out {f} is a file, not a folder$"):
        check_output_folder(f)
    res = run_in_process(main, ["--out", str(f)], capsys)
    assert res.returncode == 2
    assert res.stderr.strip() == f"error: --out {f} is a file, not a folder"


def test_pd_controller_names_arguments_in_python_and_flags_in_the_command(tmp_path, capsys):
    from model.experiment import experiment_road, run_plants
    from model.parameters import Parameters
    from model.simulate import main
    from model.workbench.cli import run_main
    road = experiment_road("square", duration=0.1)
    with pytest.raises(ValueError) as info:
        run_plants(road, Parameters(), ("active",), actuator="valve", controller="pd")
    assert str(info.value) == "controller='pd' commands forces: use actuator='force'"
    capsys.readouterr()
    assert run_main(main, ["--plant", "active", "--controller", "pd", "--actuator", "valve",
                           "--duration", "0.1", "--out", str(tmp_path / "o")]) == 2
    assert one_error_line(capsys) == "error: --controller pd commands forces: use --actuator force"


def test_comparison_memory_names_arguments_in_python_and_flags_in_the_command(tmp_path, capsys):
    from analysis.compare import main
    from analysis.comparison.budget import comparison_memory
    from model.workbench.cli import run_main
    with pytest.raises(ValueError) as info:
        comparison_memory(1e9, ("bump",))
    message = str(info.value)
    assert "shorten duration, run fewer cases (names) or keep_results=False" in message
    assert "--" not in message
    capsys.readouterr()
    assert run_main(main, ["--duration", "1e9", "--case", "bump",
                           "--out", str(tmp_path / "c")]) == 2
    line = one_error_line(capsys)
    assert "; shorten --duration, run fewer cases (--case) or add --no-pdf (or raise" in line


def test_scheduler_names_the_argument_in_python_and_the_flag_in_the_command(tmp_path, capsys):
    from analysis.sweeps.cli import main
    from model.workbench.cli import run_main
    from model.workbench.dask import parse_address
    with pytest.raises(ValueError) as info:
        parse_address("udp://h:1")
    assert str(info.value) == ("scheduler 'udp://h:1': only tcp://HOST:PORT addresses are "
                               "supported")
    with pytest.raises(ValueError, match="^scheduler 'tcp://h:x': the port 'x' is not a number"):
        parse_address("tcp://h:x")
    capsys.readouterr()
    assert run_main(main, ["--scheduler", "udp://h:1", "--quick", "--quiet",
                           "--out", str(tmp_path / "s")]) == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("error: ")]
    assert err == ["error: --scheduler 'udp://h:1': only tcp://HOST:PORT addresses are "
                   "supported"]


def test_library_messages_name_no_flag():
    """Checks a Python caller reaches without a command line: each names the argument."""
    from model.compute.kernel_option import kernel_compile_options
    from model.experiment import experiment_memory, experiment_road
    from model.overrides import parse_assignments
    with pytest.raises(ValueError, match="^arithmetic must be one of exact, fast, got 'x'$"):
        kernel_compile_options(argparse.Namespace(arithmetic="x"))
    with pytest.raises(ValueError, match="^frequency must be positive"):
        experiment_road("sine", frequency=-1.0)
    with pytest.raises(ValueError, match="shorten duration or enlarge dt") as info:
        experiment_memory(10**13, ("passive",))
    assert "--" not in str(info.value)
    with pytest.raises(ValueError, match="^override expects NAME=VALUE"):
        parse_assignments(["k_s1"])
