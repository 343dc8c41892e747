#include "allocation/visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace coalesce::allocation {
namespace {

std::vector<Robot> Robots() {
  Robot o;
  o.id = "o";
  o.pose = Position{0, 0, 0};
  Device cam;
  cam.kind = "camera";
  cam.attributes = {{"fov", 90}, {"range", 4}};
  Device blind;
  blind.kind = "bumper";
  o.devices = {cam, blind};
  std::vector<Robot> rs = {o};
  for (auto [x, y] : std::vector<std::pair<double, double>>{{2, 0}, {2, 2}, {-1, 0}, {5, 0}, {1, 0.5}}) {
    Robot r;
    r.id = "t";
    r.pose = Position{x, y, std::numbers::pi / 2};
    rs.push_back(r);
  }
  Robot nopose;
  nopose.id = "np";
  rs.push_back(nopose);
  return rs;
}

TEST(GeometricVisibilityTest, QualityFallsWithDistanceAndBearing) {
  const GeometricVisibility vis(Robots());
  // Straight ahead at half range: (1 - 0.5^2) * (1 - 0) = 0.75.
  auto s = vis.Sees(0, 0, 1);
  ASSERT_TRUE(s.has_value());
  EXPECT_DOUBLE_EQ(s->range, 2);
  EXPECT_DOUBLE_EQ(s->bearing, 0);
  EXPECT_DOUBLE_EQ(s->quality, 0.75);
  EXPECT_DOUBLE_EQ(s->relative_heading, std::numbers::pi / 2);
  // At (1, 0.5): d = sqrt(1.25), bearing atan(0.5) of a 45 deg half field.
  s = vis.Sees(0, 0, 5);
  ASSERT_TRUE(s.has_value());
  const double d = std::sqrt(1.25), b = std::atan2(0.5, 1.0), h = std::numbers::pi / 4;
  EXPECT_NEAR(s->quality, (1 - d * d / 16) * (1 - (b / h) * (b / h)), 1e-12);
  // On the edge of the field of view: seen with quality 0 (d = 2.83 < 4).
  s = vis.Sees(0, 0, 2);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->quality, 0, 1e-12);
  EXPECT_FALSE(vis.Sees(0, 0, 3).has_value());  // behind
  EXPECT_FALSE(vis.Sees(0, 0, 4).has_value());  // beyond range
  EXPECT_FALSE(vis.Sees(0, 1, 1).has_value());  // a bumper has no fov/range
  EXPECT_FALSE(vis.Sees(0, 0, 6).has_value());  // no pose
  EXPECT_FALSE(vis.Sees(0, 0, 0).has_value());  // itself
}

TEST(TableVisibilityTest, OnlyListedSightings) {
  TableVisibility vis({{0, 1, 2, Sighting{3, 0.1, 0, 0.8}}});
  ASSERT_TRUE(vis.Sees(0, 1, 2).has_value());
  EXPECT_EQ(vis.Sees(0, 1, 2)->quality, 0.8);
  EXPECT_FALSE(vis.Sees(0, 0, 2).has_value());
  EXPECT_FALSE(vis.Sees(2, 1, 0).has_value());
}

}  // namespace
}  // namespace coalesce::allocation
