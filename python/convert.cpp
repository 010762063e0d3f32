#include "python/convert.h"

#include <cmath>
#include <cstdint>
#include <sstream>

#include <toml++/toml.h>

#include "analysis/error.h"
#include "core/simulation.h"
#include "files/error.h"
#include "traj/error.h"

namespace shakebox::python {

namespace {

std::string describe(const py::handle& value) {
  return py::str(py::repr(value)).cast<std::string>() + " (" +
         py::str(py::type::of(value).attr("__name__")).cast<std::string>() + ")";
}

// One value of a config entry into `table`; throws when TOML cannot hold it.
void insertValue(toml::table& table, const std::string& key, const py::handle& handle,
                 const std::string& where) {
  const auto value = py::reinterpret_borrow<py::object>(handle);
  if (py::isinstance<py::bool_>(value)) {
    table.insert(key, value.cast<bool>());
  } else if (py::isinstance<py::int_>(value) || py::hasattr(value, "__index__")) {
    table.insert(key, py::int_(value).cast<std::int64_t>());
  } else if (py::isinstance<py::float_>(value)) {
    table.insert(key, value.cast<double>());
  } else if (py::isinstance<py::str>(value)) {
    table.insert(key, value.cast<std::string>());
  } else if (py::hasattr(value, "__fspath__")) {
    table.insert(key, pathFrom(value));
  } else {
    throw ConfigError(where + ": the value " + describe(value) +
                      " is not a bool, int, float or str");
  }
}

// A Python value as the text `--set section.key=VALUE` would take.
std::string overrideText(const py::handle& handle, const std::string& key) {
  const auto value = py::reinterpret_borrow<py::object>(handle);
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value) || py::hasattr(value, "__index__"))
    return py::str(py::int_(value)).cast<std::string>();
  if (py::isinstance<py::float_>(value)) return py::repr(py::float_(value)).cast<std::string>();
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__")) {
    toml::table t;
    t.insert("v", py::isinstance<py::str>(value) ? value.cast<std::string>() : pathFrom(value));
    std::ostringstream out;
    out << t;
    const std::string line = out.str();  // v = '...'
    return line.substr(line.find('=') + 1);
  }
  throw ConfigError("overrides['" + key + "']: the value " + describe(value) +
                    " is not a bool, int, float or str");
}

}  // namespace

std::string pathFrom(const py::object& path) {
  if (py::isinstance<py::str>(path)) return path.cast<std::string>();
  if (py::hasattr(path, "__fspath__")) {
    const py::object text = path.attr("__fspath__")();
    if (py::isinstance<py::str>(text)) return text.cast<std::string>();
  }
  throw py::type_error("expected a path (str or os.PathLike), got " + describe(path));
}

std::string tomlFromDict(const py::dict& sections) {
  toml::table root;
  for (const auto& [name, body] : sections) {
    const std::string section = py::str(name).cast<std::string>();
    if (!py::isinstance<py::dict>(body)) {
      throw ConfigError("<dict>: '" + section + "' must be a section (a dict of keys), got " +
                        describe(body));
    }
    toml::table table;
    for (const auto& [key, value] : body.cast<py::dict>()) {
      const std::string k = py::str(key).cast<std::string>();
      insertValue(table, k, value, "<dict>: [" + section + "] " + k);
    }
    root.insert(section, std::move(table));
  }
  std::ostringstream out;
  out << root;
  return out.str();
}

py::dict dictFromToml(const std::string& text) {
  if (text.empty()) return py::dict();
  return py::module_::import("tomllib").attr("loads")(text).cast<py::dict>();
}

Config configFrom(const py::object& config, const py::object& overrides) {
  std::vector<std::string> sets;
  if (!overrides.is_none()) {
    if (!py::isinstance<py::dict>(overrides))
      throw py::type_error("overrides must be a dict {'section.key': value}, got " +
                           describe(overrides));
    for (const auto& [key, value] : overrides.cast<py::dict>()) {
      const std::string k = py::str(key).cast<std::string>();
      sets.push_back(k + "=" + overrideText(value, k));
    }
  }
  if (py::isinstance<py::dict>(config))
    return parseConfig(tomlFromDict(config.cast<py::dict>()), "<dict>", sets);
  return loadConfig(pathFrom(config), sets);
}

namespace {

Exceptions& store() {
  static Exceptions* e = new Exceptions();  // lives as long as the interpreter
  return *e;
}

py::object newException(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string qualified = std::string("shakebox.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  py::object object = py::reinterpret_steal<py::object>(type);
  m.attr(name) = object;
  return object;
}

}  // namespace

const Exceptions& exceptions() {
  return store();
}

void registerExceptions(py::module_& m) {
  Exceptions& e = store();
  const py::object builtins = py::module_::import("builtins");
  e.error = newException(m, "Error", py::make_tuple(builtins.attr("Exception")),
                         "Base class of shakebox's errors.");
  e.config_error =
      newException(m, "ConfigError", py::make_tuple(e.error, builtins.attr("ValueError")),
                   "Bad input: a config key, value or file (the CLI exits 2 on it).");
  e.trajectory_error =
      newException(m, "TrajectoryError", py::make_tuple(e.error, builtins.attr("OSError")),
                   "A trajectory that cannot be read or written (the CLI exits 2 on it).");
  e.analysis_error =
      newException(m, "AnalysisError", py::make_tuple(e.error, builtins.attr("ValueError")),
                   "An analysis that cannot be made: bad options or missing input.");
  e.run_failure =
      newException(m, "RunFailure", py::make_tuple(e.error, builtins.attr("RuntimeError")),
                   "A run that went physically wrong (NaN, runaway overlap, escaped grain); "
                   "the CLI exits 3 on it. `summary` holds the run summary when there is one.");
  py::register_exception_translator([](std::exception_ptr p) {
    const Exceptions& x = exceptions();
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& err) {
      PyErr_SetString(x.config_error.ptr(), err.what());
    } catch (const traj::Error& err) {
      PyErr_SetString(x.trajectory_error.ptr(), err.what());
    } catch (const files::Error& err) {
      // An output that is an input, or that another process writes.
      PyErr_SetString(x.trajectory_error.ptr(), err.what());
    } catch (const analysis::Error& err) {
      PyErr_SetString(x.analysis_error.ptr(), err.what());
    } catch (const RunFailure& err) {
      PyErr_SetString(x.run_failure.ptr(), err.what());
    }
  });
}

}  // namespace shakebox::python
