// Samples borrowed from memory (the Python module's arrays): no copy where none is needed,
// owned copies stay independent, and a borrowed lattice samples as an owned one does.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "fieldray/io/volume/memory_field.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

TEST(MemoryField, BorrowedSamplesAreSharedByCopiesAndOwnedOnesAreNot) {
  auto values = std::make_shared<std::vector<float>>(2 * 3 * 4);
  for (std::size_t i = 0; i < values->size(); ++i) (*values)[i] = float(i);
  DenseSamples borrowed = DenseSamples::borrow(2, 3, 4, values->data(), values);
  DenseSamples copy = borrowed;
  EXPECT_TRUE(copy.borrowed());
  EXPECT_EQ(std::as_const(copy).data(), values->data());
  EXPECT_THROW(copy.at(0, 0, 0) = 1, std::logic_error);  // never written
  EXPECT_EQ(std::as_const(copy).at(1, 2, 3), 23.0f);

  DenseSamples owned(2, 3, 4, 5.0f);
  DenseSamples ownedCopy = owned;
  EXPECT_NE(ownedCopy.data(), owned.data());
  ownedCopy.at(1, 1, 1) = 7;
  EXPECT_EQ(owned.at(1, 1, 1), 5.0f);
  const float* before = owned.data();
  DenseSamples moved = std::move(owned);
  EXPECT_EQ(moved.data(), before);  // a move keeps the buffer the pointer names
}

TEST(MemoryField, AFiniteLatticeIsBorrowedAndSamplesTrilinearly) {
  // v = x + 2y + 3z on a 3×3×3 lattice with spacing 0.5: trilinear is exact.
  auto values = std::make_shared<std::vector<float>>(27);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) (*values)[(k * 3 + j) * 3 + i] = float(i + 2 * j + 3 * k);
  FieldDesc desc;
  const GridField field = gridFieldFromMemory(3, 3, 3, values->data(), values, Vec3d(0.5, 0.5, 0.5),
                                              Vec3d(1, 0, 0), desc);
  EXPECT_TRUE(field.samples.borrowed());
  EXPECT_EQ(field.valueRange.lo, 0);
  EXPECT_EQ(field.valueRange.hi, 12);
  EXPECT_DOUBLE_EQ(field.samples.sample(Vec3d(0.5, 1.25, 1.75)), 0.5 + 2.5 + 5.25);
  EXPECT_EQ(field.worldFromIndex.apply(Vec3d(2, 2, 2)), Vec3d(2, 1, 1));
}

TEST(MemoryField, NeighboursNearTheFloatLimitInterpolateWithoutOverflow) {
  // ±2e38 are finite float32 values whose float difference (4e38) is not: the trilinear value
  // between them was inf and an attribute read 0 in every pixel. In double it is exact.
  DenseSamples s(2, 2, 2, 0.0f);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) {
      s.at(0, j, k) = -2e38f;
      s.at(1, j, k) = 2e38f;
    }
  EXPECT_EQ(s.sample(Vec3d(0.5, 0.5, 0.5)), 0.0);
  EXPECT_DOUBLE_EQ(s.sample(Vec3d(0.75, 0.2, 0.9)), 0.5 * double(2e38f));
  Vec3d g;
  EXPECT_DOUBLE_EQ(s.sample(Vec3d(0.25, 0.5, 0.5), g), -0.5 * double(2e38f));
  EXPECT_DOUBLE_EQ(g.x(), 2 * double(2e38f));
}

TEST(MemoryField, NonFiniteSamplesAreCopiedAndReplacedLeavingTheCallersMemory) {
  auto values = std::make_shared<std::vector<float>>(8, 1.0f);
  (*values)[0] = NAN;
  (*values)[7] = INFINITY;
  (*values)[3] = 3;
  FieldDesc desc;
  const GridField field =
      gridFieldFromMemory(2, 2, 2, values->data(), values, Vec3d(1, 1, 1), Vec3d(0, 0, 0), desc);
  EXPECT_FALSE(field.samples.borrowed());
  EXPECT_EQ(field.samples.at(0, 0, 0), 1.0f);  // NaN → the finite minimum
  EXPECT_EQ(field.samples.at(1, 1, 1), 3.0f);  // +inf → the finite maximum
  EXPECT_TRUE(std::isnan((*values)[0]));
  EXPECT_THROW(
      gridFieldFromMemory(1, 2, 2, values->data(), values, Vec3d(1, 1, 1), Vec3d(0, 0, 0), desc),
      InputError);
  EXPECT_THROW(
      gridFieldFromMemory(2, 2, 2, values->data(), values, Vec3d(1, 0, 1), Vec3d(0, 0, 0), desc),
      InputError);
}

TEST(MemoryField, TetsOfEitherOrientationMakeTheSameMesh) {
  const double points[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  const double values[] = {0, 1, 2, 3, 4};
  const std::int64_t positive[] = {0, 1, 2, 3, 1, 2, 3, 4};
  const std::int64_t mixed[] = {0, 1, 3, 2, 1, 2, 3, 4};
  FieldDesc desc;
  // The first tet of `mixed` is negative as given; from_mesh turns it positive.
  const TetMeshField a = tetMeshFieldFromMemory(points, 5, positive, 2, values, desc);
  const TetMeshField b = tetMeshFieldFromMemory(points, 5, mixed, 2, values, desc);
  EXPECT_EQ(a.tets.size(), 2u);
  EXPECT_EQ(b.tets.size(), 2u);
  EXPECT_EQ(a.valueRange.hi, 4);
  const std::int64_t outOfRange[] = {0, 1, 2, 9};
  EXPECT_THROW(tetMeshFieldFromMemory(points, 5, outOfRange, 1, values, desc), InputError);
}

}  // namespace
}  // namespace fieldray
