#include "analysis/analyze.h"

#include <cmath>
#include <functional>

#include "analysis/error.h"
#include "analysis/load.h"
#include "analysis/summary.h"
#include "shakebox/version.h"
#include "traj/layout.h"
#include "traj/reader.h"

namespace shakebox::analysis {

Measurement parseMeasurement(const std::string& name) {
  if (name == "field") return Measurement::Field;
  if (name == "flux") return Measurement::Flux;
  if (name == "intruder") return Measurement::Intruder;
  if (name == "ring") return Measurement::Ring;
  if (name == "ramp") return Measurement::Ramp;
  if (name == "fields") return Measurement::Fields;
  throw Error("unknown measurement '" + name +
              "': allowed are field, flux, intruder, ring, ramp, fields");
}

const char* measurementName(Measurement m) {
  switch (m) {
    case Measurement::Field:
      return "field";
    case Measurement::Flux:
      return "flux";
    case Measurement::Intruder:
      return "intruder";
    case Measurement::Ring:
      return "ring";
    case Measurement::Ramp:
      return "ramp";
    case Measurement::Fields:
      return "fields";
  }
  return "?";
}

namespace {

// Opens a trajectory with a message that says what the file is not.
traj::Reader openTrajectory(const std::string& path, const char* role) {
  try {
    return traj::Reader(path);
  } catch (const traj::Error& e) {
    throw Error(std::string("cannot read the ") + role + " trajectory: " + e.what());
  }
}

class Runner {
 public:
  Runner(const AnalysisOptions& options, AnalysisResults& results)
      : options_(options), results_(results) {}

  bool wanted(Measurement m) const {
    if (m == Measurement::Fields) return required(m);
    return options_.only.empty() || options_.only.count(m) > 0;
  }
  bool required(Measurement m) const {
    return options_.only.count(m) > 0 || (m == Measurement::Ring && !options_.pair_path.empty()) ||
           (m == Measurement::Fields && options_.fields);
  }

  // Runs `body` for a wanted measurement. Missing input (MissingInput, or a
  // traj::Error from reading the file) skips it with a note, or is an error
  // when the measurement was asked for explicitly; any other error (a bad
  // option) is an error, prefixed with the measurement's name.
  void run(Measurement m, const std::function<void()>& body) {
    if (!wanted(m) && !required(m)) return;
    try {
      body();
    } catch (const MissingInput& e) {
      skip(m, e.what());
    } catch (const traj::Error& e) {
      skip(m, e.what());
    } catch (const std::exception& e) {
      throw Error(std::string(measurementName(m)) + ": " + e.what());
    }
  }
  void skip(Measurement m, const std::string& reason) {
    if (required(m)) throw Error(std::string(measurementName(m)) + ": " + reason);
    if (wanted(m))
      results_.notes.push_back(std::string(measurementName(m)) + " skipped: " + reason);
  }

