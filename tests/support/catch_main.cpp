// Catch2 v2 indents a test name's wrapped lines to just after its first
// ": "; with that past the console width its text wrapper loops forever on
// a failure (tests/catch_width/long_name_failure.cpp). Wide enough that no
// test name wraps.
#define CATCH_CONFIG_CONSOLE_WIDTH 300
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
