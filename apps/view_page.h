#pragma once
// The page template of `ipack view` (HTML, CSS and the viewer script).

#include <string>
#include <utility>
#include <vector>

namespace ipack::apps {

/// The page with each @@NAME@@ of the template replaced by its text, taken
/// verbatim (the caller escapes it): TITLE (HTML), THREE and ORBIT (the
/// library's scripts), DATA (the scene as JSON).
std::string fill_view_page(const std::vector<std::pair<std::string, std::string>>& fields);

}  // namespace ipack::apps
