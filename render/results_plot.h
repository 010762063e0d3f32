#pragma once
// The one adapter from analysis results to plot series, shared by `shakebox
// render plot` (app/cmd_render.cpp) and the paper's figures
// (figures/draw.cpp): which arrays make a curve, its error bars, and the
// marks that belong to it. Colours and line widths stay with the caller,
// except where a mark's style is part of what it says.
#include <string>

#include "analysis/results.h"
#include "render/plot.h"

namespace shakebox::render {

// Φ(D) of a flux profile against the height D (particles per period), with
// its standard errors where the profile has them. The reference stays valid
// until the next series is added to `ax`.
Series& addFlux(Axes& ax, const analysis::FluxProfile& flux, const std::string& label);

// The two terms of Φ = j_centre − j_walls (blue dashed, orange dotted) and
// the surface height as a vertical reference line: the detail of a profile
// drawn alone. `scale` multiplies line widths.
void addFluxTerms(Axes& ax, const analysis::FluxProfile& flux, double scale);

// The intruder's height above the floor against time. The reference stays
// valid until the next series is added to `ax`.
Series& addHeight(Axes& ax, const analysis::IntruderResult& intruder, const std::string& label);

// The rise threshold (horizontal, grey dashed) and, where the intruder rose,
// the moment it did (vertical, vermilion dotted). `scale` multiplies widths.
void addRiseMarks(Axes& ax, const analysis::IntruderResult& intruder, double scale);

// `v` with `decimals` digits after the point, for titles and labels.
std::string fixed(double v, int decimals);

}  // namespace shakebox::render
