#pragma once
// The solver settings a user can set, listed once: `ipack pack` flags, scene
// file "params" keys and report.json "params" all come from this table.

#include "engine/params.h"

#include <string>
#include <variant>
#include <vector>

namespace ipack::apps {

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

}  // namespace ipack::apps
