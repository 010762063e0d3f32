// shakebox.Trajectory: an H5MD trajectory read through traj::Reader, frames
// read lazily as numpy arrays (t.position[k], t.position[a:b], ...).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/bindings.h"
#include "python/convert.h"
#include "traj/layout.h"
#include "traj/reader.h"

namespace shakebox::python {

namespace {

using Reader = traj::Reader;
using ReadFrame = void (Reader::*)(std::size_t, std::vector<double>&) const;

struct Quantity {
  const char* name;
  const char* dataset;
  ReadFrame read;
  int width;  // values per particle
  const char* unit;
};

const Quantity kPosition{"position", traj::path::kPosition, &Reader::position_cm, 2, "cm"};
const Quantity kVelocity{"velocity", traj::path::kVelocity, &Reader::velocity_cm_per_s, 2,
                         "cm s-1"};
const Quantity kAngle{"angle", traj::path::kAngle, &Reader::angle_rad, 1, "rad"};
const Quantity kOmega{"omega", traj::path::kOmega, &Reader::omega_rad_per_s, 1, "rad s-1"};
const Quantity kForce{"force", traj::path::kForce, &Reader::force_dyn, 2, "dyn"};

// One per-frame quantity of a trajectory: indexing reads only the frames asked for.
class FrameSeries {
 public:
  FrameSeries(std::shared_ptr<const Reader> reader, const Quantity& q)
      : reader_(std::move(reader)), q_(q) {}

  std::size_t size() const { return reader_->frameCount(); }
  std::vector<py::ssize_t> frameShape() const {
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(reader_->particleCount())};
    if (q_.width > 1) shape.push_back(q_.width);
    return shape;
  }
  py::tuple shape() const {
    py::list s;
    s.append(size());
    for (auto d : frameShape()) s.append(d);
    return py::tuple(s);
  }

  py::array_t<double> frame(py::ssize_t index) const {
    const auto k = resolve(index);
    std::vector<double> values;
    (reader_.get()->*q_.read)(k, values);
    return toArray(values, frameShape());
  }

  py::array_t<double> frames(const std::vector<std::size_t>& indices) const {
    std::vector<py::ssize_t> shape = frameShape();
    shape.insert(shape.begin(), static_cast<py::ssize_t>(indices.size()));
    py::array_t<double> out(shape);
    const std::size_t per_frame = reader_->particleCount() * static_cast<std::size_t>(q_.width);
    double* dst = out.mutable_data();
    std::vector<double> values;
    for (std::size_t i = 0; i < indices.size(); ++i) {
      (reader_.get()->*q_.read)(indices[i], values);
      std::copy(values.begin(), values.end(), dst + i * per_frame);
    }
    return out;
  }

  py::array_t<double> getItem(const py::object& key) const {
    if (py::isinstance<py::slice>(key)) {
      py::ssize_t start = 0, stop = 0, step = 0, length = 0;
      if (!key.cast<py::slice>().compute(static_cast<py::ssize_t>(size()), &start, &stop, &step,
                                         &length))
        throw py::error_already_set();
      std::vector<std::size_t> indices;
      for (py::ssize_t i = 0; i < length; ++i)
        indices.push_back(static_cast<std::size_t>(start + i * step));
      return frames(indices);
    }
    if (py::isinstance<py::int_>(key) || py::hasattr(key, "__index__")) {
      const py::object index = py::module_::import("operator").attr("index")(key);
      return frame(index.cast<py::ssize_t>());
    }
    // A sequence of frame indices (list, numpy array).
    std::vector<std::size_t> indices;
    for (const py::handle& item : py::iter(key)) {
      const py::object index =
          py::module_::import("operator").attr("index")(py::reinterpret_borrow<py::object>(item));
      indices.push_back(resolve(index.cast<py::ssize_t>()));
    }
    return frames(indices);
  }

