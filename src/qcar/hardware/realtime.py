"""Interpreter settings for a soft real-time loop in Python, held while a hardware run or emulator session lasts.

Two pauses of CPython otherwise reach a 1 kHz loop: a full garbage collection
on a large heap (tens of milliseconds with the scientific stack loaded, more
than a 50 ms watchdog), and the 5 ms GIL hand-off interval when a second
thread (the recording writer, an in-process emulator) is busy.  Inside
:func:`loop_settings` the cyclic garbage collector is paused (the loops
create no reference cycles to speak of; reference counting still frees
everything else) and the GIL is handed over every 0.5 ms.  Nested and
concurrent uses are counted; the settings are restored when the last one ends.

Examples
--------
>>> import gc
>>> from qcar.hardware.realtime import loop_settings
>>> with loop_settings():
...     gc.isenabled()
False
>>> gc.isenabled()
True
"""

from __future__ import annotations

import contextlib
import gc
import sys
import threading
from typing import Iterator

__all__ = ["GIL_SWITCH_INTERVAL_S", "loop_settings"]

GIL_SWITCH_INTERVAL_S = 5e-4

_lock = threading.Lock()
_users = 0
_saved: tuple[bool, float] | None = None


@contextlib.contextmanager
def loop_settings() -> Iterator[None]:
    """Hold the real-time interpreter settings while the ``with`` block runs (see the module docstring).

    The first user collects garbage once, disables the cyclic collector and
    lowers the GIL switch interval to at most :data:`GIL_SWITCH_INTERVAL_S`;
    the last user to leave restores both as they were.

    Yields
    ------
    None
        Control to the ``with`` block.
    """
    global _users, _saved
    with _lock:
        if _users == 0:
            _saved = (gc.isenabled(), sys.getswitchinterval())
            gc.collect()
            gc.disable()
            sys.setswitchinterval(min(_saved[1], GIL_SWITCH_INTERVAL_S))
        _users += 1
    try:
        yield
    finally:
        with _lock:
            _users -= 1
            if _users == 0 and _saved is not None:
                if _saved[0]:
                    gc.enable()
                sys.setswitchinterval(_saved[1])
