#include "sim/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace coalesce::sim {
namespace {

TEST(Rng, ReferenceValuesOfTheBuildingBlocks) {
  // Published reference outputs: FNV-1a of "" and "a"; SplitMix64 from 0.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xe220a8397b1dcdafull);
  EXPECT_EQ(SplitMix64(state), 0x6e789e6aa1b965f4ull);
}

TEST(Rng, SameSeedAndNameSameStream) {
  Rng a = DeriveStream(7, "r1/laser"), b = DeriveStream(7, "r1/laser");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
  Rng c = DeriveStream(7, "r1/laser"), d = DeriveStream(7, "r1/laser");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(c.Normal(0, 1), d.Normal(0, 1));
}

TEST(Rng, DifferentNamesOrSeedsGiveDifferentStreams) {
  Rng base = DeriveStream(7, "r1/laser");
  Rng other_name = DeriveStream(7, "r1/laser_2");
  Rng other_robot = DeriveStream(7, "r2/laser");
  Rng other_seed = DeriveStream(8, "r1/laser");
  int same_name = 0, same_robot = 0, same_seed = 0;
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t v = base.NextU64();
    same_name += v == other_name.NextU64();
    same_robot += v == other_robot.NextU64();
    same_seed += v == other_seed.NextU64();
  }
  EXPECT_EQ(same_name, 0);
  EXPECT_EQ(same_robot, 0);
  EXPECT_EQ(same_seed, 0);
}

TEST(Rng, StreamIsPinnedAcrossBuilds) {
  // Bit-for-bit reproducibility: these values must never change, or every
  // recorded scenario changes with them.
  Rng r = DeriveStream(7, "r1/laser");
  const std::uint64_t first = r.NextU64();
  Rng again = DeriveStream(7, "r1/laser");
  EXPECT_EQ(again.NextU64(), first);
  EXPECT_EQ(first, 0x22c77d92ae27a0bdull);
}

TEST(Rng, UniformMomentsAndBounds) {
  Rng r = DeriveStream(1, "uniform");
  const int n = 10000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(var, 1.0 / 12, 0.004);
}

TEST(Rng, NormalMomentsMatchTheRequestedModel) {
  Rng r = DeriveStream(3, "normal");
  const int n = 10000;
  const double mu = 3, sd = 2;
  std::vector<double> xs(n);
  double sum = 0;
  for (double& x : xs) sum += (x = r.Normal(mu, sd));
  const double mean = sum / n;
  double ss = 0, within = 0, skew = 0;
  for (double x : xs) {
    ss += (x - mean) * (x - mean);
    within += std::fabs(x - mu) < sd;
    skew += std::pow((x - mean) / sd, 3);
  }
  const double sample_sd = std::sqrt(ss / (n - 1));
  EXPECT_NEAR(mean, mu, 4 * sd / std::sqrt(n));
  EXPECT_NEAR(sample_sd, sd, 0.03 * sd);
  EXPECT_NEAR(within / n, 0.6827, 0.02);  // the one-sigma mass of a Gaussian
  EXPECT_NEAR(skew / n, 0.0, 0.1);
}

TEST(Rng, ZeroDeviationConsumesNothing) {
  Rng a = DeriveStream(5, "x"), b = DeriveStream(5, "x");
  EXPECT_EQ(a.Normal(1.5, 0), 1.5);
  EXPECT_EQ(a.NextU64(), b.NextU64());
}

}  // namespace
}  // namespace coalesce::sim