  std::string repr() const {
    std::string shape;
    for (const auto& d : this->shape())
      shape += (shape.empty() ? "" : ", ") + py::str(d).cast<std::string>();
    return std::string("<shakebox frames '") + q_.name + "' (" + shape + ") " + q_.unit + ">";
  }
  const Quantity& quantity() const { return q_; }

 private:
  std::size_t resolve(py::ssize_t index) const {
    const auto n = static_cast<py::ssize_t>(size());
    const py::ssize_t k = index < 0 ? n + index : index;
    if (k < 0 || k >= n)
      throw py::index_error("frame " + std::to_string(index) + " is out of range: '" +
                            reader_->path() + "' has " + std::to_string(n) + " complete frames");
    return static_cast<std::size_t>(k);
  }

  std::shared_ptr<const Reader> reader_;
  const Quantity& q_;
};

struct ObservableName {
  const char* name;
  const char* path;
};
const ObservableName kObservables[] = {
    {"box_offset", traj::path::kBoxOffset},
    {"box_velocity", traj::path::kBoxVelocity},
    {"drive_phase", traj::path::kDrivePhase},
    {"drive_frequency", traj::path::kDriveFrequency},
    {"intruder_position", traj::path::kIntruderPosition},
    {"intruder_velocity", traj::path::kIntruderVelocity},
    {"kinetic_energy", traj::path::kKineticEnergy},
    {"potential_energy", traj::path::kPotentialEnergy},
    {"energy_audit", traj::path::kEnergyAudit},
};

py::dict seriesDict(const traj::Series& s) {
  py::dict d;
  d["step"] = toArray(s.step);
  d["time"] = toArray(s.time_s);
  if (s.width == 1)
    d["value"] = toArray(s.value);
  else
    d["value"] =
        toArray(s.value, {static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(s.width)});
  d["unit"] = s.unit;
  return d;
}

class PyTrajectory {
 public:
  explicit PyTrajectory(const py::object& path)
      : reader_(std::make_shared<const Reader>(pathFrom(path))) {}
  const Reader& reader() const { return *reader_; }
  FrameSeries series(const Quantity& q) const {
    if (!reader_->has(std::string(q.dataset) + "/value"))
      throw traj::Error(reader_->path() + ": no " + q.dataset +
                        (&q == &kForce ? " (run with output.forces = true)" : ""));
    return FrameSeries(reader_, q);
  }
  py::dict observables() const {
    py::dict d;
    for (const auto& o : kObservables)
      if (reader_->has(std::string(o.path) + "/value"))
        d[o.name] = seriesDict(reader_->observable(o.path));
    return d;
  }

 private:
  std::shared_ptr<const Reader> reader_;
};

py::dict fileStateDict(const traj::FileState& s) {
  return py::dict(py::arg("closed_by_writer") = s.closed_by_writer,
                  py::arg("cut_short") = s.cut_short, py::arg("file_bytes") = s.file_bytes,
                  py::arg("recorded_bytes") = s.recorded_bytes,
                  py::arg("frames_recorded") = s.frames_recorded);
}

}  // namespace

