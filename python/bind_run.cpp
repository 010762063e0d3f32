// shakebox.run() and shakebox.Simulation: the engine's public run API
// (core/run.h) and a Simulation prepared exactly as `shakebox run` prepares
// its own, for interactive stepping.
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>

#include "core/packing.h"
#include "core/run.h"
#include "python/bindings.h"
#include "python/convert.h"

namespace shakebox::python {

namespace {

// Steps between two looks at Ctrl-C while the GIL is released.
constexpr std::int64_t kStepsBetweenSignalChecks = 1000;

// A Python error raised inside a callback while the GIL was released: kept
// until the engine has returned, then raised.
struct PendingError {
  std::optional<py::error_already_set> error;
  void raiseIfAny() {
    if (error) {
      py::error_already_set e = std::move(*error);
      error.reset();
      throw e;
    }
  }
};

RunRequest runRequest(const py::object& config, const py::object& output,
                      const py::object& overrides, int threads, const py::object& start_from,
                      bool resume) {
  if (threads < 1) throw ConfigError("threads = " + std::to_string(threads) + ": must be >= 1");
  RunRequest request;
  request.config = configFrom(config, overrides);
  request.output_path = pathFrom(output);
  if (!start_from.is_none()) request.from_path = pathFrom(start_from);
  request.threads = threads;
  request.resume = resume;
  return request;
}

py::dict runPy(const py::object& config, const py::object& output, const py::object& overrides,
               int threads, const py::object& start_from, bool resume, const py::object& progress) {
  RunRequest request = runRequest(config, output, overrides, threads, start_from, resume);
  std::atomic<bool> stop{false};
  PendingError pending;
  request.stop = &stop;
  request.progress = [&](const RunProgress& p) {
    const py::gil_scoped_acquire gil;
    if (pending.error) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none())
        progress(py::dict(py::arg("stage") = p.stage, py::arg("time_s") = p.time_s,
                          py::arg("total_s") = p.total_s, py::arg("steps") = p.steps,
                          py::arg("frames") = p.frames));
    } catch (py::error_already_set& e) {
      pending.error = std::move(e);
      stop.store(true);
    }
  };
  RunSummary summary;
  {
    const py::gil_scoped_release released;
    summary = runSimulation(request);
  }
  pending.raiseIfAny();
  py::dict out = summaryDict(summary, request);
  if (!summary.failure.empty()) {
    py::object error = exceptions().run_failure(summary.failure);
    error.attr("summary") = out;
    PyErr_SetObject(exceptions().run_failure.ptr(), error.ptr());
    throw py::error_already_set();
  }
  return out;
}

// A Simulation built, settled and set shaking as runSimulation does it, so
// that its states are those of the CLI's trajectory at the same step.
class PySimulation {
 public:
  PySimulation(const py::object& config, const py::object& overrides, int threads, bool settle_box,
               const py::object& start_from)
      : config_(configFrom(config, overrides)) {
    if (threads < 1) throw ConfigError("threads = " + std::to_string(threads) + ": must be >= 1");
    const bool from = !start_from.is_none();
    system_ = from ? systemFromTrajectory(pathFrom(start_from), config_) : buildSystem(config_);
    if (!from) checkTimeStep(system_, config_);
    sim_ = std::make_unique<Simulation>(system_, simulationOptions(config_, threads));
    sim_->restartClock(DriveSpec{});
    if (!from && settle_box && config_.run.settle_s > 0.0) {
      std::atomic<bool> stop{false};
      PendingError pending;
      auto check = [&](const RunProgress&) {
        const py::gil_scoped_acquire gil;
        if (!pending.error && PyErr_CheckSignals() != 0) {
          pending.error = py::error_already_set();
          stop.store(true);
        }
      };
      {
        const py::gil_scoped_release released;
        settled_ = shakebox::settle(*sim_, config_.run, check, &stop);
      }
      pending.raiseIfAny();
    }
    sim_->restartClock(driveSpec(config_));
    threads_ = threads;
  }

