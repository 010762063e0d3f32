// Simulation::touchingPairs: the pairs of a force evaluation, evaluated
// again. Summed over each particle's pairs in list order they must give the
// contact forces the step itself summed, to the last bit, on one thread or
// two, one step at a time or in flight; and calling it changes nothing.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/packing.h"
#include "core/run.h"
#include "core/simulation.h"
#include "traj/reader.h"

namespace shakebox {
namespace {

// 150 grains and an intruder falling from their lattice into a shaken 20 cm
// box: contacts with the floor, the side walls and each other.
constexpr const char* kBox =
    "[box]\nwidth_cm = 20.0\namplitude_cm = 1.5\nfrequency_hz = 5.0\n[grains]\ncount = 150\n"
    "[intruder]\nradius_cm = 3.0\n[run]\nmax_overlap_ratio = 0.9\n";

// Σ over the pairs, in their order, of the force on each side, by id.
std::vector<double> sumByParticle(const std::vector<PairContact>& pairs, std::size_t n) {
  std::vector<double> sum(2 * n, 0.0);
  for (const PairContact& c : pairs) {
    const double d = std::sqrt(c.branch_x_cm * c.branch_x_cm + c.branch_y_cm * c.branch_y_cm);
    const double nx = c.branch_x_cm / d, ny = c.branch_y_cm / d;
    const double fx = c.normal_dyn * nx + c.shear_dyn * -ny;
    const double fy = c.normal_dyn * ny + c.shear_dyn * nx;
    sum[2 * c.id_i] += fx;
    sum[2 * c.id_i + 1] += fy;
    sum[2 * c.id_j] -= fx;
    sum[2 * c.id_j + 1] -= fy;
  }
  return sum;
}

Simulation makeSimulation(int threads, int in_flight) {
  const Config c = parseConfig(kBox, "contacts.toml");
  SimulationOptions o = simulationOptions(c, threads);
  o.steps_in_flight_per_thread = in_flight;
  o.steps_in_flight_from_grains = 1;  // this small box too
  return Simulation(buildSystem(c), o);
}

void expectSameBits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k], &b[k], sizeof(double)) != 0) ++differ;
  EXPECT_EQ(differ, 0u) << what;
}

TEST(TouchingPairs, SumToTheStepsContactForcesBitForBit) {
  for (int threads : {1, 2})
    for (int in_flight : {1, 4}) {
      Simulation sim = makeSimulation(threads, in_flight);
      std::vector<PairContact> pairs;
      std::vector<double> forces;
      // Before any step: the constructor's evaluation, at the current state.
      sim.touchingPairs(ContactsAt::Current, pairs);
      sim.contactForces(forces);
      expectSameBits(sumByParticle(pairs, sim.size()), forces, "at construction");
      std::size_t touching = 0, wall_pairs = 0;
      // Windows of steps, the last one's pairs taken just before it (as a
      // run does before a frame): falling, landing, settling. The step from
      // 4096 to 4097 re-sorts memory first (and rebuilds the list).
      for (std::int64_t until : {300, 1200, 2500, 4096, 4097, 4200}) {
        const std::int64_t steps = until - sim.stepCount();
        if (steps > 1) sim.advance(steps - 1);
        sim.touchingPairs(ContactsAt::NextStep, pairs);
        sim.advance(1);
        sim.contactForces(forces);
        const std::vector<double> sum = sumByParticle(pairs, sim.size());
        if (until == 4097) {
          // The re-sort changes each particle's order of adding (not the
          // pairs' forces): the sums agree to rounding.
          for (std::size_t k = 0; k < forces.size(); ++k)
            EXPECT_NEAR(sum[k], forces[k], 1e-9 * (1.0 + std::fabs(forces[k])));
        } else {
          expectSameBits(sum, forces, "after a step");
        }
        touching += pairs.size();
        for (const PairContact& c : pairs) wall_pairs += c.id_j >= sim.system().dynamic;
      }
      EXPECT_GT(touching, 600u);
      EXPECT_GT(wall_pairs, 30u);
    }
}

