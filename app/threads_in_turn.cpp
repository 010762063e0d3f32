#include "app/threads_in_turn.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace shakebox::app {

namespace {

double timedAdvance(Simulation& sim, long steps) {
  const auto start = std::chrono::steady_clock::now();
  sim.advance(steps);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool sameState(const Simulation& a, const Simulation& b) {
  std::vector<double> va, vb;
  for (auto get :
       {&Simulation::positions, &Simulation::velocities, &Simulation::angles, &Simulation::spins}) {
    (a.*get)(va);
    (b.*get)(vb);
    if (!sameBits(va, vb)) return false;
  }
  return true;
}

}  // namespace

InTurnTimes timeInTurn(const System& system, const SimulationOptions& one,
                       const SimulationOptions& many, const DriveSpec& drive, long warm_up,
                       long steps, long chunk) {
  Simulation sim_one(system, one), sim_many(system, many);
  for (Simulation* sim : {&sim_one, &sim_many}) {
    sim->restartClock(drive);
    sim->advance(warm_up);  // caches, pair list capacity
  }
  InTurnTimes times;
  for (long done = 0, pair = 0; done < steps; done += chunk, ++pair) {
    const long here = std::min(chunk, steps - done);
    double one_s = 0.0, many_s = 0.0;
    if (pair % 2 == 0) {
      one_s = timedAdvance(sim_one, here);
      many_s = timedAdvance(sim_many, here);
    } else {
      many_s = timedAdvance(sim_many, here);
      one_s = timedAdvance(sim_one, here);
    }
    times.one_s.push_back(one_s);
    times.many_s.push_back(many_s);
  }
  times.same_state = sameState(sim_one, sim_many);
  return times;
}

std::vector<double> pairRatios(const InTurnTimes& times) {
  std::vector<double> ratios;
  for (std::size_t k = 0; k < times.one_s.size(); ++k)
    ratios.push_back(times.one_s[k] / times.many_s[k]);
  return ratios;
}

}  // namespace shakebox::app
