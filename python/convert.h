#pragma once
// Conversions between Python objects and the C++ API's plain types: configs
// given as dicts, overrides, numpy arrays, and the module's exceptions.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/config.h"

namespace shakebox::python {

namespace py = pybind11;

// A config as the CLI reads it: `config` is a TOML path (str or os.PathLike)
// or a dict of sections ({"box": {"frequency_hz": 3.0}, ...}); `overrides`
// maps "section.key" to a value, applied after it as `--set` would.
// Throws ConfigError with the CLI's messages.
Config configFrom(const py::object& config, const py::object& overrides);

// A dict {section: {key: value}} as TOML text; throws ConfigError naming the
// entry whose value TOML cannot hold.
std::string tomlFromDict(const py::dict& sections);
// TOML text (a trajectory's stored config) as a dict, through tomllib.
py::dict dictFromToml(const std::string& text);

// str or os.PathLike as a path string.
std::string pathFrom(const py::object& path);

// Copies into a new numpy array of the given shape (its size must match).
template <class T>
py::array_t<T> toArray(const std::vector<T>& values, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}
template <class T>
py::array_t<T> toArray(const std::vector<T>& values) {
  return toArray(values, {static_cast<py::ssize_t>(values.size())});
}

// The module's exception classes (created in module.cpp), and the
// translator that maps ConfigError, traj::Error, analysis::Error and
// RunFailure onto them with the C++ message unchanged.
struct Exceptions {
  py::object error, config_error, trajectory_error, analysis_error, run_failure;
};
const Exceptions& exceptions();
void registerExceptions(py::module_& m);

}  // namespace shakebox::python
