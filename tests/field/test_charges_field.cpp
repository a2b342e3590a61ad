// The point-charge field read a block of lattice points at a time (ray_march.h): the block
// values are the one-at-a-time values to the bit, and a march through blocks feeds the
// integrator exactly the samples of the one-at-a-time march, bends of the density map included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "fieldray/field/charges_field.h"
#include "fieldray/field/ray_march.h"

namespace fieldray {
namespace {

ChargesField twoCharges() {
  ChargesField field;
  field.charges = {{Vec3d(-0.45, 0.0, -0.45), 1.0}, {Vec3d(0.4, 0.05, 0.35), 1.0}};
  field.boxMin = Vec3d(-1, -1, -1);
  field.boxMax = Vec3d(1, 1, 1);
  field.valueRange = {2, 40};
  return field;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ChargesField, BlockValuesAreTheOneAtATimeValuesToTheBit) {
  const ChargesField field = twoCharges();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int r = 0; r < 200; ++r) {
    const WorldRay ray(Vec3d(unit(random), unit(random), 2.4),
                       Vec3d(unit(random), unit(random), -1).unit());
    const ChargesField::RaySampler sampler = field.raySampler(ray);
    double t[13], block[13];
    for (int k = 0; k < 13; ++k) t[k] = 1.0 + 0.1 * k + 0.01 * unit(random);
    sampler.values(t, 13, block);
    for (int k = 0; k < 13; ++k)
      ASSERT_TRUE(sameBits(block[k], sampler.value(t[k]))) << r << " " << k;
  }
}

TEST(ChargesField, ABlockMarchIntegratesTheSamplesOfTheOneAtATimeMarch) {
  const ChargesField field = twoCharges();
  const RangeDensityMap map{2, 1.0 / 38, 40};  // values cross 2 and 40 on most rays: bends
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-0.6, 0.6);
  int bent = 0, lit = 0;
  for (int r = 0; r < 300; ++r) {
    const WorldRay ray(Vec3d(unit(random), unit(random), 2.4),
                       Vec3d(unit(random), unit(random), -1).unit());
    const ChargesField::RaySampler sampler = field.raySampler(ray);
    const double t0 = 1.3, t1 = 3.5, h = 2.0 * 2 / 256;
    auto march = [&](const auto& value) {
      PropertyIntegrator integrator(2, 1.5, false);
      integrator.reset();
      BendSplitter<RangeDensityMap, PropertyIntegrator> splitter(map, integrator);
      marchSpan(t0, h, t0, 2.0, value, splitter);  // two spans of one interval, as HDDA gives
      marchSpan(t0, h, 2.0, t1, value, splitter);
      integrator.endRun();
      return std::make_pair(integrator.finish(), integrator.samples());
    };
    const auto [blocks, blockSamples] = march(BlockValues<ChargesField::RaySampler>{sampler});
    const auto [single, singleSamples] = march([&](double t, double&) { return sampler.value(t); });
    ASSERT_EQ(blockSamples, singleSamples) << r;
    bent += blockSamples > std::size_t(std::ceil((t1 - t0) / h)) + 3;
    ASSERT_TRUE(sameBits(blocks.I, single.I) && sameBits(blocks.M, single.M) &&
                sameBits(blocks.D, single.D) && sameBits(blocks.C, single.C) &&
                sameBits(blocks.A, single.A))
        << r;
    lit += single.I > 0;
  }
  EXPECT_GT(lit, 100);  // rays that see density, and bends, not only straight runs
  EXPECT_GT(bent, 30);
}

}  // namespace
}  // namespace fieldray
