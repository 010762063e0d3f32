#pragma once
// The parts of the module, each adding its functions and classes.
#include <pybind11/pybind11.h>

#include "core/run.h"

namespace shakebox::python {

namespace py = pybind11;

void bindRun(py::module_& m);
void bindTrajectory(py::module_& m);
void bindAnalysis(py::module_& m);

// The run summary as `shakebox run --json` writes it (the same keys).
py::dict summaryDict(const RunSummary& summary, const RunRequest& request);

}  // namespace shakebox::python
