#include "app/progress.h"

#include <cstdio>

namespace shakebox::app {

ProgressLine::ProgressLine(std::string prefix, bool enabled)
    : prefix_(std::move(prefix)), enabled_(enabled) {}

ProgressLine::~ProgressLine() {
  finish();
}

void ProgressLine::update(const char* stage, double done_s, double total_s, long long steps,
                          double wall_s) {
  if (!enabled_) return;
  if (stage_ != stage) {
    stage_ = stage;
    stage_wall_s_ = wall_s;
    stage_steps_ = steps;
  }
  if (wall_s - last_draw_wall_s_ < 0.25) return;
  last_draw_wall_s_ = wall_s;
  const double stage_wall = wall_s - stage_wall_s_;
  const double steps_per_s =
      stage_wall > 0 ? static_cast<double>(steps - stage_steps_) / stage_wall : 0.0;
  char eta[32] = "--";
  if (done_s > 0 && total_s > done_s) {
    // The stage's own pace predicts its end; settling may finish earlier.
    const double remaining = (total_s - done_s) * stage_wall / done_s;
    std::snprintf(eta, sizeof eta, "%d:%02d", static_cast<int>(remaining) / 60,
                  static_cast<int>(remaining) % 60);
  }
  std::fprintf(stderr, "\r%s: %s t = %.2f / %.2f s  %.0f steps/s  ETA %s   ", prefix_.c_str(),
               stage, done_s, total_s, steps_per_s, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::finish() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace shakebox::app
