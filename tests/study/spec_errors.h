#pragma once
// For the study-file tests: parsing and planning `text` (read as if from
// `path`) must fail with a ConfigError whose message holds every one of `parts`.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "core/config.h"
#include "study/cases.h"
#include "study/spec.h"

namespace shakebox::study {

inline void expectStudyError(const std::string& text, const std::string& path,
                             std::initializer_list<const char*> parts) {
  try {
    makeStudyPlan(parseStudySpec(text, path), "/tmp/studies/out");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    for (const char* p : parts)
      EXPECT_NE(m.find(p), std::string::npos) << "'" << p << "' not in: " << m;
  }
}

}  // namespace shakebox::study
