#include "apps/cli_parse.h"

#include <charconv>
#include <limits>
#include <cstdint>
#include <system_error>

namespace ipack::apps {
namespace {

// The whole of `text` as a double; false when it is not one number.
bool parse_number(const std::string& text, double& value) {
  const char* b = text.data();
  const char* e = b + text.size();
  if (b != e && *b == '+') ++b;
  const auto [end, ec] = std::from_chars(b, e, value);
  if (ec == std::errc::result_out_of_range) {
    value = std::numeric_limits<double>::infinity();  // 1e999: a number, but not a finite one
    return end == e;
  }
  return ec == std::errc() && end == e && b != e;
}

// Long inputs are cut so that a pasted file does not fill the terminal.
std::string shown(const std::string& text) { return text.size() > 40 ? text.substr(0, 40) + "..." : text; }

}  // namespace

CLI::Validator value_in(const ValueRange& range) {
  return CLI::Validator(
      [range](std::string& input) -> std::string {
        double value = 0.0;
        if (!parse_number(input, value))
          return "'" + shown(input) + "' is not a number (expected " + range.text() + ")";
        if (!range.contains(value)) return shown(input) + " is not " + range.text();
        return std::string();
      },
      range.text());
}

CLI::Validator unsigned_64() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        std::uint64_t value = 0;
        const auto [end, ec] = std::from_chars(input.data(), input.data() + input.size(), value);
        if (input.empty() || ec != std::errc() || end != input.data() + input.size())
          return "'" + shown(input) + "' is not a whole number from 0 to 18446744073709551615";
        return std::string();
      },
      "a whole number from 0 to 2^64-1");
}

}  // namespace ipack::apps
