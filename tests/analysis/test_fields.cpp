// The coarse-grained fields on a real bed: a packing settled by the engine
// (`shakebox run`, box at rest, contacts recorded), coarse-grained from its
// trajectory. At rest the kinetic stress vanishes, and the contact stress
// carries the weight: σ_yy summed across the width at a height is the
// weight above it less what the side walls carry above it (exactly, at the
// kernel's resolution: ∂_y σ_yy + ∂_x σ_yx = −ρ g).
#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/fields.h"
#include "analysis/results_io.h"
#include "tests/analysis/described.h"
#include "tests/common/command.h"
#include "traj/reader.h"

namespace shakebox::analysis {
namespace {

using shakebox::testing::outputDir;
using shakebox::testing::runCommand;
using shakebox::testing::shakebox;

constexpr double kG = 981.0;

// Files of their own for each test: ctest runs the tests side by side.
std::string testFile(const std::string& stem, const char* extension) {
  return outputDir() + "/" + stem + "_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + extension;
}

// 150 grains settled in a 20 cm box at rest, three frames 0.1 s apart.
const std::string& settledBed() {
  static const std::string path = [] {
    const std::string config = testFile("fields_bed", ".toml");
    std::ofstream(config) << "[box]\nwidth_cm = 20.0\namplitude_cm = 0.0\n[grains]\ncount = 150\n"
                             "[run]\nsettle_s = 4.0\nduration_s = 0.2\n"
                             "[output]\nframe_interval_s = 0.1\nforces = true\ncontacts = true\n";
    const std::string out = testFile("fields_bed", ".h5");
    const auto r = runCommand(shakebox() + " run " + config + " -o " + out + " -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  }();
  return path;
}

struct Bed {
  traj::Reader reader;
  CgFrame frame;
  double weight_dyn = 0.0;
  // What the side walls carry: the vertical force the grains exert on the
  // wall particles above the floor, from the engine's per-particle forces.
  double side_walls_dyn = 0.0, floor_dyn = 0.0;
  explicit Bed(const std::string& path) : reader(path) {
    frame = loadCgFrame(reader, 0, 0.0, 0.0);
    for (double m : frame.particles.mass_g) weight_dyn += m * kG;
    std::vector<double> xy, f;
    reader.position_cm(0, xy);
    reader.force_dyn(0, f);
    for (std::size_t p = 0; p < reader.species().size(); ++p) {
      if (reader.species()[p] != 2) continue;
      (xy[2 * p + 1] < 0.0 ? floor_dyn : side_walls_dyn) -= f[2 * p + 1];
    }
  }
};

// ∫ σ_yy dx across a row of fine cells at height y, over the whole box and
// the walls' rows beyond it.
double acrossWidth(const Bed& bed, const CgKernel& kernel, double y) {
  const CgGrid row = makeGrid(-2.0, 22.0, y - 0.005, y + 0.005, 0.01);
  const CgSums s = coarseGrain(bed.frame.particles, bed.frame.contacts, row, kernel);
  double sum = 0.0;
  for (std::size_t c = 0; c < row.cells(); ++c) sum += s.contact_stress_dyn_per_cm[c](1, 1);
  return sum * row.cell_cm;
}

TEST(StaticBed, WallsCarryTheWeightAndContactsAreComplete) {
  const Bed bed(settledBed());
  ASSERT_TRUE(bed.frame.has_contacts);
  EXPECT_GT(bed.frame.contacts.size(), 250u);
  EXPECT_GT(bed.frame.wall_contacts, 20u);
  // At rest the walls carry the whole weight (to the bed's residual motion).
  EXPECT_NEAR(bed.floor_dyn + bed.side_walls_dyn, bed.weight_dyn, 1e-4 * bed.weight_dyn);
  EXPECT_GT(bed.side_walls_dyn, 0.0);
  std::printf("side walls carry %.3f %% of the weight\n",
              100 * bed.side_walls_dyn / bed.weight_dyn);
}

TEST(StaticBed, KineticStressIsNegligible) {
  const Bed bed(settledBed());
  const CgGrid grid = makeGrid(0.0, 20.0, 0.0, 20.0, 1.0);
  const CgFields f = deriveFields(coarseGrain(bed.frame.particles, bed.frame.contacts, grid,
                                              CgKernel(KernelShape::Gaussian, 1.0)),
                                  0.05);
  double kinetic = 0.0, contact = 0.0;
  for (std::size_t c = 0; c < grid.cells(); ++c) {
    kinetic = std::max(kinetic, f.kinetic_stress_dyn_per_cm[c].cwiseAbs().maxCoeff());
    contact = std::max(contact, f.contact_stress_dyn_per_cm[c].cwiseAbs().maxCoeff());
  }
  // Settled to a kinetic energy below 1e-3 erg a grain: v ~ 0.02 cm/s,
  // ρ v² ~ 1e-3 dyn/cm against contact stresses of 1e4.
  EXPECT_GT(contact, 1e3);
  EXPECT_LT(kinetic, 1e-6 * contact) << kinetic << " vs " << contact;
}

TEST(StaticBed, FloorCarriesTheWeightLessTheSideWallsShare) {
  const Bed bed(settledBed());
  // A height between the floor's contact points and the lowest grain
  // centre, with a Lucy kernel narrower than the gap on either side: there
  // σ_yy summed across the width is the weight less what the side walls
  // carry above it, exactly.
  double floor_top = -1e9, lowest = 1e9;
  const CgParticles& p = bed.frame.particles;
  for (const CgContact& c : bed.frame.contacts)
    if (c.j == kCgBoundary && p.x_cm[c.i] > 2.0 && p.x_cm[c.i] < 18.0)
      floor_top = std::max(floor_top, p.y_cm[c.i] - c.by_cm);
  for (std::size_t i = 0; i < p.size(); ++i) lowest = std::min(lowest, p.y_cm[i]);
  ASSERT_LT(floor_top + 0.2, lowest) << "no gap between the floor's contacts and the grains";
  const double support = 0.4 * (lowest - floor_top);
  const double y = 0.5 * (floor_top + lowest);
  // The side walls' share above y, from the contacts (contact points above y).
  double share_above = 0.0, share_all = 0.0;
  for (const CgContact& c : bed.frame.contacts) {
    if (c.j != kCgBoundary) continue;
    const double x = p.x_cm[c.i] - c.bx_cm, contact_y = p.y_cm[c.i] - c.by_cm;
    if (x > 0.5 && x < 19.5) continue;  // floor
    share_all += c.fy_dyn;
    if (contact_y > y) share_above += c.fy_dyn;
  }
  EXPECT_NEAR(share_all, bed.side_walls_dyn, 1e-9 * bed.weight_dyn);
  const double sum =
      acrossWidth(bed, CgKernel(KernelShape::Lucy, support / std::sqrt(56.0 / 5.0)), y);
  std::printf(
      "floor: y = %.3f cm, support %.3f cm: sum %.6g, weight %.6g, side walls %.6g (above y "
      "%.6g)\n",
      y, support, sum, bed.weight_dyn, bed.side_walls_dyn, share_above);
  EXPECT_NEAR(sum, bed.weight_dyn - share_above, 1e-4 * bed.weight_dyn);
  EXPECT_NEAR(sum, bed.weight_dyn - bed.side_walls_dyn, 1e-3 * bed.weight_dyn);
}

// The fraction of a kernel centred `above_cm` over a line that lies above
// it, ∫_{t > −above} ∫ φ dx dt: the marginal ∫ φ dx by the midpoint rule on
// 0.002 cm, summed from the top.
class FractionAbove {
 public:
  explicit FractionAbove(const CgKernel& k) : c_(k.cutoff_cm()) {
    for (double t = c_ - 0.5 * kStep; t > -c_; t -= kStep) {
      double marginal = 0.0;
      for (double x = -c_ + 0.5 * kStep; x < c_; x += kStep) marginal += k(x * x + t * t);
      above_.push_back((above_.empty() ? 0.0 : above_.back()) + marginal * kStep * kStep);
    }
  }
  double operator()(double above_cm) const {
    // Midpoints t > −above: those from the top down to −above.
    const double n = std::floor((c_ + above_cm) / kStep);
    if (n <= 0.0) return 0.0;
    if (n >= static_cast<double>(above_.size())) return above_.back();
    return above_[static_cast<std::size_t>(n) - 1];
  }

 private:
  static constexpr double kStep = 0.002;
  double c_;
  std::vector<double> above_;
};

TEST(StaticBed, VerticalStressGrowsWithDepthAsTheWeightAbove) {
  // At every height y, σ_yy summed across the width is the weight above y
  // less what the walls carry above it, each particle and each wall contact
  // counted by the fraction of its kernel above y: ∫ σ_yy dx =
  // Σ_i m_i g A(y_i − y) − Σ_walls f_y A(y_c − y). The Gaussian of the
  // default width, 1 cm. Tolerance: the bed's residual motion (the walls
  // carry the weight to 1e-4, WallsCarryTheWeight...) and the fine cells'
  // midpoint rule; measured within 6e-5 of the weight.
  const Bed bed(settledBed());
  const CgKernel k(KernelShape::Gaussian, 1.0);
  const CgParticles& p = bed.frame.particles;
  const FractionAbove A(k);
  double previous = 0.0;
  for (double y = 18.0; y >= 1.0; y -= 1.0) {
    double expected = 0.0, weight_above = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      expected += p.mass_g[i] * kG * A(p.y_cm[i] - y);
      if (p.y_cm[i] > y) weight_above += p.mass_g[i] * kG;
    }
    for (const CgContact& ct : bed.frame.contacts)
      if (ct.j == kCgBoundary) expected -= ct.fy_dyn * A(p.y_cm[ct.i] - ct.by_cm - y);
    const double sum = acrossWidth(bed, k, y);
    std::printf("y %5.1f: sum %10.6g  expected %10.6g  (weight above %10.6g)  diff %.2e W\n", y,
                sum, expected, weight_above, (sum - expected) / bed.weight_dyn);
    EXPECT_NEAR(sum, expected, 2e-4 * bed.weight_dyn) << "at y = " << y;
    // It grows with depth down to where the kernel reaches the floor's
    // contacts (2w above them), whose reaction then takes it back.
    if (y >= 2.0) {
      EXPECT_GT(sum, previous) << "at y = " << y;
    }
    previous = sum;
  }
}

}  // namespace
}  // namespace shakebox::analysis

namespace shakebox::analysis {
namespace {

// A shaken box with contacts, analysed with --fields.
const std::string& shakenRun() {
  static const std::string path = [] {
    const std::string config = testFile("fields_shaken", ".toml");
    std::ofstream(config)
        << "[box]\nwidth_cm = 20.0\nfrequency_hz = 2.8\n[grains]\ncount = 150\n"
           "[intruder]\nradius_cm = 3.0\n[run]\nsettle_s = 1.0\nduration_s = 2.2\n"
           "[output]\nframes_per_period = 2\ncontacts = true\n";
    const std::string out = testFile("fields_shaken", ".h5");
    const auto r = runCommand(shakebox() + " run " + config + " -o " + out + " -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return out;
  }();
  return path;
}

std::string unitOf(hid_t file, const char* object) {
  const hid_t set = H5Dopen2(file, object, H5P_DEFAULT);
  if (set < 0) return "<missing>";
  const hid_t attr = H5Aopen(set, "unit", H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  std::string unit;
  if (H5Tis_variable_str(type) > 0) {
    char* text = nullptr;
    H5Aread(attr, type, &text);
    unit = text;
    H5free_memory(text);
  } else {
    unit.resize(H5Tget_size(type));
    H5Aread(attr, type, unit.data());
    unit = unit.c_str();
  }
  H5Tclose(type);
  H5Aclose(attr);
  H5Dclose(set);
  return unit;
}

std::vector<hsize_t> dimsOf(hid_t file, const char* object) {
  const hid_t set = H5Dopen2(file, object, H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(set);
  return dims;
}

TEST(AnalyzeFields, WritesTheFieldsWithUnitsAndShapes) {
  const std::string out = testFile("fields_shaken_analysis", ".h5");
  std::filesystem::remove(out);
  const auto r =
      runCommand(shakebox() + " analyze " + shakenRun() + " -o " + out +
                 " --fields --from-period 1 --periods 4 --csv " + outputDir() + "/fields_csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fields (gauss kernel, width 1 cm, 20 x"), std::string::npos) << r.output;
  const AnalysisResults a = readAnalysis(out);
  ASSERT_TRUE(a.has_fields);
  std::size_t datasets = 0;
  EXPECT_EQ(testing::datasetsWithoutDescription(out, &datasets), std::vector<std::string>{});
  EXPECT_GT(datasets, 40u);  // the fields with contacts and their frames, and the rest
  const ContinuumFields& f = a.fields;
  EXPECT_TRUE(f.has_contacts);
  EXPECT_EQ(f.frame.size(), 4u);
  EXPECT_EQ(f.nx(), 20u);
  EXPECT_DOUBLE_EQ(f.x_cm.front(), 0.5);
  EXPECT_DOUBLE_EQ(f.y_cm.front(), 0.5);
  EXPECT_GT(f.mean_contacts, 200.0);
  // The grid is the box: the kernel's tails beyond the walls and the floor
  // are lost (a grain 1 cm from the floor loses 16 % of its weight there).
  EXPECT_LT(f.mass_in_grid_g, f.material_mass_g);
  EXPECT_GT(f.mass_in_grid_g, 0.9 * f.material_mass_g);
  EXPECT_EQ(f.frame_contact_stress_dyn_per_cm.size(), 4 * 4 * f.nx() * f.ny());

  const hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_EQ(unitOf(file, "/fields/x_cm"), "cm");
  EXPECT_EQ(unitOf(file, "/fields/y_cm"), "cm");
  EXPECT_EQ(unitOf(file, "/fields/density"), "g cm-2");
  EXPECT_EQ(unitOf(file, "/fields/contact_stress"), "dyn cm-1");
  EXPECT_EQ(unitOf(file, "/fields/temperature"), "cm2 s-2");
  const hsize_t ny = f.ny(), nx = f.nx();
  EXPECT_EQ(dimsOf(file, "/fields/density"), (std::vector<hsize_t>{ny, nx}));
  EXPECT_EQ(dimsOf(file, "/fields/contact_stress"), (std::vector<hsize_t>{ny, nx, 2, 2}));
  EXPECT_EQ(dimsOf(file, "/fields/frames/contact_stress"), (std::vector<hsize_t>{4, ny, nx, 2, 2}));
  H5Fclose(file);
  EXPECT_TRUE(std::filesystem::exists(outputDir() + "/fields_csv/fields.csv"));
}

TEST(AnalyzeFields, BadOptionsAreErrorsBeforeAnythingIsWritten) {
  const std::string out = testFile("fields_bad", ".h5");
  for (const char* options : {"--kernel tophat", "--width-cm 0", "--width-cm nan", "--cell-cm -1",
                              "--fields-min-density 1.5"}) {
    std::filesystem::remove(out);
    const auto r =
        runCommand(shakebox() + " analyze " + shakenRun() + " -o " + out + " --fields " + options);
    EXPECT_EQ(r.exit_code, 2) << options << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << options;
  }
  // Without contacts in the file: the kinetic fields, and a warning.
  const std::string plain_config = testFile("fields_plain", ".toml");
  std::ofstream(plain_config) << "[box]\nwidth_cm = 16.0\n[grains]\ncount = 60\n"
                                 "[run]\nsettle_s = 0.5\nduration_s = 1.5\n";
  const std::string plain = testFile("fields_plain", ".h5");
  ASSERT_EQ(runCommand(shakebox() + " run " + plain_config + " -o " + plain + " -q").exit_code, 0);
  const auto r = runCommand(shakebox() + " analyze " + plain + " -o " + out +
                            " --fields --from-period 0 --periods 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("output.contacts = true"), std::string::npos) << r.output;
  const AnalysisResults a = readAnalysis(out);
  ASSERT_TRUE(a.has_fields);
  EXPECT_FALSE(a.fields.has_contacts);
  EXPECT_TRUE(a.fields.contact_stress_dyn_per_cm.empty());
}

}  // namespace
}  // namespace shakebox::analysis
