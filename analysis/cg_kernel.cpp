#include "analysis/cg_kernel.h"

#include <algorithm>
#include <cmath>

#include "analysis/error.h"
#include "analysis/summary.h"

namespace shakebox::analysis {

namespace {
// The Gaussian is cut at this many widths.
constexpr double kGaussianCutoffWidths = 3.0;
// Lucy support per width: the 2D Lucy kernel's variance per axis is 5c²/56.
const double kLucySupportWidths = std::sqrt(56.0 / 5.0);
}  // namespace

KernelShape parseKernelShape(const std::string& name) {
  if (name == "gauss" || name == "gaussian") return KernelShape::Gaussian;
  if (name == "lucy") return KernelShape::Lucy;
  throw Error("unknown coarse-graining kernel '" + name + "': allowed are gauss, lucy");
}

const char* kernelShapeName(KernelShape shape) {
  return shape == KernelShape::Gaussian ? "gauss" : "lucy";
}

CgKernel::CgKernel(KernelShape shape, double width_cm) : shape_(shape), width_cm_(width_cm) {
  if (!(std::isfinite(width_cm) && width_cm > 0.0))
    throw Error(format("coarse-graining width %g cm: must be a finite number > 0", width_cm));
  if (shape == KernelShape::Gaussian) {
    cutoff_cm_ = kGaussianCutoffWidths * width_cm;
    // ∫ over the disk r < c of exp(−r²/2w²) dA = 2πw² (1 − exp(−c²/2w²)).
    const double inside = 1.0 - std::exp(-0.5 * kGaussianCutoffWidths * kGaussianCutoffWidths);
    norm_per_cm2_ = 1.0 / (2.0 * M_PI * width_cm * width_cm * inside);
  } else {
    cutoff_cm_ = kLucySupportWidths * width_cm;
    // ∫ (1 + 3u)(1 − u)³ dA over u < 1 is πc²/5.
    norm_per_cm2_ = 5.0 / (M_PI * cutoff_cm_ * cutoff_cm_);
  }
}

double CgKernel::operator()(double r2_cm2) const {
  if (!(r2_cm2 < cutoff_cm_ * cutoff_cm_)) return 0.0;
  if (shape_ == KernelShape::Gaussian)
    return norm_per_cm2_ * std::exp(-0.5 * r2_cm2 / (width_cm_ * width_cm_));
  const double u = std::sqrt(r2_cm2) / cutoff_cm_;
  const double rest = 1.0 - u;
  return norm_per_cm2_ * (1.0 + 3.0 * u) * rest * rest * rest;
}

double CgKernel::lineIntegral(double px, double py, double bx, double by) const {
  const double length2 = bx * bx + by * by;
  if (length2 == 0.0) return (*this)(px * px + py * py);
  const double length = std::sqrt(length2);
  // The segment's points s b, s ∈ [0, 1], on the line at distance d from
  // the point p, t along it from the foot of the perpendicular: the
  // distance² |p − s b|² = d² + t², t = s |b| − p·b/|b|.
  const double along = (px * bx + py * by) / length;
  const double d2 = std::max(0.0, px * px + py * py - along * along);
  const double c2 = cutoff_cm_ * cutoff_cm_;
  if (d2 >= c2) return 0.0;
  const double half_chord = std::sqrt(c2 - d2);
  const double t1 = std::max(-along, -half_chord);
  const double t2 = std::min(length - along, half_chord);
  if (!(t1 < t2)) return 0.0;
  return alongLine(d2, t1, t2) / length;
}

double CgKernel::alongLine(double d2, double t1, double t2) const {
  if (shape_ == KernelShape::Gaussian) {
    const double w = width_cm_;
    const double scale = 1.0 / (std::sqrt(2.0) * w);
    return norm_per_cm2_ * std::exp(-0.5 * d2 / (w * w)) * w * std::sqrt(0.5 * M_PI) *
           (std::erf(t2 * scale) - std::erf(t1 * scale));
  }
  // 1 − 6u² + 8u³ − 3u⁴ with u² = (d² + t²)/c², integrated over t: the even
  // powers are polynomials in t; (d² + t²)^{3/2} has the antiderivative
  // (t/8)(2t² + 5d²)√(t² + d²) + (3d⁴/8) asinh(t/d).
  const double c = cutoff_cm_;
  const double d = std::sqrt(d2);
  auto antiderivative = [&](double t) {
    const double t2_ = t * t;
    const double cubed = 0.125 * t * (2.0 * t2_ + 5.0 * d2) * std::sqrt(t2_ + d2) +
                         (d > 0.0 ? 0.375 * d2 * d2 * std::asinh(t / d) : 0.0);
    return t - 6.0 * (d2 * t + t * t2_ / 3.0) / (c * c) + 8.0 * cubed / (c * c * c) -
           3.0 * (d2 * d2 * t + 2.0 / 3.0 * d2 * t * t2_ + 0.2 * t * t2_ * t2_) / (c * c * c * c);
  };
  return norm_per_cm2_ * (antiderivative(t2) - antiderivative(t1));
}

}  // namespace shakebox::analysis
