// The names of the rotation modes, apart from the rest of rotation_mode.cpp:
// the layout and scene readers need them alone (also in the fuzz build,
// which links no solver code).
#include "engine/rotation_mode.h"

#include <string>

namespace ipack::engine {

const char* rotation_mode_name(RotationMode mode) {
  switch (mode) {
    case RotationMode::kFree: return "free";
    case RotationMode::kZ: return "z";
    case RotationMode::kNone: return "none";
  }
  return "free";
}

std::optional<RotationMode> rotation_mode_of(const std::string& name) {
  for (RotationMode mode : {RotationMode::kFree, RotationMode::kZ, RotationMode::kNone})
    if (name == rotation_mode_name(mode)) return mode;
  return std::nullopt;
}

}  // namespace ipack::engine