  void step(std::int64_t steps) {
    if (steps < 0) throw py::value_error("step(" + std::to_string(steps) + "): steps must be >= 0");
    std::int64_t left = steps;
    while (left > 0) {
      const std::int64_t now = std::min(left, kStepsBetweenSignalChecks);
      {
        const py::gil_scoped_release released;
        max_overlap_ratio_ = std::max(max_overlap_ratio_, sim_->advance(now));
      }
      left -= now;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
    sim_->checkState();
  }

  std::int64_t advance(double seconds) {
    if (!(seconds >= 0.0) || !std::isfinite(seconds))
      throw py::value_error("advance(" + std::to_string(seconds) +
                            "): seconds must be finite and >= 0");
    const auto steps = static_cast<std::int64_t>(std::llround(seconds / config_.run.dt_s));
    step(steps);
    return steps;
  }

  py::array_t<double> vectors(void (Simulation::*get)(std::vector<double>&) const) const {
    std::vector<double> v;
    ((*sim_).*get)(v);
    return toArray(v, {static_cast<py::ssize_t>(sim_->size()), 2});
  }
  py::array_t<double> scalars(void (Simulation::*get)(std::vector<double>&) const) const {
    std::vector<double> v;
    ((*sim_).*get)(v);
    return toArray(v);
  }

  const Simulation& sim() const { return *sim_; }
  const System& system() const { return system_; }
  const Config& config() const { return config_; }
  const SettleResult& settled() const { return settled_; }
  double maxOverlapRatio() const { return max_overlap_ratio_; }
  int threads() const { return threads_; }

 private:
  Config config_;
  System system_;
  std::unique_ptr<Simulation> sim_;
  SettleResult settled_;
  double max_overlap_ratio_ = 0.0;
  int threads_ = 1;
};

py::dict energiesDict(const Energies& e) {
  return py::dict(py::arg("kinetic_translational_erg") = e.kinetic_translational_erg,
                  py::arg("kinetic_rotational_erg") = e.kinetic_rotational_erg,
                  py::arg("potential_gravitational_erg") = e.potential_gravitational_erg,
                  py::arg("potential_elastic_erg") = e.potential_elastic_erg);
}

}  // namespace

py::dict summaryDict(const RunSummary& s, const RunRequest& request) {
  py::dict d;
  d["output"] = request.output_path;
  d["threads"] = request.threads;
  d["particles"] = s.particles;
  d["grains"] = s.grains;
  d["walls"] = s.walls;
  d["intruder"] = s.intruder;
  d["settle_steps"] = s.settle_steps;
  d["shake_steps"] = s.shake_steps;
  d["shaken_s"] = static_cast<double>(s.shake_steps) * request.config.run.dt_s;
  d["settle_s"] = s.settle_s;
  d["settled"] = s.settled;
  d["settle_ke_per_grain_erg"] = s.settle_ke_per_grain_erg;
  d["frames"] = s.frames;
  d["neighbor_builds"] = s.neighbor_builds;
  d["max_overlap_ratio"] = s.max_overlap_ratio;
  d["wall_seconds"] = s.wall_seconds;
  d["energy_change_erg"] = s.energy_change_erg;
  d["wall_work_erg"] = s.wall_work_erg;
  d["dissipated_erg"] = s.dissipated_erg;
  d["balance_error_erg"] = s.balance_error_erg;
  d["relative_balance_error"] = s.relativeBalanceError();
  d["resumed_at_step"] = s.resumed_at_step;
  d["already_complete"] = s.already_complete;
  d["resume_note"] = s.resume_note;
  d["checkpoints"] = s.checkpoints;
  d["interrupted"] = s.interrupted;
  d["failure"] = s.failure;
  return d;
}