void bindTrajectory(py::module_& m) {
  py::class_<FrameSeries>(m, "FrameSeries",
                          "One per-frame quantity, read lazily: [k] is frame k's array, "
                          "[a:b] (or a list of frames) stacks them along a first axis.")
      .def("__getitem__", &FrameSeries::getItem)
      .def("__len__", &FrameSeries::size)
      .def_property_readonly("shape", &FrameSeries::shape)
      .def_property_readonly("unit", [](const FrameSeries& f) { return f.quantity().unit; })
      .def_property_readonly("name", [](const FrameSeries& f) { return f.quantity().name; })
      .def(
          "__array__",
          [](const FrameSeries& f, const py::object&) {
            return f.getItem(py::slice(0, f.size(), 1));
          },
          py::arg("dtype") = py::none(), "Every frame at once.")
      .def("__repr__", &FrameSeries::repr);

  py::class_<PyTrajectory>(m, "Trajectory", R"(An H5MD trajectory written by shakebox.

Opened as `shakebox inspect` and `analyze` open it: a file its writer never
closed (a killed run) or one cut short reads up to its last complete frame
(see file_state). Per-frame quantities are FrameSeries (lab frame, cgs):
position, velocity, angle, omega, force.)")
      .def(py::init<const py::object&>(), py::arg("path"))
      .def_property_readonly("path", [](const PyTrajectory& t) { return t.reader().path(); })
      .def("__len__", [](const PyTrajectory& t) { return t.reader().frameCount(); })
      .def_property_readonly("n_frames",
                             [](const PyTrajectory& t) { return t.reader().frameCount(); })
      .def_property_readonly("n_particles",
                             [](const PyTrajectory& t) { return t.reader().particleCount(); })
      .def_property_readonly("position", [](const PyTrajectory& t) { return t.series(kPosition); })
      .def_property_readonly("velocity", [](const PyTrajectory& t) { return t.series(kVelocity); })
      .def_property_readonly("angle", [](const PyTrajectory& t) { return t.series(kAngle); })
      .def_property_readonly("omega", [](const PyTrajectory& t) { return t.series(kOmega); })
      .def_property_readonly("force", [](const PyTrajectory& t) { return t.series(kForce); })
      .def_property_readonly(
          "time", [](const PyTrajectory& t) { return toArray(t.reader().frameTime_s()); },
          "Time of each complete frame (s).")
      .def_property_readonly("step",
                             [](const PyTrajectory& t) { return toArray(t.reader().frameStep()); })
      .def_property_readonly("radius",
                             [](const PyTrajectory& t) { return toArray(t.reader().radius_cm()); })
      .def_property_readonly("mass",
                             [](const PyTrajectory& t) { return toArray(t.reader().mass_g()); })
      .def_property_readonly("species",
                             [](const PyTrajectory& t) { return toArray(t.reader().species()); })
      .def_property_readonly("id", [](const PyTrajectory& t) { return toArray(t.reader().id()); })
      .def_property_readonly("box_width_cm",
                             [](const PyTrajectory& t) { return t.reader().boxWidth_cm(); })
      .def_property_readonly("wall_height_cm",
                             [](const PyTrajectory& t) { return t.reader().wallHeight_cm(); })
      .def_property_readonly("frames_per_period",
                             [](const PyTrajectory& t) { return t.reader().framesPerPeriod(); })
      .def_property_readonly("dt", [](const PyTrajectory& t) { return t.reader().dt_s(); })
      .def_property_readonly("seed", [](const PyTrajectory& t) { return t.reader().seed(); })
      .def_property_readonly("build_flags",
                             [](const PyTrajectory& t) { return t.reader().buildFlags(); })
      .def_property_readonly("config_toml",
                             [](const PyTrajectory& t) { return t.reader().configToml(); })
      .def_property_readonly(
          "config", [](const PyTrajectory& t) { return dictFromToml(t.reader().configToml()); },
          "The run's resolved config as a dict ({} for a foreign file).")
      .def_property_readonly("observables", &PyTrajectory::observables,
                             "Every observable present: name -> {step, time, value, unit}.")
      .def(
          "observable",
          [](const PyTrajectory& t, const std::string& name) {
            for (const auto& o : kObservables)
              if (name == o.name) return seriesDict(t.reader().observable(o.path));
            std::string known;
            for (const auto& o : kObservables)
              known += (known.empty() ? "" : ", ") + std::string(o.name);
            throw py::key_error("unknown observable '" + name + "'; known: " + known);
          },
          py::arg("name"))
      .def_property_readonly(
          "file_state", [](const PyTrajectory& t) { return fileStateDict(t.reader().fileState()); })
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](const PyTrajectory&, const py::args&) { return false; })
      .def("__repr__", [](const PyTrajectory& t) {
        return "<shakebox.Trajectory '" + t.reader().path() +
               "': " + std::to_string(t.reader().particleCount()) + " particles, " +
               std::to_string(t.reader().frameCount()) + " frames>";
      });
}

}  // namespace shakebox::python
