#pragma once
// Steps at which periodic events fall (a run's frames and track samples):
// the first step at or after each target k·interval, the targets in time (s)
// or in drive phase (rad).
#include <cstdint>

namespace shakebox {

class Schedule {
 public:
  Schedule() = default;
  // `finest`: the least the schedule's value moves between two looks (Δt
  // for a schedule in time; 0 when unknown). An interval below it means an
  // event at every look, and is taken as `finest`, so that the index of the
  // next target stays as small as the number of looks.
  Schedule(double interval, double finest, std::int64_t next);

  // Whether the next target has been reached at `value`.
  bool due(double value) const;
  // After an event at `value`: moves on to the first target still ahead.
  // Throws std::overflow_error where that target's index would pass 2^62
  // (never for a config that loads: see output.* in core/config.cpp).
  void passed(double value);
  std::int64_t next() const { return next_; }

 private:
  double interval_ = 0.0;
  std::int64_t next_ = 0;  // index of the next target
};

}  // namespace shakebox
