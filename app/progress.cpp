#include "app/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace shakebox::app {

ProgressMode progressMode(bool quiet) {
  if (quiet) return ProgressMode::Off;
  return isatty(STDERR_FILENO) ? ProgressMode::Terminal : ProgressMode::Log;
}

std::string clockText(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "--";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

namespace {

double logInterval_s() {
  if (const char* text = std::getenv("SHAKEBOX_PROGRESS_S")) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end != text && *end == '\0' && v > 0.0 && std::isfinite(v)) return v;
  }
  return ProgressLine::kLogInterval_s;
}

}  // namespace

ProgressLine::ProgressLine(std::string prefix, ProgressMode mode)
    : prefix_(std::move(prefix)),
      mode_(mode),
      interval_s_(mode == ProgressMode::Terminal ? 0.25 : logInterval_s()) {}

ProgressLine::~ProgressLine() {
  finish();
}

bool ProgressLine::due(double wall_s) {
  if (mode_ == ProgressMode::Off) return false;
  const double interval = interval_s_;
  if (wall_s - last_draw_wall_s_ < interval) return false;
  // A log's first line comes after one interval: short work prints none.
  if (mode_ == ProgressMode::Log && last_draw_wall_s_ < -1e299) {
    last_draw_wall_s_ = 0.0;
    if (wall_s < interval) return false;
  }
  last_draw_wall_s_ = wall_s;
  return true;
}

void ProgressLine::emit(const std::string& text) {
  if (mode_ == ProgressMode::Terminal) {
    std::fprintf(stderr, "\r%s: %s   ", prefix_.c_str(), text.c_str());
    drawn_ = true;
  } else {
    std::fprintf(stderr, "%s: progress: %s\n", prefix_.c_str(), text.c_str());
  }
  std::fflush(stderr);
}

void ProgressLine::update(const char* stage, double done_s, double total_s, long long steps,
                          double wall_s) {
  if (mode_ == ProgressMode::Off) return;
  if (stage_ != stage) {
    stage_ = stage;
    stage_wall_s_ = wall_s;
    stage_steps_ = steps;
  }
  if (!due(wall_s)) return;
  const double stage_wall = wall_s - stage_wall_s_;
  const double steps_per_s =
      stage_wall > 0 ? static_cast<double>(steps - stage_steps_) / stage_wall : 0.0;
  // The stage's own pace predicts its end; settling may finish earlier.
  const double remaining =
      done_s > 0 && total_s > done_s ? (total_s - done_s) * stage_wall / done_s : NAN;
  char text[256];
  std::snprintf(text, sizeof text, "%s t = %.2f / %.2f s  %.0f steps/s  ETA %s", stage, done_s,
                total_s, steps_per_s, clockText(remaining).c_str());
  emit(text);
}

void ProgressLine::items(const char* what, std::size_t done, std::size_t total, double wall_s) {
  if (mode_ == ProgressMode::Off || !due(wall_s)) return;
  const double fraction = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 0;
  constexpr int kBar = 24;
  const int filled = static_cast<int>(fraction * kBar);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kBar, '.');
  const double rate = wall_s > 0 ? static_cast<double>(done) / wall_s : 0.0;
  const double remaining = rate > 0 ? static_cast<double>(total - done) / rate : NAN;
  char text[256];
  std::snprintf(text, sizeof text, "[%s] %zu/%zu %s  %.1f/s  ETA %s", bar.c_str(), done, total,
                what, rate, clockText(remaining).c_str());
  emit(text);
}

void ProgressLine::finish() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace shakebox::app
