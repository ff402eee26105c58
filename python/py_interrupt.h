// Ctrl-C in the Python module: long calls run with the GIL released under a cancellation scope (core/cancel.h)
// whose poll takes the GIL and asks Python for pending signals, so KeyboardInterrupt ends the call within a
// fraction of a second instead of when the work is done.
#pragma once
#include <pybind11/pybind11.h>

#include "core/cancel.h"

namespace pvpy {

namespace py = pybind11;

// The GIL released for library work that a signal may interrupt; declare it where a gil_scoped_release stood.
class ReleasedCall {
public:
    ReleasedCall();
    ~ReleasedCall();
    ReleasedCall(const ReleasedCall&) = delete;
    ReleasedCall& operator=(const ReleasedCall&) = delete;

private:
    // Runs with the GIL held, around the rest: drops an interruption a failed call left behind, and re-arms Python's
    // SIGINT flag when the library swallowed one (a call that ended normally after its poll said stop).
    struct Settle {
        Settle();
        ~Settle();
    } settle_;
    py::gil_scoped_release release_;
    pv::CancelScope cancel_;
};

// Registers the translation that turns an interrupted call (pv::Cancelled, or any pv::Error that a reader made of
// it) back into the exception the signal handler raised. Call after registering pvcast.Error.
void defineInterrupts(py::module_& m);

}  // namespace pvpy
