"""The workbench's infrastructure: validation, files and result sets, figures and PDF pages,
command-line helpers, signals, the memory guard, worker processes and the Dask client.

Every name of :data:`__all__` is loaded from its module on first access
(:func:`lazy_exports`), so importing a package of this repository loads none of its modules.
"""

from __future__ import annotations

import importlib
from typing import Any, Callable, Mapping, Sequence


def lazy_exports(package: str, exports: Mapping[str, Sequence[str]]
                 ) -> tuple[list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__all__``, ``__getattr__`` and ``__dir__`` of a package that loads lazily (PEP 562).

    Parameters
    ----------
    package : str
        The package's dotted name (its ``__name__``).
    exports : mapping of str to sequence of str
        For each module (dotted name), the names the package exports from it.

    Returns
    -------
    all : list of str
        The exported names, in the order given: the package's ``__all__``.
    getattr : callable
        The package's ``__getattr__``: imports the module of an exported name on first
        access and caches the value in the package's namespace; any other name raises
        ``AttributeError``.
    dir : callable
        The package's ``__dir__``: its namespace and the exported names, sorted.

    Raises
    ------
    ValueError
        If a name is exported from two modules.
    """
    where: dict[str, str] = {}
    for module, names in exports.items():
        for name in names:
            if name in where:
                raise ValueError(f"{package} exports {name!r} from both {where[name]} and "
                                 f"{module}")
            where[name] = module
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str) -> Any:
        try:
            module = where[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(where))

    return list(where), __getattr__, __dir__


__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "model.workbench.cli": (
        "ArgumentParser", "EXIT_ERROR", "EXIT_INTERRUPTED", "EXIT_TERMINATED", "MAX_SEEDS",
        "accept_negative_numbers", "add_output_argument", "add_quiet_argument", "finite_float",
        "flag_words", "flags_in_errors", "non_negative_float", "non_negative_int", "one_line_warnings", "parse_seeds",
        "positive_float", "positive_int", "run_main", "OptionValueError",
        "add_overwrite_argument", "output_claim", "OUTPUT_ONLY_OPTIONS", "output_file",
        "REPORTS_FOLDER"),
    "model.workbench.dask": (
        "DEFAULT_PORT", "SCHEDULER_TIMEOUT", "add_scheduler_arguments", "connect",
        "parse_address", "probe_scheduler", "require_distributed", "run_tasks", "task_failure",
        "wait_for_a_worker"),
    "model.workbench.errors": ("RunError", "SettingError", "DiskFullError", "prefixed"),
    "model.workbench.fingerprint": ("source_fingerprint",),
    "model.workbench.figures": (
        "A4_LANDSCAPE", "A4_PORTRAIT", "CHARS_PER_LINE", "LINES_PER_PAGE", "new_figure",
        "overflowing_text", "pdf_bytes", "text_page", "text_pages", "write_pdf",
        "overlapping_text", "repeated_units", "page_problems", "paginate", "table_head",
        "continued_without_head", "page_body", "page_title", "KEEP_TOGETHER", "CONTINUED",
        "CONTENDER_COLOURS", "contender_colours", "TITLE_WIDTH"),
    "model.workbench.files": (
        "atomic_write_bytes", "csv_bytes", "file_digest", "free_space", "json_bytes", "jsonable",
        "mat_bytes", "package_versions", "stage_bytes", "write_csv", "write_json", "write_mat"),
    "model.workbench.reading": (
        "MAX_CONFIG_BYTES", "MAX_NESTING", "read_file_bytes", "read_text_file", "decode_text",
        "read_json_file", "parse_json", "parse_toml", "nesting_depth", "check_nesting",
        "require_field", "json_kind"),
    "model.workbench.memory": (
        "FALLBACK_MEMORY_LIMIT", "MEMORY_FRACTION", "MEMORY_LIMIT_ENV", "ROAD_COLUMNS",
        "array_bytes", "check_bytes", "check_memory", "default_memory_limit", "format_bytes",
        "memory_limit"),
    "model.workbench.outputs": (
        "DIGEST_KEY", "LOCK_NAME", "FolderLock", "Claim", "check_output_folder", "content_digest",
        "seal", "unseal", "verify_file_set", "write_file_set", "check_set_member"),
    "model.workbench.processes": ("run_in_processes", "send_message", "task_failed",
                                  "die_with_parent", "parent_death_signal"),
    "model.workbench.progress": ("progress_bar",),
    "model.workbench.signals": ("RETRY_S", "Terminated", "interrupts_raised", "hold_signals",
                                "HeldSignals"),
    "model.workbench.validation": (
        "format_value", "format_values", "require_choice", "require_finite", "require_int",
        "require_non_negative", "require_positive", "require_range", "require_real",
        "require_settle_time", "shorten", "MAX_ECHO", "require_distinct"),
})
__all__.append("lazy_exports")
