#pragma once
// A one-line progress display on stderr, redrawn in place at most a few
// times a second; silent when disabled (not a terminal, or --quiet).
#include <string>

namespace shakebox::app {

class ProgressLine {
 public:
  ProgressLine(std::string prefix, bool enabled);
  ~ProgressLine();
  // stage: what runs; done/total in simulated seconds; steps so far; wall seconds so far.
  void update(const char* stage, double done_s, double total_s, long long steps, double wall_s);
  // Clears the line so that the next message starts clean.
  void finish();

 private:
  std::string prefix_;
  bool enabled_;
  bool drawn_ = false;
  double last_draw_wall_s_ = -1.0;
  std::string stage_;
  double stage_wall_s_ = 0.0;
  long long stage_steps_ = 0;
};

}  // namespace shakebox::app
