#pragma once
// The subcommands of `ipack`. Each parses its own arguments (CLI11) and
// returns the process exit code: 0 success, 1 violations found (validate),
// 2 bad input or usage, 3 internal error.

#include "geometry/result.h"

namespace ipack::apps {

int run_info(int argc, char** argv);
int run_shapes(int argc, char** argv);
int run_validate(int argc, char** argv);
int run_pack(int argc, char** argv);
int run_grow(int argc, char** argv);
int run_simplify(int argc, char** argv);
int run_render(int argc, char** argv);
int run_view(int argc, char** argv);    // apps/cmd_view.cpp: layout -> self-contained HTML
int run_repair(int argc, char** argv);  // apps/cmd_repair.cpp: mesh repair
int run_fill(int argc, char** argv);    // apps/cmd_fill.cpp: new objects into an existing layout's holes

inline constexpr int kExitOk = 0;
inline constexpr int kExitViolations = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternal = 3;
/// pack --max-height: the lowest layout found is higher than asked (it is
/// written all the same); the code of validate's "fails the asked check".
inline constexpr int kExitDidNotFit = kExitViolations;

/// Exit code for an error: an internal failure (a library failing, a broken
/// guarantee) is not the user's bad input.
inline int exit_code_of(const Error& error) {
  return error.kind == ErrorKind::kInternal ? kExitInternal : kExitBadInput;
}

}  // namespace ipack::apps
