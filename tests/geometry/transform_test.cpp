#include "geometry/transform.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ipack::geometry;

// A rotation, point and translation (found by a search in Python, whose
// floats are IEEE doubles evaluated in order without fma) where the layout's
// order ((R00·x + R01·y) + R02·z) + t0 differs in the last bit from the other
// groupings and from a fused multiply-add chain, in all three coordinates.
namespace {
const Mat3 kR = (Mat3() << 0x1.bdff414709248p-1, -0x1.04d6d93664c35p-2, 0x1.adfb9d58bed34p-2,  //
                 0x1.37605602ad169p-2, 0x1.e6f9db3772ab2p-1, -0x1.b8f7253635833p-5,              //
                 -0x1.8aed429e989dcp-2, 0x1.6586e6c6386b5p-3, 0x1.cfdb55d155ee1p-1)
                    .finished();
const Vec3 kV(-0x1.7ad7c1c25fc24p+0, -0x1.299d1fa913ed2p+0, -0x1.85a0023f5a6fap+0);
const Vec3 kT(0x1.8a83540d454f2p+0, 0x1.5f6781c59ef70p-3, -0x1.8427574bd0200p-4);
const Vec3 kLayoutOrder(-0x1.749bfe2dc7420p-4, -0x1.4d5e0301a1611p+0, -0x1.1b1863cfc3005p+0);
}  // namespace

TEST_CASE("rigid_apply evaluates R·v + t in the layout's order, bit for bit", "[transform]") {
  const Vec3 got = rigid_apply(kR, kT, kV);
  for (int i = 0; i < 3; ++i) CHECK(got[i] == kLayoutOrder[i]);
  CHECK(RigidTransform{kR, kT}.apply(kV) == kLayoutOrder);
  const Mesh one{{kV}, {}};
  CHECK(transformed_vertices(one, RigidTransform{kR, kT}).front() == kLayoutOrder);
  // The case discriminates: the other groupings and a fused chain give other bits.
  for (int i = 0; i < 3; ++i) {
    const double right_first = (kR(i, 0) * kV.x() + (kR(i, 1) * kV.y() + kR(i, 2) * kV.z())) + kT[i];
    const double fused = std::fma(kR(i, 2), kV.z(), std::fma(kR(i, 1), kV.y(), kR(i, 0) * kV.x())) + kT[i];
    CHECK(right_first != kLayoutOrder[i]);
    CHECK(fused != kLayoutOrder[i]);
  }
}
