#include "apps/cli_parse.h"

#include <charconv>
#include <limits>
#include <cstdint>
#include <memory>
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

// CLI11 joins the type and the validators' descriptions with ':' into one
// type name; the type goes to the left column, the rest into the description.
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    std::string out;
    if (opt->get_type_size() != 0) {
      const std::string type = opt->get_type_name();
      out += " " + type.substr(0, type.find(':'));
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size)
        out += " ...";
      else if (opt->get_expected_min() > 1)
        out += " x " + std::to_string(opt->get_expected());
      if (opt->get_required()) out += " REQUIRED";
    }
    return out;
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string accepted;
    const std::string type = opt->get_type_name();
    if (const std::size_t colon = type.find(':'); colon != std::string::npos) accepted = type.substr(colon + 1);
    for (std::size_t k; (k = accepted.find(':')) != std::string::npos;) accepted.replace(k, 1, "; ");
    const std::string fallback = opt->get_default_str();
    if (opt->get_type_size() != 0 && !fallback.empty())
      accepted += (accepted.empty() ? "" : "; ") + std::string("default ") + fallback;
    return opt->get_description() + (accepted.empty() ? "" : " (" + accepted + ")");
  }
};

}  // namespace

void use_help_format(CLI::App& app) { app.formatter(std::make_shared<HelpFormatter>()); }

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