TEST(TouchingPairs, ChangeNothing) {
  Simulation with = makeSimulation(1, 1), without = makeSimulation(1, 1);
  std::vector<PairContact> pairs;
  for (int k = 0; k < 20; ++k) {
    with.touchingPairs(ContactsAt::NextStep, pairs);
    with.touchingPairs(ContactsAt::Current, pairs);
    with.advance(150);
    without.advance(150);
  }
  std::vector<double> a, b;
  with.positions(a);
  without.positions(b);
  expectSameBits(a, b, "positions");
  with.contactForces(a);
  without.contactForces(b);
  expectSameBits(a, b, "forces");
}

TEST(TouchingPairs, ListOnlyTouchingPairsWithTheirOverlap) {
  Simulation sim = makeSimulation(1, 1);
  sim.advance(3000);
  std::vector<PairContact> pairs;
  sim.touchingPairs(ContactsAt::Current, pairs);
  std::vector<double> xy;
  sim.positions(xy);
  const System& s = sim.system();
  ASSERT_FALSE(pairs.empty());
  for (const PairContact& c : pairs) {
    const double dx = xy[2 * c.id_i] - xy[2 * c.id_j], dy = xy[2 * c.id_i + 1] - xy[2 * c.id_j + 1];
    EXPECT_NEAR(c.branch_x_cm, dx, 1e-12);
    EXPECT_NEAR(c.branch_y_cm, dy, 1e-12);
    const double overlap = s.radius_cm[c.id_i] + s.radius_cm[c.id_j] - std::hypot(dx, dy);
    EXPECT_GT(c.overlap_cm, 0.0);
    EXPECT_NEAR(c.overlap_cm, overlap, 1e-12);
    EXPECT_FALSE(c.id_i >= s.dynamic && c.id_j >= s.dynamic);  // walls never with walls
  }
}

}  // namespace
}  // namespace shakebox

// Through a whole run: the trajectory with output.contacts = true against
// one without.
namespace shakebox {
namespace {

std::string outPath(const std::string& name) {
  return std::string(SHAKEBOX_TEST_OUTPUT_DIR) + "/" + name;
}

RunSummary runWith(const std::string& toml, const std::string& path) {
  RunRequest r;
  r.config = parseConfig(toml, "contacts_run.toml");
  r.output_path = path;
  const RunSummary s = runSimulation(r);
  EXPECT_TRUE(s.failure.empty()) << s.failure;
  return s;
}

// Every dataset of a file by path (raw bytes, with its type and shape).
struct Dataset {
  std::vector<hsize_t> dims;
  std::size_t type_size = 0;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::vector<unsigned char> bytes;
};
std::map<std::string, Dataset> datasetsOf(const std::string& path) {
  std::map<std::string, Dataset> out;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << path;
  auto visit = [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET) return 0;
    auto& sets = *static_cast<std::map<std::string, Dataset>*>(data);
    const hid_t set = H5Dopen2(root, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(set), type = H5Dget_type(set);
    Dataset d;
    d.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, d.dims.data(), nullptr);
    d.type_size = H5Tget_size(type);
    d.type_class = H5Tget_class(type);
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    if (d.type_class != H5T_STRING || !H5Tis_variable_str(type)) {
      d.bytes.resize(static_cast<std::size_t>(points) * d.type_size);
      if (!d.bytes.empty()) H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.bytes.data());
    }
    H5Tclose(type);
    H5Sclose(space);
    H5Dclose(set);
    sets[std::string("/") + name] = std::move(d);
    return 0;
  };
  H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit, &out, H5O_INFO_BASIC);
  H5Fclose(file);
  return out;
}

constexpr const char* kRun =
    "[box]\nwidth_cm = 20.0\namplitude_cm = 2.0\nfrequency_hz = 2.8\n[grains]\ncount = 150\n"
    "[intruder]\nradius_cm = 3.0\n[run]\nsettle_s = 1.0\nduration_s = 1.5\n"
    "[output]\nframes_per_period = 4\nforces = true\n";

