#pragma once
// Argument parsing shared by the subcommands. CLI11 reports --help and usage
// errors by throwing; every command prints them the same way and maps them to
// the same exit codes, so the try/catch lives here once.

#include "apps/commands.h"

#include <CLI/CLI.hpp>

#include <optional>

namespace ipack::apps {

/// Parses the command line into the options declared on `app`; on --help or a
/// usage error CLI11 prints the help text or the error itself.
/// @param app the subcommand's parser, all options already declared
/// @param argc argument count as passed to the subcommand's run_* function
/// @param argv arguments as passed to the subcommand's run_* function
/// @return nullopt when the command should go on with the parsed options;
///         otherwise the exit code to return at once: kExitOk after --help,
///         kExitBadInput after a usage error
[[nodiscard]] inline std::optional<int> parse_arguments(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return std::nullopt;
}

}  // namespace ipack::apps
