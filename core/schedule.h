#pragma once
// Steps at which periodic events fall (a run's frames and track samples):
// the first step at or after each target k·interval, the targets in time (s)
// or in drive phase (rad).
#include <cstdint>

namespace shakebox {

struct Schedule {
  double interval = 0.0;
  std::int64_t next = 0;  // index of the next target
  // Whether the next target has been reached at `value`.
  bool due(double value) const;
  // After an event at `value`: moves on to the first target still ahead.
  void passed(double value);
};

}  // namespace shakebox
