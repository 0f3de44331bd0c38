"""Mamdani fuzzy controllers of the paper (section 3, Table 1).

Modules
-------
rules
    Table 1 as data, and its symmetry.
settings
    :class:`FuzzySettings`: AND, implication, defuzzifier, tie tolerance.
controller
    The controller as a CasADi SX function (fast and naive formulations),
    a bank of several controllers, operation counts.
reference
    An independent, literal NumPy evaluation for cross-checks.
plots
    Membership functions and control surface (import it explicitly; it
    loads matplotlib).
fis
    MATLAB Fuzzy Logic Toolbox ``.fis`` files of one controller: the layout and
    the writer (import it explicitly).
fis_reader
    The reader of ``.fis`` files: one back as our controller, or refused
    (import it explicitly).
crosscheck
    The controller against scikit-fuzzy and fuzzylab reading its ``.fis``
    files, and the antisymmetry of a table of centres (import it explicitly;
    it needs the ``test`` extra).

The package imports nothing of the vehicle model (only the plain-Python
checks of :mod:`model.workbench.validation`). The ABCF controller, the five
controllers wired to the vehicle plant with the paper's Table 3, is
:mod:`model.controllers.abcf`; compilation to C goes through
:mod:`model.compute.compiled`, shared with the plant.
"""

from fuzzy.controller import (FORMULATIONS, OperationCount, count_operations, mamdani_bank,
                              mamdani_expression, mamdani_function)
from fuzzy.rules import RULE_TABLE, SET_NAMES, antisymmetry_defects, is_antisymmetric, rule_table
from fuzzy.settings import AND_OPS, DEFUZZIFIERS, IMPLICATIONS, FuzzySettings, all_settings

__all__ = [
    "AND_OPS",
    "DEFUZZIFIERS",
    "FORMULATIONS",
    "IMPLICATIONS",
    "RULE_TABLE",
    "SET_NAMES",
    "FuzzySettings",
    "OperationCount",
    "all_settings",
    "antisymmetry_defects",
    "count_operations",
    "is_antisymmetric",
    "mamdani_bank",
    "mamdani_expression",
    "mamdani_function",
    "rule_table",
]
