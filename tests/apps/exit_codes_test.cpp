#include "apps/commands.h"

#include <catch2/catch.hpp>

using namespace ipack;

TEST_CASE("exit codes: internal failures are 3, input defects 2", "[cli]") {
  CHECK(apps::exit_code_of(make_error(ErrorKind::kInternal, "lib3mf failed")) == apps::kExitInternal);
  CHECK(apps::kExitInternal == 3);
  for (ErrorKind kind : {ErrorKind::kIo, ErrorKind::kParse, ErrorKind::kOpenBoundary, ErrorKind::kInvalidArgument})
    CHECK(apps::exit_code_of(make_error(kind, "defect")) == apps::kExitBadInput);
}
