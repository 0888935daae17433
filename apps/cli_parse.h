#pragma once
// Argument parsing shared by the subcommands. CLI11 reports --help and usage
// errors by throwing; every command prints them the same way and maps them to
// the same exit codes, so the try/catch lives here once. The value checks are
// here too: CLI11's own Range lets NaN through and prints infinite bounds with
// 300 digits, and its unsigned conversion wraps "-1" to 2^64 - 1.

#include "apps/commands.h"
#include "apps/param_table.h"

#include <CLI/CLI.hpp>

#include <limits>
#include <optional>
#include <string>

namespace ipack::apps {

/// Makes --help show each option as `--name TYPE` and its accepted values and
/// default after the description, "(a whole number from 1 to 1000; default 6)",
/// instead of CLI11's `--name INT:a whole number from 1 to 1000=6`.
/// @param app the subcommand's parser
void use_help_format(CLI::App& app);

/// Parses the command line into the options declared on `app`; on --help or a
/// usage error CLI11 prints the help text or the error itself.
/// @param app the subcommand's parser, all options already declared
/// @param argc argument count as passed to the subcommand's run_* function
/// @param argv arguments as passed to the subcommand's run_* function
/// @return nullopt when the command should go on with the parsed options;
///         otherwise the exit code to return at once: kExitOk after --help,
///         kExitBadInput after a usage error
[[nodiscard]] inline std::optional<int> parse_arguments(CLI::App& app, int argc, char** argv) {
  use_help_format(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return std::nullopt;
}

/// A check for a numeric option: the value must be finite and in `range`
/// (whole, for an integer range). NaN and inf are refused for every option.
/// @param range accepted values; the error and --help describe it in words
/// @return the validator, to pass to CLI::Option::check
CLI::Validator value_in(const ValueRange& range);

/// Any finite number (coordinates, directions).
inline const ValueRange kAnyFinite{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                   false};
/// A finite number >= 0 (times, clearances).
inline const ValueRange kNonNegative{0.0, std::numeric_limits<double>::infinity(), false};
/// A whole number >= 0 (work units).
inline const ValueRange kWholeNonNegative{0.0, std::numeric_limits<double>::infinity(), true};
/// --threads: 0 (all cores) to 4096.
inline const ValueRange kThreadCount{0.0, 4096.0, true};

/// A check for an unsigned 64-bit option such as --seed: decimal digits only,
/// at most 2^64 - 1 (a minus sign is refused instead of wrapping).
CLI::Validator unsigned_64();

}  // namespace ipack::apps
