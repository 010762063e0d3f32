#pragma once
// The driver behind `shakebox analyze`: opens a trajectory, runs every
// measurement of SPEC §5 whose inputs the file holds, and collects the
// results, notes (measurements skipped and why) and warnings (results on less
// data than asked).
#include <cstddef>
#include <set>
#include <string>

#include "analysis/fields.h"
#include "analysis/flux.h"
#include "analysis/force_ring.h"
#include "analysis/intruder.h"
#include "analysis/ramp.h"
#include "analysis/results.h"
#include "analysis/velocity_field.h"

namespace shakebox::analysis {

enum class Measurement { Field, Flux, Intruder, Ring, Ramp, Fields };

// "field", "flux", "intruder", "ring", "ramp", "fields" (the coarse-grained
// continuum fields); throws analysis::Error otherwise.
Measurement parseMeasurement(const std::string& name);
const char* measurementName(Measurement m);

struct AnalysisOptions {
  std::size_t strobe_offset = 0;  // frame offset of the strobe phase, < frames per period
  std::size_t first_period = 20;  // transient skipped (the paper)
  std::size_t periods = 50;       // periods averaged (the paper)
  bool include_intruder = false;  // the intruder counts in the field and the flux
  FieldOptions field;             // height_cm = 0: cell * ceil(surface / cell)
  SurfaceOptions surface;
  double surface_cm = 0.0;  // > 0 fixes the surface instead of measuring it
  FluxOptions flux;
  IntruderOptions intruder;  // threshold_cm = 0: two mean grain diameters
  RingOptions ring;
  RampOptions ramp;  // plane_cm = 0: ramp_plane_fraction * surface (all strobes)
  double ramp_plane_fraction = 0.5;
  std::string pair_path;  // run without the intruder, for the force ring
  // The coarse-grained fields (--fields) over the window's strobe frames:
  // only when asked for (here or in `only`), being the slowest.
  bool fields = false;
  FieldsOptions fields_options;
  // Measurements explicitly asked for: each must be possible (else an error
  // names what is missing). Empty: everything the file allows, the rest noted.
  std::set<Measurement> only;
};

AnalysisResults analyzeTrajectory(const std::string& path, const AnalysisOptions& options);

}  // namespace shakebox::analysis