void bindRun(py::module_& m) {
  m.def("run", &runPy, py::arg("config"), py::arg("output"), py::arg("overrides") = py::dict(),
        py::arg("threads") = 1, py::kw_only(), py::arg("start_from") = py::none(),
        py::arg("resume") = false, py::arg("progress") = py::none(),
        R"(Simulates one scenario and writes its H5MD trajectory, as `shakebox run` does.

config: a TOML path or a dict of sections ({"box": {"frequency_hz": 3.0}}).
output: trajectory path. overrides: {"section.key": value}, as --set.
threads: force-loop threads (results do not depend on it).
start_from: a trajectory whose last frame is the initial state (--from).
resume: continue from OUTPUT.checkpoint (--resume).
progress: called about every 1000 steps with a dict (stage, time_s, total_s,
steps, frames).

Returns the run summary as a dict (the keys of `shakebox run --json`).
Raises ConfigError / TrajectoryError for bad input (the CLI's exit 2, same
message), RunFailure when the run went wrong (exit 3; .summary holds the
summary), KeyboardInterrupt on Ctrl-C (the trajectory is closed and readable).)");

  py::class_<PySimulation>(m, "Simulation", R"(A run's engine, stepped from Python.

Built, settled and set shaking exactly as `shakebox run` does: after
step(n), the state is the CLI trajectory's at step n of the shaking, to the
bit. Arrays are copies, in particle id order, lab frame, cgs units.)")
      .def(py::init<const py::object&, const py::object&, int, bool, const py::object&>(),
           py::arg("config"), py::arg("overrides") = py::dict(), py::arg("threads") = 1,
           py::kw_only(), py::arg("settle") = true, py::arg("start_from") = py::none())
      .def("step", &PySimulation::step, py::arg("n") = 1, "Advances n time steps of dt.")
      .def("advance", &PySimulation::advance, py::arg("seconds"),
           "Advances round(seconds / dt) steps; returns the steps taken.")
      .def_property_readonly(
          "time", [](const PySimulation& s) { return s.sim().time_s(); },
          "Shaking time t (s); 0 when the shaking starts.")
      .def_property_readonly("step_count",
                             [](const PySimulation& s) { return s.sim().stepCount(); })
      .def_property_readonly("dt", [](const PySimulation& s) { return s.config().run.dt_s; })
      .def_property_readonly("threads", &PySimulation::threads)
      .def_property_readonly("n_particles", [](const PySimulation& s) { return s.sim().size(); })
      .def_property_readonly(
          "positions", [](const PySimulation& s) { return s.vectors(&Simulation::positions); },
          "(N, 2) cm, lab frame.")
      .def_property_readonly(
          "velocities", [](const PySimulation& s) { return s.vectors(&Simulation::velocities); },
          "(N, 2) cm/s.")
      .def_property_readonly(
          "contact_forces",
          [](const PySimulation& s) { return s.vectors(&Simulation::contactForces); },
          "(N, 2) dyn: total contact force of the last step (gravity excluded).")
      .def_property_readonly(
          "angles", [](const PySimulation& s) { return s.scalars(&Simulation::angles); },
          "(N,) rad.")
      .def_property_readonly(
          "omegas", [](const PySimulation& s) { return s.scalars(&Simulation::spins); },
          "(N,) rad/s.")
      .def_property_readonly("radii",
                             [](const PySimulation& s) { return toArray(s.system().radius_cm); })
      .def_property_readonly("masses",
                             [](const PySimulation& s) { return toArray(s.system().mass_g); })
      .def_property_readonly(
          "species", [](const PySimulation& s) { return toArray(s.system().species); },
          "(N,) int32: 0 grain, 1 intruder, 2 wall.")
      .def_property_readonly(
          "box_offset",
          [](const PySimulation& s) { return s.sim().drive().offset_cm(s.sim().time_s()); },
          "Height of the box above its rest position (cm): box frame y = lab y - box_offset.")
      .def_property_readonly(
          "box_velocity",
          [](const PySimulation& s) { return s.sim().drive().velocity_cm_per_s(s.sim().time_s()); })
      .def_property_readonly(
          "drive_phase",
          [](const PySimulation& s) { return s.sim().drive().phase_rad(s.sim().time_s()); })
      .def_property_readonly("energies",
                             [](const PySimulation& s) { return energiesDict(s.sim().energies()); })
      .def_property_readonly("max_overlap_ratio", &PySimulation::maxOverlapRatio,
                             "Largest overlap / min radius met by step() so far.")
      .def_property_readonly(
          "settle",
          [](const PySimulation& s) {
            const SettleResult& r = s.settled();
            return py::dict(py::arg("steps") = r.steps, py::arg("time_s") = r.time_s,
                            py::arg("settled") = r.settled,
                            py::arg("ke_per_grain_erg") = r.ke_per_grain_erg);
          },
          "How the settling went (steps 0 when there was none).")
      .def_property_readonly(
          "config", [](const PySimulation& s) { return dictFromToml(toToml(s.config())); },
          "The resolved config (every key) as a dict.")
      .def("__repr__", [](const PySimulation& s) {
        return "<shakebox.Simulation: " + std::to_string(s.sim().size()) +
               " particles, t = " + std::to_string(s.sim().time_s()) + " s>";
      });
}

}  // namespace shakebox::python
