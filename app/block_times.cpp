#include "app/block_times.h"

#include <cstdio>

namespace shakebox::app {

namespace {
double microsecondsPer(double seconds, std::int64_t blocks) {
  return blocks > 0 ? 1e6 * seconds / static_cast<double>(blocks) : 0.0;
}
std::string microsecondsCell(double seconds, std::int64_t blocks) {
  if (blocks == 0) return "–";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", microsecondsPer(seconds, blocks));
  return text;
}
double outsideBlocks(const Simulation::BlockTimes& times, std::size_t thread) {
  const double window = times.window_s[thread];
  return window > 0.0 ? (window - times.block_s[thread]) / window : 0.0;
}
}  // namespace

void printBlockTimes(const Simulation::BlockTimes& times) {
  if (times.window_steps == 0) {
    std::printf(
        "  block times: no step went in a window of steps in flight (they go one at a time "
        "below 16384 grains, or with --steps-in-flight 1)\n");
    return;
  }
  std::printf(
      "  where the timed windows' %lld steps took their time, per block (%zu particles; "
      "%zu blocks a step), by the step's place in the sweep:\n"
      "  place 0 reads what the sweep before left in memory, a thread's first place what another "
      "thread has just written;\n"
      "  \"by another\": taken by a thread whose own steps had to wait (the oldest step of "
      "another's run that may go);\n"
      "  windows shorter than the steps in flight are not timed\n\n",
      static_cast<long long>(times.window_steps), times.particles_per_block, times.blocks_per_step);
  std::printf(
      "  | place | its thread | blocks by it | µs per block | blocks by another | µs per block |\n"
      "  |---|---|---|---|---|---|\n");
  for (std::size_t p = 0; p < times.places.size(); ++p) {
    const Simulation::BlockTimes::Place& place = times.places[p];
    std::printf("  | %zu | %d | %lld | %s | %lld | %s |\n", p, place.thread,
                static_cast<long long>(place.own_blocks),
                microsecondsCell(place.own_s, place.own_blocks).c_str(),
                static_cast<long long>(place.other_blocks),
                microsecondsCell(place.other_s, place.other_blocks).c_str());
  }
  std::printf("\n  outside blocks (waiting for one that may go, or choosing it):");
  for (std::size_t t = 0; t < times.window_s.size(); ++t)
    std::printf("%s thread %zu %.1f %%", t ? "," : "", t, 100.0 * outsideBlocks(times, t));
  std::printf(" of the thread's time in the windows\n");
}

std::string blockTimesJson(const Simulation::BlockTimes& times) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "{\"blocks_per_step\": %zu, \"window_steps\": %lld, \"places\": [",
                times.blocks_per_step, static_cast<long long>(times.window_steps));
  std::string json = buffer;
  for (std::size_t p = 0; p < times.places.size(); ++p) {
    const Simulation::BlockTimes::Place& place = times.places[p];
    std::snprintf(buffer, sizeof buffer,
                  "%s{\"place\": %zu, \"thread\": %d, \"own_blocks\": %lld, \"own_us_per_block\": "
                  "%.4g, \"other_blocks\": %lld, \"other_us_per_block\": %.4g}",
                  p ? ", " : "", p, place.thread, static_cast<long long>(place.own_blocks),
                  microsecondsPer(place.own_s, place.own_blocks),
                  static_cast<long long>(place.other_blocks),
                  microsecondsPer(place.other_s, place.other_blocks));
    json += buffer;
  }
  json += "], \"outside_blocks\": [";
  for (std::size_t t = 0; t < times.window_s.size(); ++t) {
    std::snprintf(buffer, sizeof buffer, "%s%.4g", t ? ", " : "", outsideBlocks(times, t));
    json += buffer;
  }
  return json + "]}";
}

}  // namespace shakebox::app
