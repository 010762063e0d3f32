#pragma once
// One function per subcommand: each adds its subcommand to `app` with a
// callback that does the work. A callback reports failure by throwing
// (std::exception); main prints "shakebox: error: <what>" and exits with 1.
// A callback that wants another exit code throws CommandExit.
#include <CLI/CLI.hpp>

namespace shakebox::app {

namespace compare {
struct Options;
}

struct CommandExit {
  int code;
};

// Ends the process at once with `code` after a write failed (a full disk):
// HDF5 may still hold a file it can no longer flush, and its clean-up at
// exit would loop and print a page of diagnostics. What was flushed before
// stays readable; every RAII object has been unwound by the time a command
// catches the error.
[[noreturn]] void exitAfterFailedWrite(int code);

void addRunCommand(CLI::App& app);
void addAnalyzeCommand(CLI::App& app);
void addInspectCommand(CLI::App& app);
void addRenderCommand(CLI::App& app);
void addFiguresCommand(CLI::App& app);
void addCompareCommand(CLI::App& app);
void addExportCommand(CLI::App& app);
void addRepairCommand(CLI::App& app);
void addStudyCommand(CLI::App& app);
// The tolerance options of `compare`; --check DIR and those options, for a
// command that recomputes (figures, study; app/compare_files.h runCheck).
void addCompareOptions(CLI::App& cmd, compare::Options& options);
void addCheckOptions(CLI::App& cmd, std::string& check_dir, compare::Options& options);
// `render movie`, added by addRenderCommand (app/cmd_render_movie.cpp).
void addMovieCommand(CLI::App& render_cmd);

}  // namespace shakebox::app
