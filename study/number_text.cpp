#include "study/number_text.h"

#include <cmath>
#include <cstdio>

namespace shakebox::study {

std::string reportNumber(double v, int digits) {
  if (std::isnan(v)) return "–";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return text;
}

std::string wallTimeText(double wall_s, bool cached, bool recorded) {
  if (!cached) return reportNumber(wall_s) + " s";
  return recorded ? reportNumber(wall_s) + " s (cached: an earlier call)" : "cached";
}

}  // namespace shakebox::study
