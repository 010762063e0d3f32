#pragma once
// Progress of long work on stderr. On a terminal: one line redrawn in place a
// few times a second. Elsewhere (a batch log, a pipe): a full line every
// kLogInterval_s seconds (SHAKEBOX_PROGRESS_S in the environment sets
// another interval), so that a log shows the run is alive and when it will
// end. Off with --quiet.
#include <string>

namespace shakebox::app {

enum class ProgressMode { Off, Terminal, Log };

// Terminal when stderr is one, Log otherwise; Off when quiet.
ProgressMode progressMode(bool quiet);

class ProgressLine {
 public:
  static constexpr double kLogInterval_s = 5.0;

  ProgressLine(std::string prefix, ProgressMode mode);
  ~ProgressLine();
  // stage: what runs; done/total in simulated seconds; steps so far; wall seconds so far.
  void update(const char* stage, double done_s, double total_s, long long steps, double wall_s);
  // Work counted in items (frames of a movie): a bar, items/s and the ETA.
  void items(const char* what, std::size_t done, std::size_t total, double wall_s);
  // Clears the terminal line so that the next message starts clean.
  void finish();

 private:
  bool due(double wall_s);
  void emit(const std::string& text);

  std::string prefix_;
  ProgressMode mode_;
  double interval_s_;
  bool drawn_ = false;
  double last_draw_wall_s_ = -1e300;
  std::string stage_;
  double stage_wall_s_ = 0.0;
  long long stage_steps_ = 0;
};

// "m:ss" (or "h:mm:ss") of a duration, "--" when unknown.
std::string clockText(double seconds);

}  // namespace shakebox::app
