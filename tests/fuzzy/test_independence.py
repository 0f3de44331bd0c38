"""The core fuzzy package stands alone: only model.controllers.abcf wires it to the vehicle model."""

import subprocess
import sys

import pytest


@pytest.mark.slow
def test_import_fuzzy_loads_no_vehicle_model():
    code = ("import sys, fuzzy, fuzzy.reference; "
            "loaded = sorted(m for m in sys.modules if m == 'model' or m.startswith('model.')); "
            # the shared validation helpers are plain Python (no CasADi, no plant)
            "assert loaded in ([], ['model', 'model.workbench', 'model.workbench.validation']), loaded; "
            "assert 'model.controllers.abcf' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.slow
def test_model_validation_imports_only_the_standard_library():
    code = ("import sys; before = set(sys.modules); import model.workbench.validation; "
            "new = {m.split('.')[0] for m in set(sys.modules) - before}; "
            "other = {m for m in new if m.lstrip('_') not in sys.stdlib_module_names} - {'model'}; "
            "assert not other, other")
    subprocess.run([sys.executable, "-c", code], check=True)
