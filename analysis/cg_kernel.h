#pragma once
// Coarse-graining kernels in two dimensions (Goldhirsch 2010; Weinhart et
// al. 2012): radial weights φ(r), normalised so that ∫ φ dA = 1 over their
// support, and the line integral ∫₀¹ φ(|p − s b|) ds that spreads a
// contact's force along its branch vector.
//
// Both kernels take the same width w: the standard deviation of φ along
// either axis, so that a Gaussian and a Lucy field of the same w are smoothed
// alike.
// - Gaussian: φ ∝ exp(−r²/2w²), cut at r = 3w and normalised over the disk
//   it is cut to (MercuryCG's choice).
// - Lucy: φ = 5/(π c²) (1 + 3u)(1 − u)³, u = r/c, with support c = √(56/5) w
//   ≈ 3.35 w (its variance per axis is 5c²/56). Smooth (C²) at its edge.
// The line integrals are computed in closed form (error functions; a
// polynomial and the antiderivative of (d² + t²)^{3/2}), exact to rounding.
#include <string>

namespace shakebox::analysis {

enum class KernelShape { Gaussian, Lucy };

// "gauss" or "lucy"; throws analysis::Error naming the allowed values.
KernelShape parseKernelShape(const std::string& name);
const char* kernelShapeName(KernelShape shape);

class CgKernel {
 public:
  // Throws analysis::Error for a width that is not finite and > 0.
  CgKernel(KernelShape shape, double width_cm);

  KernelShape shape() const { return shape_; }
  double width_cm() const { return width_cm_; }
  // φ = 0 at and beyond this distance.
  double cutoff_cm() const { return cutoff_cm_; }

  // φ at squared distance r² (cm²), in cm⁻².
  double operator()(double r2_cm2) const;
  // ∫₀¹ φ(|p − s b|) ds in cm⁻²: the weight at the point p (relative to the
  // segment's start) of the segment from its start to start + b. A zero b
  // gives φ(|p|).
  double lineIntegral(double px_cm, double py_cm, double bx_cm, double by_cm) const;

 private:
  // ∫ φ along the line at distance d from the point, over t ∈ [t1, t2] (cm
  // along the line from the foot of the perpendicular), in cm⁻¹.
  double alongLine(double d2_cm2, double t1_cm, double t2_cm) const;

  KernelShape shape_;
  double width_cm_, cutoff_cm_;
  double norm_per_cm2_;  // φ(0) for the Lucy kernel; the Gaussian's prefactor
};

}  // namespace shakebox::analysis
