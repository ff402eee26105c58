// The poll behind ReleasedCall and the translator that re-raises what Python's signal handler raised.
#include "py_interrupt.h"

#include <exception>
#include <memory>

#include "core/error.h"

namespace pvpy {

namespace {

// The exception the handler raised during this thread's call, held until the call's C++ exception reaches the
// translator (a reader may have wrapped pv::Cancelled into an Error of its own by then).
thread_local std::unique_ptr<py::error_already_set> pending;

bool signalled() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    pending = std::make_unique<py::error_already_set>();  // takes the error out of the interpreter until restored
    return true;
}

}  // namespace

ReleasedCall::Settle::Settle() { pending.reset(); }

ReleasedCall::Settle::~Settle() {
    if (!pending || std::uncaught_exceptions() > 0) return;
    pending.reset();
    PyErr_SetInterrupt();
}

ReleasedCall::ReleasedCall() : cancel_(signalled) {}

ReleasedCall::~ReleasedCall() = default;

void defineInterrupts(py::module_&) {
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const pv::Error&) {
            if (!pending) throw;  // not an interruption: pvcast.Error's own translator
            std::unique_ptr<py::error_already_set> e = std::move(pending);
            e->restore();
        }
    });
}

}  // namespace pvpy
