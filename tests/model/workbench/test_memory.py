"""model.workbench.memory: the memory estimate of a run and its limit."""

import pytest


def test_memory_estimate_says_how_much(monkeypatch):
    from model.workbench.memory import (MEMORY_LIMIT_ENV, check_memory, default_memory_limit,
                                        memory_limit)
    monkeypatch.delenv(MEMORY_LIMIT_ENV, raising=False)
    assert memory_limit() == default_memory_limit() > 2**28
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "4")
    assert check_memory("x", 1000, 10) == 80_000
    with pytest.raises(ValueError, match=r"needs about 7.45 GiB \(100,000,000 samples x 10 "
                                         r"values x 8 bytes\), above the limit of 4 GiB"):
        check_memory("this run", 100_000_000, 10)
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "16")
    assert memory_limit() == 16 * 2**30
    assert check_memory("this run", 100_000_000, 10) > 0
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "-1")
    with pytest.raises(ValueError, match=MEMORY_LIMIT_ENV):
        memory_limit()
