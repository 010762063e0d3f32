#pragma once
// "Did you mean" for mistyped subcommands.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace shakebox::app {

// Levenshtein distance (insertions, deletions, substitutions; a swap of two
// neighbours counts 1).
std::size_t editDistance(const std::string& a, const std::string& b);

// Walks `args` (argv without the program) down the subcommands: where a
// command requires a subcommand and the next word is none of its own, returns
// "unknown command 'X' for 'shakebox render'; did you mean 'Y'? (commands: ...)".
// Empty when every word is fine (options are left to CLI11).
std::string unknownSubcommand(CLI::App& app, const std::vector<std::string>& args);

}  // namespace shakebox::app
