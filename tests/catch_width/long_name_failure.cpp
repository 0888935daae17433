// A test that fails on purpose, for the check in CMakeLists.txt that a
// failing test whose name has ": " past the console's width reports and
// ends. Catch2 v2 indents a header's wrapped lines to just after its first
// ": "; at the default width of 80 a colon past column 78 leaves the column
// no room, and without assertions (a Release build) its text wrapper loops
// writing the header forever — session 15 saw one such failure write 79 GB
// before the disk filled. tests/support/catch_main.cpp widens the console.

#include <catch2/catch.hpp>

TEST_CASE("a failing test whose name runs on past the console width of Catch's default, then: word",
          "[catch_width]") {
  CHECK(1 + 1 == 3);
}