TEST(RunContacts, EverythingElseIsTheSameBytesWithAndWithoutThem) {
  const std::string with = outPath("contacts_with.h5"), without = outPath("contacts_without.h5");
  runWith(std::string(kRun) + "contacts = true\n", with);
  runWith(kRun, without);
  const auto a = datasetsOf(with), b = datasetsOf(without);
  std::size_t compared = 0, contact_sets = 0;
  for (const auto& [name, set] : a) {
    if (name.rfind("/connectivity/", 0) == 0) {
      ++contact_sets;
      continue;
    }
    ASSERT_TRUE(b.count(name)) << name;
    if (name == "/parameters/config") continue;  // says contacts = true
    const Dataset& other = b.at(name);
    EXPECT_EQ(set.dims, other.dims) << name;
    EXPECT_EQ(set.type_class, other.type_class) << name;
    EXPECT_TRUE(set.bytes == other.bytes) << name;
    ++compared;
  }
  EXPECT_EQ(a.size() - contact_sets, b.size());
  EXPECT_GE(compared, 30u);
  EXPECT_EQ(contact_sets,
            8u);  // count/{step,time,value}, pair, normal/shear force, branch, overlap
  const traj::Reader r(with), s(without);
  EXPECT_NE(r.configToml().find("contacts = true"), std::string::npos);
  EXPECT_NE(s.configToml().find("contacts = false"), std::string::npos);
}

TEST(RunContacts, PairForcesSumToTheForcesWritten) {
  // Every frame, from the settled bed's first to the shaken bed's last:
  // Σ over each particle's pairs of ±(F_N n + F_S t) = its contact force,
  // walls included. The sums differ from the engine's in their order only
  // (the file's pairs are sorted by id): rounding, 1e-12 of the largest force.
  const std::string path = outPath("contacts_sums.h5");
  runWith(std::string(kRun) + "contacts = true\n", path);
  const traj::Reader r(path);
  ASSERT_TRUE(r.hasContacts());
  ASSERT_GT(r.frameCount(), 5u);
  const std::size_t n = r.particleCount();
  traj::Contacts c;
  std::vector<double> force;
  std::size_t walls = 0;
  std::size_t dynamic = 0;
  for (std::int32_t s : r.species()) dynamic += s != 2;
  for (std::size_t f = 0; f < r.frameCount(); ++f) {
    r.contacts(f, c);
    r.force_dyn(f, force);
    // The disk check's estimate: at most 3 pairs a particle.
    ASSERT_LE(c.size(), 3 * dynamic) << "frame " << f;
    std::vector<double> sum(2 * n, 0.0);
    double largest = 0.0;
    for (double v : force) largest = std::max(largest, std::fabs(v));
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double bx = c.branch_cm[2 * k], by = c.branch_cm[2 * k + 1];
      const double d = std::sqrt(bx * bx + by * by), nx = bx / d, ny = by / d;
      const double fx = c.normal_dyn[k] * nx - c.shear_dyn[k] * ny;
      const double fy = c.normal_dyn[k] * ny + c.shear_dyn[k] * nx;
      const auto i = static_cast<std::size_t>(c.pair[2 * k]),
                 j = static_cast<std::size_t>(c.pair[2 * k + 1]);
      ASSERT_LT(i, j);
      if (k > 0) {
        const bool ordered =
            c.pair[2 * k - 2] < c.pair[2 * k] ||
            (c.pair[2 * k - 2] == c.pair[2 * k] && c.pair[2 * k - 1] < c.pair[2 * k + 1]);
        ASSERT_TRUE(ordered) << "frame " << f << ", contact " << k;
      }
      walls += r.species()[j] == 2;
      sum[2 * i] += fx;
      sum[2 * i + 1] += fy;
      sum[2 * j] -= fx;
      sum[2 * j + 1] -= fy;
    }
    for (std::size_t k = 0; k < sum.size(); ++k)
      ASSERT_NEAR(sum[k], force[k], 1e-12 * largest) << "frame " << f << ", value " << k;
  }
  EXPECT_GT(walls, 100u);
}

}  // namespace
}  // namespace shakebox
