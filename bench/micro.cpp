// Micro-benchmarks of the engine's kernels (Google Benchmark): the pair
// kernel, the neighbour rebuild, the Gear predictor and corrector, and a whole
// step, on the paper's packing (950 grains, walls, R1 = 4 cm intruder).
// Counters are per particle (or pair) per second.
#include <benchmark/benchmark.h>

#include "core/config.h"
#include "core/contact.h"
#include "core/cpu.h"
#include "core/fpu.h"
#include "core/gear.h"
#include "core/memory_order.h"
#include "core/neighbor.h"
#include "core/packing.h"
#include "core/pair_kernel.h"
#include "core/rng.h"
#include "core/run.h"
#include "core/simulation.h"

namespace shakebox {
namespace {

// A settled paper packing, made once.
const System& paperPacking() {
  static const System settled = [] {
    Config c;
    c.intruder.radius_cm = 4.0;
    System s = buildSystem(c);
    Simulation sim(s, simulationOptions(c, 1));
    sim.restartClock(DriveSpec{});
    c.run.settle_s = 3.0;
    settle(sim, c.run, {});
    return sim.currentSystem();
  }();
  return settled;
}

// 1 for the wall particles, as the engine marks them for its pair list.
std::vector<std::uint8_t> wallsFixed(const System& s) {
  std::vector<std::uint8_t> fixed(s.size(), 0);
  for (std::size_t p = s.dynamic; p < s.size(); ++p) fixed[p] = 1;
  return fixed;
}

void BM_PairKernel(benchmark::State& state) {
  const ContactLaw law;
  // Touching: d = 1.903 cm against R_a + R_b = 1.95 cm (the pair of earlier
  // versions, at x = 1.95 cm, was 0.003 cm apart and timed the rejection).
  ContactBody a{0.0, 0.0, 3.0, -2.0, 1.0, 1.0}, b{1.90, 0.1, -1.0, 0.5, -2.0, 0.95};
  for (auto _ : state) {
    // The inputs as if changed each time: with constant ones the compiler
    // computes the force once, outside the loop, and the loop times nothing.
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
    ContactForce f = contactForce(law, a, b, 3.0);
    benchmark::DoNotOptimize(f);
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PairKernel);

// The paper packing's pair list (skin 0.8 cm) with the engine's pair
// inputs and random velocities and spins, for the chunked pair loop.
struct PairScene {
  std::vector<double> vx, vy, spin, m_eff;
  NeighborList list;
  PairKernelInput input;
  TouchingChunk chunk;
  std::size_t touching = 0;
  explicit PairScene(bool avx2) {
    const System& s = paperPacking();
    list.configure(s.radius_cm, wallsFixed(s), 0.8);
    list.build(s.x_cm.data(), s.y_cm.data());
    Rng rng(1);
    for (std::size_t p = 0; p < s.size(); ++p) {
      vx.push_back(rng.uniform(-20.0, 20.0));
      vy.push_back(rng.uniform(-20.0, 20.0));
      spin.push_back(rng.uniform(-40.0, 40.0));
    }
    for (std::size_t k = 0; k < list.pairCount(); ++k)
      m_eff.push_back(1.0 /
                      (s.inv_mass_per_g[list.first()[k]] + s.inv_mass_per_g[list.second()[k]]));
    input = {s.x_cm.data(), s.y_cm.data(),      vx.data(),   vy.data(),
             spin.data(),   s.radius_cm.data(), m_eff.data()};
    chunk = TouchingChunk(list.pairCount());
    touching = select(avx2);
  }
  std::size_t select(bool avx2) {
    return selectTouching(input, list.first().data(), list.second().data(), 0, list.pairCount(),
                          chunk, avx2);
  }
};

// Arg 0: portable, 1: AVX2. Counters per listed pair.
void BM_SelectTouching(benchmark::State& state) {
  const bool avx2 = state.range(0) != 0;
  if (avx2 && !cpuHasAvx2()) return state.SkipWithError("no AVX2");
  PairScene scene(avx2);
  for (auto _ : state) benchmark::DoNotOptimize(scene.select(avx2));
  state.counters["pairs_per_s"] = benchmark::Counter(
      double(state.iterations() * scene.list.pairCount()), benchmark::Counter::kIsRate);
  state.counters["touching"] = double(scene.touching);
}
BENCHMARK(BM_SelectTouching)->Arg(0)->Arg(1);

// Arg 0: portable, 1: AVX2. Counters per touching pair.
void BM_TouchingForces(benchmark::State& state) {
  const bool avx2 = state.range(0) != 0;
  if (avx2 && !cpuHasAvx2()) return state.SkipWithError("no AVX2");
  PairScene scene(avx2);
  const ContactLaw law;
  for (auto _ : state) {
    WorstOverlap worst;
    touchingForces(law, scene.input, scene.chunk, scene.touching, worst, avx2);
    benchmark::DoNotOptimize(worst);
    benchmark::DoNotOptimize(scene.chunk.fx_dyn());
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(double(state.iterations() * scene.touching), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TouchingForces)->Arg(0)->Arg(1);

// The paper packing, `copies` of it side by side (bench --grains's wide
// box), its grains in the engine's memory order: what the engine's pair-list
// build sees.
System sideBySide(int copies) {
  const System wide = repeatSideBySide(paperPacking(), copies, Config{}.box.width_cm);
  NeighborList radii;
  radii.configure(wide.radius_cm, wallsFixed(wide), 0.0);
  SpatialOrder sorter;
  const std::vector<std::uint32_t>& order = sorter.sort(
      wide.x_cm.data(), wide.y_cm.data(), wide.dynamic, 2.0 * radii.ordinaryMaxRadius_cm());
  return renumberedGrains(wide, std::vector<std::size_t>(order.begin(), order.end()));
}

// Args: copies of the paper box (1: the paper box; 1053: ~10^6 grains, which
// the build reads from memory), threads. The engine's skin.
void BM_NeighborRebuild(benchmark::State& state) {
  const System s = sideBySide(static_cast<int>(state.range(0)));
  const auto threads = static_cast<int>(state.range(1));
  NeighborList list;
  list.configure(s.radius_cm, wallsFixed(s), SimulationOptions{}.skin_cm);
  for (auto _ : state) {
    list.build(s.x_cm.data(), s.y_cm.data(), 0.0, threads);
    benchmark::DoNotOptimize(list.pairCount());
  }
  state.counters["particles_per_s"] =
      benchmark::Counter(double(state.iterations() * s.size()), benchmark::Counter::kIsRate);
  state.counters["pairs"] = double(list.pairCount());
}
BENCHMARK(BM_NeighborRebuild)->ArgsProduct({{1, 1053}, {1, 2}})->UseRealTime();

void BM_GearPredictCorrect(benchmark::State& state) {
  const std::size_t n = 951;
  GearState g;
  g.resize(n);
  std::vector<double> a(n, -981.0);
  const auto c = GearCoefficients::velocityDependent();
  for (auto _ : state) {
    gearPredict(g);
    gearCorrect(g, a.data(), 5e-5, c);
    benchmark::DoNotOptimize(g.r[0].data());
  }
  state.counters["dof_per_s"] =
      benchmark::Counter(double(state.iterations() * n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GearPredictCorrect);

// The engine's pass (corrector, then predictor, rates out) for x, y and the
// angle of n bodies, on each instruction set this CPU has: 951 bodies (the
// paper box, in L2) and 10^6 (from memory).
void BM_GearPass(benchmark::State& state) {
  const std::vector<GearIsa> isas = gearIsasSupported();
  const auto which = static_cast<std::size_t>(state.range(0));
  if (which >= isas.size()) {
    state.SkipWithError("instruction set not supported by this CPU");
    return;
  }
  const auto n = static_cast<std::size_t>(state.range(1));
  GearState g[3];
  std::vector<double> force[3], rate[3], value[2];
  for (int k = 0; k < 3; ++k) {
    g[k].resize(n);
    force[k].assign(n, 1.0);
    rate[k].assign(n, 0.0);
  }
  for (auto& v : value) v.assign(n, 0.0);
  const std::vector<double> inv_mass(n, 1.0);
  const auto c = GearCoefficients::velocityDependent();
  const FlushSubnormals flush;  // as the engine: r_3 ... r_5 decay towards zero
  for (auto _ : state) {
    for (int k = 0; k < 3; ++k)
      gearCorrectThenPredict(g[k],
                             {force[k].data(), inv_mass.data(), k == 1 ? 981.0 : 0.0, 0.0,
                              rate[k].data(), nullptr, nullptr, k < 2 ? value[k].data() : nullptr},
                             5e-5, c, 0, n, isas[which]);
    benchmark::DoNotOptimize(g[0].r[0].data());
  }
  state.SetLabel(gearIsaName(isas[which]));
  state.counters["particles_per_s"] =
      benchmark::Counter(double(state.iterations() * n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GearPass)->ArgsProduct({{0, 1}, {951, 1000000}});

void BM_Step(benchmark::State& state) {
  Config c;
  c.intruder.radius_cm = 4.0;
  Simulation sim(paperPacking(), simulationOptions(c, static_cast<int>(state.range(0))));
  for (int k = 0; k < 500; ++k) sim.step();
  for (auto _ : state) sim.step();
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(state.iterations() * sim.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step)->Arg(1)->Arg(2)->UseRealTime();

}  // namespace
}  // namespace shakebox

BENCHMARK_MAIN();
