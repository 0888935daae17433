// engine/combinatorial/shape_choice.h: the shape insertion by relaxation
// tries next is the one whose attempts are expected to place the most volume.

#include "engine/combinatorial/shape_choice.h"

#include <catch2/catch.hpp>

using namespace ipack::engine;

namespace {
// The mixed scenes' volumes (one bounding diagonal): spool, anchor, cactus.
constexpr double kSpool = 0.00170, kAnchor = 0.00166, kCactus = 0.00046;
}  // namespace

TEST_CASE("shape choice: untried, the largest shape goes first", "[shape_choice]") {
  const ShapeChoice choice({kCactus, kSpool, kAnchor});
  CHECK(choice.choose({1, 2, 0}) == 1);
  CHECK(choice.choose({2, 0}) == 2);
}

TEST_CASE("shape choice: a large shape that succeeds keeps its turn after one failure", "[shape_choice]") {
  ShapeChoice choice({kSpool, kCactus});
  for (int k = 0; k < 10; ++k) choice.record(0, true);
  CHECK(choice.choose({0, 1}) == 0);
  choice.record(0, false);
  CHECK(choice.choose({0, 1}) == 0);
}

TEST_CASE("shape choice: after a failure an untried shape of about the same volume goes next", "[shape_choice]") {
  ShapeChoice choice({kSpool, kAnchor});
  for (int k = 0; k < 10; ++k) choice.record(0, true);
  choice.record(0, false);
  CHECK(choice.choose({0, 1}) == 1);
}

TEST_CASE("shape choice: a smaller shape's success does not send the turn back to a larger one that keeps failing",
          "[shape_choice]") {
  // The fixed order went back to the largest shape after every success.
  ShapeChoice choice({kSpool, kAnchor});
  for (int k = 0; k < 3; ++k) choice.record(0, false);
  choice.record(1, true);
  CHECK(choice.choose({0, 1}) == 1);
}

TEST_CASE("shape choice: a large shape that keeps failing gives way to a much smaller one", "[shape_choice]") {
  ShapeChoice choice({kSpool, kCactus});
  for (int k = 0; k < 3; ++k) choice.record(0, false);
  CHECK(choice.choose({0, 1}) == 0);  // 0.0017 / (1 + 0.7 + 0.49 + 1) > 0.00046
  for (int k = 0; k < 3; ++k) choice.record(0, false);
  CHECK(choice.choose({0, 1}) == 1);
}

TEST_CASE("shape choice: old failures weigh less than recent successes", "[shape_choice]") {
  // The decay (kMemory): a shape that failed six times and then succeeded six
  // times rates above its plain count, (6 + 1)/(12 + 1) of its volume.
  ShapeChoice choice({0.001});
  for (int k = 0; k < 6; ++k) choice.record(0, false);
  for (int k = 0; k < 6; ++k) choice.record(0, true);
  CHECK(choice.rate(0) > 0.001 * 7.0 / 13.0 * 1.2);
}
