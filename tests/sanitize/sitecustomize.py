"""./run test --sanitize only (on PYTHONPATH for the Python tests and pvbatch): LeakSanitizer checks when the
interpreter starts to end, not after it has ended.

CPython and ParaView keep interpreter-lifetime objects (static types, module states, interned strings, VTK's
singletons) that they never free at exit; checked after finalisation, those read as leaks in every run. Checked
from atexit, while the interpreter still holds them, they are reachable, and what LeakSanitizer reports is memory
that nothing can reach any more: a leak of pvcast's module or plugin among it, whoever made it. The check runs once
(__lsan_do_leak_check ends the process on a leak, with LeakSanitizer's exit code, and turns the end-of-process check
off). NumPy is imported here with leak detection off: its Cython modules (numpy.random) lose some 70 small
import-time objects (5.7 kB, the same in every run, none of them pvcast's), which would otherwise need suppressions
by frames that lie deeper than a report's stack reaches. Outside a sanitizer run the symbols are absent and this
file does nothing. It takes the place of Debian's sitecustomize.py, which only installs apport's exception hook.
"""
import atexit
import ctypes

_runtime = ctypes.CDLL(None)
if hasattr(_runtime, "__lsan_do_leak_check"):
    _runtime.__lsan_disable()
    try:
        import numpy  # noqa: F401
    except ImportError:
        pass
    finally:
        _runtime.__lsan_enable()
    atexit.register(_runtime.__lsan_do_leak_check)  # registered first: runs after the program's own atexit hooks
