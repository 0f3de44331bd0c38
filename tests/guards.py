"""Run a call that must not block (a reader given a pipe), failing the test after a timeout
instead of hanging the suite."""

from __future__ import annotations

import threading
from typing import Any, Callable


def within(seconds: float, call: Callable[[], Any]) -> Any:
    """``call()``'s value, or its exception raised again; fails if it runs past ``seconds``.

    The call runs in a daemon thread, so a call blocked for ever (opening a FIFO with no
    writer) leaves the test failed, not the suite hung.
    """
    box: dict[str, Any] = {}

    def run() -> None:
        try:
            box["value"] = call()
        except BaseException as exc:  # noqa: BLE001 - raised again in the test's thread
            box["error"] = exc

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    thread.join(seconds)
    assert not thread.is_alive(), f"the call was still running after {seconds} s (blocked?)"
    if "error" in box:
        raise box["error"]
    return box.get("value")
