#pragma once
// Command-line checks shared by the subcommands.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace shakebox::app {

// A whole number >= `least`, said plainly: an unsigned option given "-1"
// would otherwise wrap round to a huge count.
inline CLI::Validator wholeNumber(std::uint64_t least) {
  return CLI::Validator(
      [least](std::string& text) -> std::string {
        std::size_t used = 0;
        unsigned long long value = 0;
        bool ok = !text.empty() && text.front() != '-' && text.front() != '+';
        try {
          if (ok) value = std::stoull(text, &used);
        } catch (const std::exception&) {
          ok = false;
        }
        if (!ok || used != text.size() || value < least)
          return "'" + text + "' is not a whole number >= " + std::to_string(least);
        return {};
      },
      "INT>=" + std::to_string(least), "whole number");
}

}  // namespace shakebox::app
