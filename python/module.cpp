// The compiled part of the Python package `shakebox` (python/shakebox/).
#include <pybind11/pybind11.h>

#include "core/run.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "shakebox/version.h"

PYBIND11_MODULE(_shakebox, m) {
  namespace py = pybind11;
  m.doc() = "shakebox: granular dynamics in a vibrated box (Poeschel & Herrmann 1995)";
  m.attr("__version__") = shakebox::kVersion;
  m.attr("git_version") = shakebox::kGitVersion;
  m.attr("engine_revision") = shakebox::kEngineRevision;
  shakebox::python::registerExceptions(m);
  shakebox::python::bindRun(m);
  shakebox::python::bindTrajectory(m);
  py::module_ analysis = m.def_submodule("analysis", "Measurements of SPEC §5 (C++ analysis)");
  shakebox::python::bindAnalysis(analysis);
}
