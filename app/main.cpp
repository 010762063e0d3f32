// shakebox: one executable, one subcommand per job (app/commands.h).
// Summaries go to stdout (JSON with --json where a command has it);
// progress, notes, warnings and errors to stderr.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/suggest.h"
#include "pool/mpi.h"
#include "shakebox/version.h"

namespace shakebox::app {
void exitAfterFailedWrite(int code) {
  std::fflush(nullptr);
  std::_Exit(code);
}
}  // namespace shakebox::app

int main(int argc, char** argv) {
  CLI::App app{"shakebox: granular dynamics in a vibrated box (Poeschel & Herrmann 1995)"};
  app.set_version_flag("--version", std::string("shakebox ") + shakebox::kVersion + " (" +
                                        shakebox::kGitVersion + ")\n" +
                                        shakebox::pool::mpiDescription());
  app.require_subcommand(1);
  shakebox::app::addRunCommand(app);
  shakebox::app::addAnalyzeCommand(app);
  shakebox::app::addInspectCommand(app);
  shakebox::app::addRenderCommand(app);
  shakebox::app::addFiguresCommand(app);
  shakebox::app::addCompareCommand(app);
  shakebox::app::addExportCommand(app);
  shakebox::app::addRepairCommand(app);
  shakebox::app::addStudyCommand(app);
  // A mistyped subcommand gets a suggestion, not CLI11's "A subcommand is required".
  if (const std::string unknown =
          shakebox::app::unknownSubcommand(app, std::vector<std::string>(argv + 1, argv + argc));
      !unknown.empty()) {
    std::fprintf(stderr, "shakebox: error: %s\nRun with --help for more information.\n",
                 unknown.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a bad command line is bad input (2).
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const shakebox::app::CommandExit& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shakebox: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
