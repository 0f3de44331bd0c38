"""model.options: the option groups of the vehicle's commands."""

import argparse

import pytest


def test_every_cli_using_the_shared_groups_gets_negative_numbers():
    from model.workbench.cli import add_output_argument
    from model.options import add_parameter_arguments
    for add in (add_parameter_arguments, lambda p: add_output_argument(p, "out")):
        p = argparse.ArgumentParser()
        p.add_argument("--bounds", type=float, nargs=2)
        add(p)
        assert p.parse_args(["--bounds", "-1e6", "-1e-3"]).bounds == [-1e6, -1e-3]


def test_workers_zero_is_refused_when_parsed():
    from model.options import add_workers_argument
    p = argparse.ArgumentParser()
    add_workers_argument(p)
    assert p.parse_args(["--workers", "3"]).workers == 3
    with pytest.raises(SystemExit):
        p.parse_args(["--workers", "0"])
