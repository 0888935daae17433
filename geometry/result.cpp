#include "geometry/result.h"

namespace ipack {

const char* error_kind_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kIo: return "io";
    case ErrorKind::kParse: return "parse";
    case ErrorKind::kUnsupportedFormat: return "unsupported-format";
    case ErrorKind::kBadIndex: return "bad-index";
    case ErrorKind::kNonFinite: return "non-finite";
    case ErrorKind::kEmpty: return "empty";
    case ErrorKind::kDegenerateFace: return "degenerate-face";
    case ErrorKind::kOpenBoundary: return "open-boundary";
    case ErrorKind::kNonManifold: return "non-manifold";
    case ErrorKind::kInconsistentOrientation: return "inconsistent-orientation";
    case ErrorKind::kZeroVolume: return "zero-volume";
    case ErrorKind::kSelfIntersection: return "self-intersection";
    case ErrorKind::kInvalidArgument: return "invalid-argument";
    case ErrorKind::kInternal: return "internal";
  }
  return "unknown";
}

}  // namespace ipack
