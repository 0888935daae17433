#include "engine/rotation_mode.h"

#include "engine/continuous/initial_placement.h"

#include <algorithm>
#include <cmath>

namespace ipack::engine {

namespace {

geometry::Mat3 turn_about_z(double c, double s) {
  geometry::Mat3 r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

}  // namespace

geometry::Mat3 restrict_rotation(const geometry::Mat3& r, RotationMode mode) {
  switch (mode) {
    case RotationMode::kFree: return r;
    case RotationMode::kNone: return geometry::Mat3::Identity();
    case RotationMode::kZ: {
      const double angle = std::atan2(r(1, 0) - r(0, 1), r(0, 0) + r(1, 1));
      return turn_about_z(std::cos(angle), std::sin(angle));
    }
  }
  return r;
}

geometry::Mat3 random_turn(RotationMode mode, geometry::Rng& rng, double max_angle) {
  switch (mode) {
    case RotationMode::kFree: return random_rotation(rng, max_angle);
    case RotationMode::kNone: return geometry::Mat3::Identity();
    case RotationMode::kZ: {
      const double bound = std::min(max_angle, M_PI);
      const double angle = geometry::uniform(rng, -bound, bound);
      return turn_about_z(std::cos(angle), std::sin(angle));
    }
  }
  return geometry::Mat3::Identity();
}

geometry::Vec3 turn_axes(RotationMode mode) {
  switch (mode) {
    case RotationMode::kFree: return geometry::Vec3::Ones();
    case RotationMode::kZ: return geometry::Vec3::UnitZ();
    case RotationMode::kNone: return geometry::Vec3::Zero();
  }
  return geometry::Vec3::Ones();
}

double rotation_mode_defect(const geometry::Mat3& r, RotationMode mode) {
  switch (mode) {
    case RotationMode::kFree: return 0.0;
    case RotationMode::kNone: return (r - geometry::Mat3::Identity()).cwiseAbs().maxCoeff();
    case RotationMode::kZ: {
      const geometry::Vec3 z = geometry::Vec3::UnitZ();
      return std::max((r.row(2).transpose() - z).cwiseAbs().maxCoeff(), (r.col(2) - z).cwiseAbs().maxCoeff());
    }
  }
  return 0.0;
}

}  // namespace ipack::engine
