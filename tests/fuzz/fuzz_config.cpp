// libFuzzer target: the config parser (core/config.h) on hostile text.
//
// Input: TOML text, then optionally '\0'-separated `--set` overrides. The
// parser must return a Config or throw ConfigError with a message; any other
// exception, a crash, a hang or undefined behaviour is a failure. A Config it
// returns must also survive its own round trip: toToml, parsed again, gives
// the same TOML (README: "reading that text again gives the same
// configuration").
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "core/config.h"

namespace {

[[noreturn]] void failure(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_config: %s: %s\n", what, detail.c_str());
  std::abort();
}

// Parses; returns false on a ConfigError with a message, aborts otherwise.
bool parse(const std::string& text, const std::vector<std::string>& overrides,
           shakebox::Config& out) {
  try {
    out = shakebox::parseConfig(text, "fuzz.toml", overrides);
    return true;
  } catch (const shakebox::ConfigError& e) {
    if (std::string(e.what()).empty()) failure("ConfigError without a message", text);
    return false;
  } catch (const std::exception& e) {
    failure("an exception other than ConfigError", e.what());
  } catch (...) {
    failure("a non-std exception", text);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t nul = input.find('\0', start);
    parts.push_back(input.substr(start, nul == std::string::npos ? nul : nul - start));
    if (nul == std::string::npos) break;
    start = nul + 1;
  }
  const std::string text = parts.front();
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());

  shakebox::Config config;
  if (!parse(text, overrides, config)) return 0;
  const std::string toml = shakebox::toToml(config);
  shakebox::Config again;
  if (!parse(toml, {}, again)) failure("toToml gave text that does not parse", toml);
  if (shakebox::toToml(again) != toml) failure("toToml does not round-trip", toml);
  return 0;
}
