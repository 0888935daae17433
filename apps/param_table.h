#pragma once
// The solver settings a user can set, listed once: `ipack pack` flags, scene
// file "params" keys and report.json "params" all come from this table.

#include "engine/params.h"

#include <string>
#include <variant>
#include <vector>

namespace ipack::apps {

/// Accepted values of a numeric setting: the command line and the scene file
/// check and describe them the same way.
struct ValueRange {
  double lo = 0.0, hi = 0.0;  ///< inclusive bounds; either may be infinite
  bool integer = false;       ///< whole numbers only
  /// @return true for a finite value within [lo, hi] (and whole, if integer)
  bool contains(double value) const;
  /// @return e.g. "a number in [0.001, 1]", "a whole number from 1 to 1000",
  ///         "a number >= 0": real bounds printed as %g, integer bounds as integers
  std::string text() const;
};

struct ParamField {
  const char* name;   ///< flag without "--", e.g. "initial-coverage"; the JSON key has '_' for '-'
  const char* help;
  std::variant<double*, int*> field;  ///< where the value lives in the Params
  double lo, hi;      ///< accepted range
};

/// The table for `params` (pointers into it: keep `params` alive while using them).
std::vector<ParamField> param_fields(engine::Params& params);

/// JSON key of a field: its name with '_' for '-'.
std::string json_key(const ParamField& field);

/// The values a field accepts: [lo, hi], whole numbers for an int field.
ValueRange value_range(const ParamField& field);

/// The field called `name` (flag without "--") in `fields`, or null.
const ParamField* find_param(const std::vector<ParamField>& fields, const std::string& name);

}  // namespace ipack::apps