 private:
  const AnalysisOptions& options_;
  AnalysisResults& results_;
};

double meanGrainRadius(const std::vector<double>& radius,
                       const std::vector<std::int32_t>& species) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    if (species[i] != static_cast<std::int32_t>(traj::Species::Grain)) continue;
    sum += radius[i];
    ++n;
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

}  // namespace

AnalysisResults analyzeTrajectory(const std::string& path, const AnalysisOptions& options) {
  AnalysisResults r;
  r.source = path;
  r.creator = std::string("shakebox ") + kVersion + " (" + kGitVersion + ")";
  const traj::Reader reader = openTrajectory(path, "input");
  r.source_config_toml = reader.configToml();
  r.source_seed = reader.seed();
  r.box_width_cm = reader.boxWidth_cm();
  for (std::int32_t s : reader.species()) {
    if (s == static_cast<std::int32_t>(traj::Species::Grain)) ++r.grains;
  }
  const traj::FileState& state = reader.fileState();
  if (reader.frameCount() == 0)
    throw Error(
        path + ": no complete frame to analyse" +
        (state.cut_short ? " (the file is " + traj::cutShortText(state) + ")" : std::string()));
  if (!state.closed_by_writer || state.cut_short)
    r.warnings.push_back(path + ": " +
                         (state.cut_short ? "cut short (power cut? partial copy?)"
                                          : "its writer never closed it (run killed?)") +
                         "; analysed its " + std::to_string(reader.frameCount()) +
                         " complete frames of " + std::to_string(state.frames_recorded) +
                         " recorded");
  const std::size_t intruder = intruderIndex(reader, r.warnings);
  r.has_intruder_particle = intruder != kNoIntruder;
  Runner runner(options, r);

  // Strobe frames and the window (shared by field, flux, ring and ramp).
  StrobeSeries strobes;
  bool have_strobes = false;
  std::string strobe_problem;
  try {
    strobes = loadStrobes(reader, options.strobe_offset, r.warnings);
    validate(strobes);
    r.window = chooseWindow(strobes, options.first_period, options.periods, r.warnings);
    have_strobes = true;
  } catch (const MissingInput& e) {
    strobe_problem = e.what();
  } catch (const traj::Error& e) {
    strobe_problem = e.what();
  }

  SurfaceHeight surface;
  if (have_strobes) {
    if (options.surface_cm > 0.0) {
      surface.mean_cm = options.surface_cm;
      surface.given = true;
      surface.column_cm = 0.0;
      surface.definition = "given by the user (--surface-cm)";
    } else {
      surface = surfaceHeight(strobes, r.window, options.surface);
    }
  }

  if (!have_strobes) {
    for (Measurement m :
         {Measurement::Field, Measurement::Flux, Measurement::Ramp, Measurement::Fields}) {
      runner.skip(m, strobe_problem);
    }
  } else {
    runner.run(Measurement::Fields, [&] {
      // One strobe frame per period of the window: the phase-locked average.
      std::vector<std::size_t> frames;
      for (std::size_t p = 0; p < r.window.periods; ++p)
        frames.push_back(strobes.frame[r.window.first_period + p]);
      r.fields = continuumFields(reader, frames, options.fields_options, r.warnings);
      r.has_fields = true;
    });
    runner.run(Measurement::Field, [&] {
      FieldOptions fo = options.field;
      fo.include_intruder = options.include_intruder;
      if (!(fo.height_cm > 0.0)) {
        if (!(surface.mean_cm > 0.0)) throw MissingInput("no grains: the surface height is 0");
        fo.height_cm = fo.cell_cm * std::ceil(surface.mean_cm / fo.cell_cm - 1e-9);
      }
      r.velocity_field = velocityField(strobes, r.window, fo);
      r.has_velocity_field = true;
    });
    runner.run(Measurement::Flux, [&] {
      FluxOptions fo = options.flux;
      fo.include_intruder = options.include_intruder;
      r.flux = fluxProfile(strobes, r.window, fo, surface);
      r.has_flux = true;
      if (!r.flux.has_stderr) {
        r.warnings.push_back("flux: " + std::to_string(r.window.periods) +
                             " period(s) in the window: no block standard error");
      }
    });
    if (!hasFrequencyRamp(strobes)) {
      runner.skip(Measurement::Ramp, strobes.frequency_hz.empty()
                                         ? std::string("no ") + traj::path::kDriveFrequency
                                         : format("the drive frequency is constant (%.6g Hz): "
                                                  "no ramp",
                                                  strobes.frequency_hz.front()));
    } else {
      runner.run(Measurement::Ramp, [&] {
        RampOptions ro = options.ramp;
        ro.include_intruder = options.include_intruder;
        ro.centre_half_width_cm = options.flux.centre_half_width_cm;
        if (!(ro.plane_cm > 0.0)) {
          Window all = r.window;
          all.first_period = 0;
          all.periods = strobes.periods();
          const SurfaceHeight whole_run = surfaceHeight(strobes, all, options.surface);
          ro.plane_cm = options.ramp_plane_fraction * whole_run.mean_cm;
        }
        r.ramp = rampAnalysis(strobes, ro);
        r.has_ramp = true;
        for (const auto* t : {&r.ramp.rising, &r.ramp.falling}) {
          if (!t->found) {
            r.warnings.push_back(std::string("ramp: no transition found on the ") +
                                 (t == &r.ramp.rising ? "rising" : "falling") + " branch (" +
                                 std::to_string(t->periods) + " periods)");
          }
        }
      });
    }
  }

  if (intruder == kNoIntruder) {
    runner.skip(Measurement::Intruder, "no intruder (no particle of species 1)");
    runner.skip(Measurement::Ring, "no intruder (no particle of species 1)");
    return r;
  }

  runner.run(Measurement::Intruder, [&] {
    IntruderResult in = loadIntruderHeight(reader, intruder, r.warnings);
    if (in.time_s.empty()) throw MissingInput("the intruder height series is empty");
    in.threshold_cm = options.intruder.threshold_cm > 0.0
                          ? options.intruder.threshold_cm
                          : 4.0 * meanGrainRadius(reader.radius_cm(), reader.species());
    analyseIntruderHeight(in, options.intruder);
    r.intruder = std::move(in);
    r.has_intruder = true;
  });

  if (!reader.has(std::string(traj::path::kForce) + "/value")) {
    runner.skip(Measurement::Ring,
                std::string("no ") + traj::path::kForce + " (run with output.forces = true)");
    return r;
  }
  if (!have_strobes) {
    runner.skip(Measurement::Ring, strobe_problem);
    return r;
  }
  runner.run(Measurement::Ring, [&] {
    // Every frame of the window: from strobe frame first_period up to (not
    // including) strobe frame first_period + periods.
    const std::size_t first = strobes.frame[r.window.first_period];
    const std::size_t end = strobes.frame[r.window.first_period + r.window.periods];
    const auto centres = intruderBoxPositions(reader, intruder, first, end);
    const std::vector<RingSample> samples =
        loadRingSamples(reader, first, end, centres, options.ring);
    r.force_ring = summariseRing(samples, options.ring);
    if (r.force_ring.whole.frames == 0) throw MissingInput("no grain ever lies in the ring");
    if (!options.pair_path.empty()) {
      const traj::Reader pair = openTrajectory(options.pair_path, "paired (--pair)");
      if (pair.framesPerPeriod() != reader.framesPerPeriod()) {
        throw Error("--pair " + options.pair_path + " has " +
                    std::to_string(pair.framesPerPeriod()) + " frames per period, " + path +
                    " has " + std::to_string(reader.framesPerPeriod()));
      }
      if (pair.frameCount() < end) {
        throw Error("--pair " + options.pair_path + " has " + std::to_string(pair.frameCount()) +
                    " frames; the window needs frames up to " + std::to_string(end));
      }
      for (std::size_t f = first; f < end; ++f) {
        const double a = reader.frameTime_s()[f], b = pair.frameTime_s()[f];
        if (std::abs(a - b) > 1e-6 * std::max(1.0, std::abs(a))) {
          throw Error("--pair " + options.pair_path + ": frame " + std::to_string(f) +
                      " is at t = " + std::to_string(b) + " s, in " + path + " at " +
                      std::to_string(a) + " s");
        }
      }
      std::vector<std::string> pair_warnings;
      if (intruderIndex(pair, pair_warnings) != kNoIntruder) {
        r.warnings.push_back("--pair " + options.pair_path +
                             " has an intruder: the comparison is not with a run without one");
      }
      const std::vector<RingSample> pair_samples =
          loadRingSamples(pair, first, end, centres, options.ring);
      addPair(r.force_ring, pair_samples, options.pair_path);
      if (!(r.force_ring.pair_whole.mean_force_dyn > 0.0)) {
        r.warnings.push_back("force ring: the paired run's ring force is 0: no excess computed");
      }
    }
    r.has_force_ring = true;
  });
  return r;
}

}  // namespace shakebox::analysis
