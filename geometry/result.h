#pragma once
// Expected failures as values (STYLE.md rule 5): library code never exits or
// aborts; it returns an Error that names the file and the defect, and the
// application maps the kind to an exit code.

#include <string>
#include <utility>
#include <variant>

namespace ipack {

/// What went wrong, coarse enough for a caller to branch on.
enum class ErrorKind {
  kIo,                       ///< file missing, unreadable or unwritable
  kParse,                    ///< file readable but not valid for its format (truncated, bad token)
  kUnsupportedFormat,        ///< extension or format not handled
  kBadIndex,                 ///< a face refers to a vertex that does not exist
  kNonFinite,                ///< NaN or infinite coordinate
  kEmpty,                    ///< no vertices or no faces
  kDegenerateFace,           ///< zero-area face or repeated vertex in a face
  kOpenBoundary,             ///< an edge used by only one face
  kNonManifold,              ///< an edge used by more than two faces, or a pinched vertex
  kInconsistentOrientation,  ///< neighbouring faces disagree on orientation
  kZeroVolume,               ///< enclosed volume is zero (or negative and not flippable)
  kSelfIntersection,         ///< two faces of one mesh intersect
  kInvalidArgument,          ///< a parameter or scene entry makes no sense
  kInternal,                 ///< a third-party library failed unexpectedly
};

/// Short stable name of an error kind, e.g. "open-boundary" (used in JSON reports and tests).
const char* error_kind_name(ErrorKind kind);

struct Error {
  ErrorKind kind;
  std::string message;  ///< one line, names the file and the defect
};

/// A value or an Error. Minimal stand-in for C++23 std::expected.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : data_(std::move(value)) {}
  Result(Error error) : data_(std::move(error)) {}
  bool ok() const { return data_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(data_); }
  const T& value() const& { return std::get<0>(data_); }
  T&& value() && { return std::get<0>(std::move(data_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  const Error& error() const { return std::get<1>(data_); }

 private:
  std::variant<T, Error> data_;
};

/// Result of an operation with no value.
struct Ok {};
using Status = Result<Ok>;

inline Error make_error(ErrorKind kind, std::string message) { return Error{kind, std::move(message)}; }

}  // namespace ipack
