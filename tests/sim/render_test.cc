// Pixel-level checks of the off-screen renderer, PNG round trips and the
// ffmpeg video path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "sim/image.h"
#include "sim/render.h"
#include "sim/video.h"

namespace coalesce::sim {
namespace {

namespace fs = std::filesystem;

constexpr Color kRed{200, 30, 30};
constexpr Color kGray{90, 90, 90};
constexpr Color kBoxColor{200, 140, 60};

bool Same(Color a, Color b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
std::string Str(Color c) {
  return "(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}
bool Dark(Color c) { return c.r < 70 && c.g < 70 && c.b < 70; }
bool Purplish(Color c) { return c.r > c.g + 60 && c.b > c.g + 60; }
bool Bluish(Color c) { return c.b > c.r + 60 && c.b > c.g + 30; }

// Arena 10 x 10, one red robot at (2, 3) heading east, a gray obstacle at
// (7, 7), a box at (5, 5). No wall bodies: the renderer draws the walls the
// definition describes.
struct Scene {
  WorldDef def;
  std::vector<BodyState> bodies;

  Scene() {
    def.name = "render_test";
    RobotTypeDef type;
    type.name = "pusher";
    type.shape.kind = ShapeKind::kBox;
    type.shape.half_extents = {0.225, 0.19};
    type.color = kRed;
    def.robot_types["pusher"] = type;

    BodyState obstacle;
    obstacle.kind = BodyKind::kObstacle;
    obstacle.id = "pillar";
    obstacle.shape.kind = ShapeKind::kBox;
    obstacle.shape.half_extents = {0.5, 0.5};
    obstacle.pose = {7, 7, 0};
    obstacle.color = kGray;
    bodies.push_back(obstacle);

    BodyState box;
    box.kind = BodyKind::kObject;
    box.id = "crate1";
    box.shape.kind = ShapeKind::kBox;
    box.shape.half_extents = {0.4, 0.4};
    box.pose = {5, 5, 0.3};
    box.color = kBoxColor;
    bodies.push_back(box);

    BodyState robot;
    robot.kind = BodyKind::kRobot;
    robot.id = "r1";
    robot.shape = type.shape;
    robot.pose = {2, 3, 0};
    robot.color = kRed;
    bodies.push_back(robot);
  }
};

class RenderTest : public ::testing::Test {
 protected:
  Color PixelAt(const Image& image, Vec2 world) const {
    const Vec2 p = renderer_.WorldToPixel(scene_.def.arena, world);
    return image.At(static_cast<int>(p.x), static_cast<int>(p.y));
  }
  Scene scene_;
  Renderer renderer_;  // 640 x 480
};

TEST_F(RenderTest, ContextReportsGlVersion) {
  EXPECT_NE(renderer_.GlInfo().find("Mesa"), std::string::npos) << renderer_.GlInfo();
}

TEST_F(RenderTest, BodiesFloorAndBackgroundHaveTheirColors) {
  const Image image = renderer_.Render(scene_.def, scene_.bodies);
  ASSERT_EQ(image.width, 640);
  ASSERT_EQ(image.height, 480);
  ASSERT_EQ(image.rgb.size(), 640u * 480u * 3u);
  EXPECT_TRUE(Same(PixelAt(image, {2, 3}), kRed)) << Str(PixelAt(image, {2, 3}));
  EXPECT_TRUE(Same(PixelAt(image, {7, 7}), kGray)) << Str(PixelAt(image, {7, 7}));
  EXPECT_TRUE(Same(PixelAt(image, {6.6, 7.4}), kGray));
  EXPECT_TRUE(Same(PixelAt(image, {5, 5}), kBoxColor));
  const RenderOptions defaults;
  EXPECT_TRUE(Same(PixelAt(image, {5, 8.5}), defaults.floor)) << Str(PixelAt(image, {5, 8.5}));
  EXPECT_TRUE(Same(PixelAt(image, {7, 5.5}), defaults.floor));
  // Just outside the obstacle is floor again: the square has the right size.
  EXPECT_TRUE(Same(PixelAt(image, {7.6, 7}), defaults.floor));
  // The margin left of the arena, and the wall along x = 0.
  EXPECT_TRUE(Same(image.At(2, 240), defaults.background)) << Str(image.At(2, 240));
  EXPECT_TRUE(Same(PixelAt(image, {-0.05, 5}), defaults.wall)) << Str(PixelAt(image, {-0.05, 5}));
  // y points up: the robot at y = 3 is in the lower half of the image.
  EXPECT_GT(renderer_.WorldToPixel(scene_.def.arena, {2, 3}).y, 240);
}

TEST_F(RenderTest, HeadingMarkIsOnTheFront) {
  const Image east = renderer_.Render(scene_.def, scene_.bodies);
  const Color front = PixelAt(east, {2 + 0.11, 3});
  const Color back = PixelAt(east, {2 - 0.11, 3});
  EXPECT_FALSE(Same(front, back));
  EXPECT_TRUE(Same(back, kRed)) << Str(back);
  EXPECT_TRUE(Same(front, Color{255, 255, 255})) << Str(front);

  scene_.bodies[2].pose.theta = M_PI;  // now heading west
  const Image west = renderer_.Render(scene_.def, scene_.bodies);
  EXPECT_TRUE(Same(PixelAt(west, {2 + 0.11, 3}), kRed));
  EXPECT_TRUE(Same(PixelAt(west, {2 - 0.11, 3}), Color{255, 255, 255}));
}

TEST_F(RenderTest, RobotColorOverrideChangesThePixel) {
  RenderOverlay overlay;
  overlay.robot_colors[0] = Color{30, 60, 220};
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_TRUE(Same(PixelAt(image, {2, 3}), Color{30, 60, 220})) << Str(PixelAt(image, {2, 3}));
  // Other bodies keep theirs.
  EXPECT_TRUE(Same(PixelAt(image, {7, 7}), kGray));
}

TEST_F(RenderTest, FovWedgeTintsInsideOnly) {
  RenderOverlay overlay;
  overlay.fov_wedges.push_back({0, {0.2, 0, 0}, 60, 2.0, {60, 120, 255, 80}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const RenderOptions defaults;
  const Color inside = PixelAt(image, {3.5, 3});
  EXPECT_FALSE(Same(inside, defaults.floor));
  EXPECT_GT(inside.b, inside.r) << Str(inside);
  EXPECT_TRUE(Same(PixelAt(image, {3.5, 3.0 + 0.1}), inside));  // uniform tint
  // 30 degrees is the edge: 40 degrees off the axis is outside, so is
  // beyond the range, beside and behind the robot.
  const double a = 40 * M_PI / 180;
  EXPECT_TRUE(Same(PixelAt(image, {2.2 + 1.5 * std::cos(a), 3 + 1.5 * std::sin(a)}), defaults.floor));
  EXPECT_FALSE(Same(PixelAt(image, {2.2 + 1.5 * std::cos(0.4), 3 + 1.5 * std::sin(0.4)}), defaults.floor));
  EXPECT_TRUE(Same(PixelAt(image, {4.4, 3}), defaults.floor));
  EXPECT_TRUE(Same(PixelAt(image, {2, 4.5}), defaults.floor));
  EXPECT_TRUE(Same(PixelAt(image, {0.8, 3}), defaults.floor));
  // The robot is drawn over its wedge.
  EXPECT_TRUE(Same(PixelAt(image, {2, 3}), kRed));
}

TEST_F(RenderTest, SightLineAndPointLine) {
  RenderOverlay overlay;
  overlay.sight_lines.push_back({2, 1, {0, 150, 0, 255}});          // robot -> box
  overlay.point_lines.push_back({0, {2, 8}, "push_crate", {170, 0, 170, 255}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_TRUE(Same(PixelAt(image, {3.5, 4}), Color{0, 150, 0})) << Str(PixelAt(image, {3.5, 4}));
  EXPECT_TRUE(Same(PixelAt(image, {2, 6}), Color{170, 0, 170})) << Str(PixelAt(image, {2, 6}));
  // The label beside the target point is placed near it, with purple text.
  const Vec2 p = renderer_.WorldToPixel(scene_.def.arena, {2, 8});
  ASSERT_EQ(renderer_.label_boxes().size(), 2u);  // the label and the id "r1"
  const PixelBox box = renderer_.label_boxes()[0];
  EXPECT_LT(std::abs((box.x0 + box.x1) / 2 - p.x), 120);
  EXPECT_LT(std::abs((box.y0 + box.y1) / 2 - p.y), 40);
  int purple = 0;
  for (int y = box.y0; y < box.y1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) purple += Purplish(image.At(x, y));
  }
  EXPECT_GT(purple, 40);
}

TEST_F(RenderTest, TimeTextPutsDarkPixelsInTheTopLeftCorner) {
  auto dark_in_corner = [](const Image& image) {
    int n = 0;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 100; ++x) n += Dark(image.At(x, y));
    }
    return n;
  };
  EXPECT_EQ(dark_in_corner(renderer_.Render(scene_.def, scene_.bodies)), 0);
  RenderOverlay overlay;
  overlay.time = 12.5;
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_GT(dark_in_corner(image), 60);
}

TEST_F(RenderTest, ScaleBarIsOneMetreLong) {
  const Image image = renderer_.Render(scene_.def, scene_.bodies);
  const double ppm = renderer_.PixelsPerMetre(scene_.def.arena);
  // Find the longest dark horizontal run in the bottom margin.
  int best = 0;
  for (int y = 452; y < 480; ++y) {
    int run = 0;
    for (int x = 0; x < 640; ++x) {
      run = Dark(image.At(x, y)) ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  EXPECT_NEAR(best, ppm, 1.5);

  // On a 200 m arena 1 m is 2 px: the bar becomes 10 m.
  scene_.def.arena.width = scene_.def.arena.height = 200;
  const Image big = renderer_.Render(scene_.def, {});
  const double big_ppm = renderer_.PixelsPerMetre(scene_.def.arena);
  ASSERT_LT(big_ppm, 20);
  best = 0;
  for (int y = 452; y < 480; ++y) {
    int run = 0;
    for (int x = 0; x < 640; ++x) {
      run = Dark(big.At(x, y)) ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  EXPECT_NEAR(best, 10 * big_ppm, 1.5);
}

TEST_F(RenderTest, WallBodiesLabelsAndFullCircleWedges) {
  BodyState wall;
  wall.kind = BodyKind::kWall;
  wall.id = "wall_w";
  wall.shape.kind = ShapeKind::kBox;
  wall.shape.half_extents = {0.05, 5.1};
  wall.pose = {-0.05, 5, 0};
  wall.color = {60, 60, 70};
  scene_.bodies.insert(scene_.bodies.begin(), wall);
  RenderOverlay overlay;
  overlay.labels.push_back({{5, 9}, "AB", {0, 0, 200, 255}});
  overlay.fov_wedges.push_back({0, {0, 0, 0}, 360, 1.0, {255, 0, 0, 100}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_TRUE(Same(PixelAt(image, {-0.05, 5}), Color{60, 60, 70}));
  // With wall bodies listed, the renderer draws only those: no wall at x = 10.
  EXPECT_TRUE(Same(PixelAt(image, {10.05, 5}), RenderOptions{}.background));
  const Vec2 p = renderer_.WorldToPixel(scene_.def.arena, {5, 9});
  int blue = 0;
  for (int y = static_cast<int>(p.y); y < static_cast<int>(p.y) + 16; ++y) {
    for (int x = static_cast<int>(p.x); x < static_cast<int>(p.x) + 20; ++x) blue += Bluish(image.At(x, y));
  }
  EXPECT_GT(blue, 25);
  // A 360 degree field of view tints behind the robot too.
  const Color behind = PixelAt(image, {2 - 0.7, 3});
  EXPECT_FALSE(Same(behind, RenderOptions{}.floor));
  EXPECT_GT(behind.r, behind.b);
  EXPECT_TRUE(Same(PixelAt(image, {2 - 1.2, 3}), RenderOptions{}.floor));
}

TEST_F(RenderTest, FovWedgesStopAtTheWalls) {
  scene_.bodies[2].pose = {0.5, 5, M_PI};  // facing the west wall from 0.5 m
  RenderOverlay overlay;
  overlay.fov_wedges.push_back({0, {0, 0, 0}, 60, 2.0, {255, 0, 0, 100}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_FALSE(Same(PixelAt(image, {0.1, 5}), RenderOptions{}.floor));
  EXPECT_TRUE(Same(PixelAt(image, {-0.05, 5}), RenderOptions{}.wall));
  EXPECT_TRUE(Same(PixelAt(image, {-0.6, 5}), RenderOptions{}.background));
}

TEST_F(RenderTest, DeterministicAndSeveralContexts) {
  RenderOverlay overlay;
  overlay.time = 3;
  overlay.fov_wedges.push_back({0, {0.2, 0, 0}, 90, 3.0, {60, 120, 255, 60}});
  const Image a = renderer_.Render(scene_.def, scene_.bodies, overlay);
  RenderOptions small;
  small.width = 200;
  small.height = 150;
  Renderer other(small);
  const Image s1 = other.Render(scene_.def, scene_.bodies, overlay);
  const Image b = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const Image s2 = other.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(s1.rgb, s2.rgb);
  EXPECT_EQ(s1.width, 200);
  {
    Renderer transient;
    transient.Render(scene_.def, scene_.bodies);
  }
  EXPECT_EQ(renderer_.Render(scene_.def, scene_.bodies, overlay).rgb, a.rgb);
}

// Two robots overlapping by half, `first` listed before `second`: the later
// one covers the earlier one's fill, outline and heading mark (painter's
// order, kept by the depth-layered body pass) and shows its own outline.
TEST_F(RenderTest, LaterBodiesCoverEarlierOnesOutlinesAndMarks) {
  const Color light{240, 220, 100}, dark{30, 60, 220};
  // Darker() is 3/5 of each channel; Contrasting() is (25,25,25) on light
  // fills and white on dark ones.
  const Color light_edge{144, 132, 60}, dark_edge{18, 36, 132};
  const Color light_mark{25, 25, 25}, dark_mark{255, 255, 255};
  BodyState a = scene_.bodies[2];
  a.pose = {5, 2, 0};
  a.color = light;
  a.index = 0;
  BodyState b = a;
  b.pose = {5.3, 2, 0};  // covers a's right edge and most of its mark
  b.color = dark;
  b.index = 1;
  b.id = "r2";
  const double ppm = renderer_.PixelsPerMetre(scene_.def.arena);
  const int row = static_cast<int>(renderer_.WorldToPixel(scene_.def.arena, {5, 2}).y);
  auto column = [&](double x) { return static_cast<int>(renderer_.WorldToPixel(scene_.def.arena, {x, 2}).x); };
  ASSERT_GT(0.45 * ppm, 15);  // each robot is wide enough to scan inside

  for (bool a_first : {true, false}) {
    std::vector<BodyState> bodies = a_first ? std::vector<BodyState>{a, b} : std::vector<BodyState>{b, a};
    const Image image = renderer_.Render(scene_.def, bodies);
    const BodyState& top = a_first ? b : a;
    const Color top_fill = a_first ? dark : light, top_edge = a_first ? dark_edge : light_edge;
    const Color under_fill = a_first ? light : dark, under_edge = a_first ? light_edge : dark_edge;
    const Color under_mark = a_first ? light_mark : dark_mark;
    // Inside the top robot (2 px clear of its outline) nothing of the one
    // underneath shows.
    const int x0 = column(top.pose.x - 0.225) + 2, x1 = column(top.pose.x + 0.225) - 2;
    int top_fill_pixels = 0;
    for (int x = x0; x <= x1; ++x) {
      const Color c = image.At(x, row);
      EXPECT_FALSE(Same(c, under_fill) || Same(c, under_edge) || Same(c, under_mark))
          << "a_first " << a_first << " x " << x << " " << Str(c);
      top_fill_pixels += Same(c, top_fill);
    }
    EXPECT_GT(top_fill_pixels, 4);
    // The top robot's own outline crosses the overlap: its edge color is
    // within a pixel of where the edge inside the other robot projects.
    const double inner_edge = a_first ? b.pose.x - 0.225 : a.pose.x + 0.225;
    bool edge_found = false;
    for (int x = column(inner_edge) - 1; x <= column(inner_edge) + 1; ++x) edge_found |= Same(image.At(x, row), top_edge);
    EXPECT_TRUE(edge_found) << "a_first " << a_first;
  }
}

// Text comes from FreeType: a drawn string puts ink where it is written,
// anti-aliased (grey levels between ink and floor), and "g" has a
// descender below the baseline, which the bitmap font's "g" had not.
TEST_F(RenderTest, FreeTypeTextHasInkWhereTheStringIsDrawn) {
  ASSERT_TRUE(renderer_.text().freetype()) << renderer_.text_error();
  RenderOverlay overlay;
  overlay.labels.push_back({{4, 9}, "gap", {20, 20, 20, 255}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const PixelBox box = renderer_.label_boxes()[0];
  int ink = 0, grey = 0;
  for (int y = box.y0; y < box.y1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) {
      const Color c = image.At(x, y);
      ink += Dark(c);
      grey += !Dark(c) && !Same(c, RenderOptions{}.floor);
    }
  }
  EXPECT_GT(ink, 20);
  EXPECT_GT(grey, 10);  // anti-aliased glyph edges
  // Below the baseline: the descenders of g and p.
  const TextMetrics m = renderer_.text().Measure("gap", RenderOptions{}.font_px);
  int below = 0;
  for (int y = box.y0 + m.ascent + 1; y < box.y1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) below += Dark(image.At(x, y));
  }
  EXPECT_GE(below, 3);
  // Nothing outside the label's box but the robot and its id.
  int stray = 0;
  for (int y = box.y0 - 6; y < box.y0; ++y) {
    for (int x = box.x0; x < box.x1; ++x) stray += Dark(image.At(x, y));
  }
  EXPECT_EQ(stray, 0);
}

// A missing font is not fatal: the bitmap font stands in and the error
// names the path and the package.
TEST_F(RenderTest, MissingFontFallsBackToTheBitmapFontWithAClearError) {
  RenderOptions options;
  options.font_path = "/no/such/font.ttf";
  Renderer renderer(options);
  EXPECT_FALSE(renderer.text().freetype());
  EXPECT_NE(renderer.text_error().find("/no/such/font.ttf"), std::string::npos) << renderer.text_error();
  EXPECT_NE(renderer.text_error().find("fonts-dejavu-core"), std::string::npos);
  RenderOverlay overlay;
  overlay.labels.push_back({{4, 9}, "T8M", {0, 0, 200, 255}});
  const Image image = renderer.Render(scene_.def, scene_.bodies, overlay);
  const PixelBox box = renderer.label_boxes()[0];
  int lit = 0;
  for (int y = box.y0; y < box.y1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) lit += Same(image.At(x, y), Color{0, 0, 200});
  }
  // T, 8 and M have 11 + 17 + 18 lit cells, each 2 x 2 px at 14 px.
  EXPECT_EQ(lit, (11 + 17 + 18) * 4);
}

// The legend sits in its own panel right of the arena: its robot swatch has
// the type's colour there, and the arena (fitted into what is left) does
// not reach under it.
TEST_F(RenderTest, LegendSwatchHasTheTypeColourInThePanel) {
  RenderOptions options;
  options.legend = true;
  Renderer renderer(options);
  RobotDef r1;
  r1.id = "r1";
  r1.type = "pusher";
  scene_.def.robots.push_back(r1);  // the default legend lists the team's types
  const Image image = renderer.Render(scene_.def, scene_.bodies);
  const PixelBox panel = renderer.LegendPanel();
  ASSERT_GT(panel.Width(), 0);
  EXPECT_LT(renderer.WorldToPixel(scene_.def.arena, {10.2, 5}).x, panel.x0);
  int red = 0, first_row = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = panel.x0; x < panel.x1; ++x) {
      if (!Same(image.At(x, y), kRed)) continue;
      ++red;
      if (first_row < 0) first_row = y;
    }
  }
  EXPECT_GT(red, 80);          // a 16 x 12 px swatch, less its border
  EXPECT_LT(first_row, 80);    // the first entry, near the top
  // Without the legend the panel's place shows only background.
  int red_without = 0;
  const Image plain = renderer_.Render(scene_.def, scene_.bodies);
  for (int y = 0; y < plain.height; ++y) {
    for (int x = panel.x0; x < panel.x1; ++x) red_without += Same(plain.At(x, y), kRed);
  }
  EXPECT_EQ(red_without, 0);
}

// A laser's measured beam is drawn as a ray in the laser's colour, darker
// than the fan around it, and stops at the measured range.
TEST_F(RenderTest, LaserFanAndItsBeamHaveTheLaserColour) {
  RenderOverlay overlay;
  FovWedge laser{0, {0, 0, 0}, 270, 4.0, FieldColor(FieldKind::kLaser), FieldKind::kLaser};
  laser.beams.push_back({0.0, 2.5});  // straight ahead, hits at 2.5 m
  overlay.fov_wedges.push_back(laser);
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const Color purple = palette::Field(FieldKind::kLaser);
  const Color floor = RenderOptions{}.floor;
  for (double d : {1.0, 1.5, 2.0}) {
    const Color on = PixelAt(image, {2 + d, 3});
    const Color fan = PixelAt(image, {2 + d * std::cos(0.5), 3 + d * std::sin(0.5)});
    // Along the beam: much nearer the laser's colour than the fan is.
    auto distance = [&](Color c) { return std::abs(c.r - purple.r) + std::abs(c.g - purple.g) + std::abs(c.b - purple.b); };
    EXPECT_LT(distance(on) + 60, distance(fan)) << "d " << d << " " << Str(on) << " " << Str(fan);
    // The fan itself is tinted: floor minus some green.
    EXPECT_LT(fan.g, floor.g) << Str(fan);
  }
  // Beyond the measured range only the fan's tint is left: no ray.
  const Color past = PixelAt(image, {2 + 3.2, 3});
  EXPECT_GT(past.g, PixelAt(image, {2 + 2.0, 3}).g + 40) << Str(past);
}

// A judged task keeps its outcome mark: a tick in the succeeded colour, a
// cross in the failed one, while an active task has neither.
TEST_F(RenderTest, OutcomeMarksOfJudgedTasks) {
  auto count = [&](TaskOutcome outcome, Color want) {
    RenderOverlay overlay;
    TaskMark t;
    t.label = "forage1";
    t.place = {5, 8};
    t.has_place = true;
    t.area = TaskArea::kGoal;
    t.radius = 0.6;
    t.outcome = outcome;
    overlay.tasks.push_back(t);
    const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
    const Vec2 p = renderer_.WorldToPixel(scene_.def.arena, {5, 8});
    int n = 0;
    for (int y = static_cast<int>(p.y) - 8; y <= static_cast<int>(p.y) + 8; ++y) {
      for (int x = static_cast<int>(p.x) - 8; x <= static_cast<int>(p.x) + 8; ++x) n += Same(image.At(x, y), want);
    }
    return n;
  };
  EXPECT_GT(count(TaskOutcome::kSucceeded, palette::kSucceeded), 20);
  EXPECT_EQ(count(TaskOutcome::kActive, palette::kSucceeded), 0);
  EXPECT_GT(count(TaskOutcome::kFailed, palette::kFailed), 20);
  EXPECT_EQ(count(TaskOutcome::kSucceeded, palette::kFailed), 0);
}

// A goal area tints the floor inside its radius; a watched circle leaves the
// inside clear and dashes its rim.
TEST_F(RenderTest, GoalAreaAndWatchedCircle) {
  RenderOverlay overlay;
  TaskMark goal;
  goal.place = {7, 2};
  goal.has_place = true;
  goal.area = TaskArea::kGoal;
  goal.radius = 1.0;
  TaskMark watch = goal;
  watch.place = {4, 7.5};
  watch.area = TaskArea::kWatch;
  overlay.tasks = {goal, watch};
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const Color floor = RenderOptions{}.floor;
  EXPECT_FALSE(Same(PixelAt(image, {7.5, 2.3}), floor));
  EXPECT_TRUE(Same(PixelAt(image, {8.3, 2}), floor));
  EXPECT_TRUE(Same(PixelAt(image, {4.4, 7.8}), floor));  // inside the watched circle
  int rim = 0;
  for (int k = 0; k < 72; ++k) {
    const Color c = PixelAt(image, {4 + std::cos(k * M_PI / 36), 7.5 + std::sin(k * M_PI / 36)});
    rim += Bluish(c);
  }
  EXPECT_GT(rim, 20);  // dashed: about half the rim
  EXPECT_LT(rim, 60);
}

// A failed robot is crossed in the failure colour through its centre and
// no longer shows its fill there.
TEST_F(RenderTest, FailedRobotIsCrossedInTheFailureColour) {
  RenderOverlay overlay;
  overlay.failed_robots.push_back(0);
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  EXPECT_TRUE(Same(PixelAt(image, {2, 3}), palette::kFailed)) << Str(PixelAt(image, {2, 3}));
  const Image healthy = renderer_.Render(scene_.def, scene_.bodies);
  EXPECT_TRUE(Same(PixelAt(healthy, {2, 3}), kRed));
}

// Shapes are anti-aliased: across a body's edge the colour passes through
// values between the border's and the floor's; without anti-aliasing it
// jumps.
TEST_F(RenderTest, AntialiasedEdgesHaveIntermediateValues) {
  auto intermediates = [&](Renderer& renderer) {
    const Image image = renderer.Render(scene_.def, scene_.bodies);
    // A row through the pillar (gray, 6.5..7.5 m), rotated bodies aside.
    const int row = static_cast<int>(renderer.WorldToPixel(scene_.def.arena, {7, 7.13}).y);
    const int x0 = static_cast<int>(renderer.WorldToPixel(scene_.def.arena, {7.5, 7}).x) - 4;
    int n = 0;
    for (int x = x0; x < x0 + 9; ++x) {
      const Color c = image.At(x, row);
      const Color floor = RenderOptions{}.floor;
      n += c.r > 60 && c.r < floor.r - 10 && !Same(c, kGray);
    }
    return n;
  };
  RenderOptions hard;
  hard.antialias = false;
  Renderer aliased(hard);
  EXPECT_GE(intermediates(renderer_), 1);
  EXPECT_EQ(intermediates(aliased), 0);
  // A rotated box (the crate at 0.3 rad) has many blended edge pixels.
  const Image image = renderer_.Render(scene_.def, scene_.bodies);
  std::set<int> levels;
  const int row = static_cast<int>(renderer_.WorldToPixel(scene_.def.arena, {5, 5}).y);
  for (int x = 0; x < image.width; ++x) {
    const Color c = image.At(x, row);
    if (c.r > c.b + 20 && !Same(c, kBoxColor)) levels.insert(c.g);
  }
  EXPECT_GE(levels.size(), 3u);
}

// Labels are placed off the bodies and never leave the image: one beside a
// point at the top-right corner is moved inside, ids of robots at the edge
// stay whole.
TEST_F(RenderTest, LabelsStayInsideTheImageAndOffTheBodies) {
  RenderOverlay overlay;
  overlay.point_lines.push_back({0, {9.95, 9.95}, "a rather long task label", {0, 114, 178, 255}});
  overlay.point_lines.push_back({0, {5, 5}, "crate label", {0, 114, 178, 255}});  // on the crate
  scene_.bodies[2].pose = {9.9, 0.1, 0};
  scene_.bodies[2].id = "robot_at_the_edge";
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  ASSERT_EQ(renderer_.label_boxes().size(), 3u);
  for (const PixelBox& b : renderer_.label_boxes()) {
    EXPECT_GE(b.x0, 0);
    EXPECT_GE(b.y0, 0);
    EXPECT_LE(b.x1, image.width);
    EXPECT_LE(b.y1, image.height);
  }
  // The crate (0.4 m half extents, rotated) is not under its label.
  const Vec2 c = renderer_.WorldToPixel(scene_.def.arena, {5, 5});
  const double r = 0.57 * renderer_.PixelsPerMetre(scene_.def.arena);
  const PixelBox crate{static_cast<int>(c.x - r), static_cast<int>(c.y - r), static_cast<int>(c.x + r),
                       static_cast<int>(c.y + r)};
  const PixelBox label = renderer_.label_boxes()[1];
  EXPECT_FALSE(label.x0 < crate.x1 && crate.x0 < label.x1 && label.y0 < crate.y1 && crate.y0 < label.y1);
  // With a legend, labels keep out of its panel too.
  RenderOptions options;
  options.legend = true;
  Renderer with_legend(options);
  with_legend.Render(scene_.def, scene_.bodies, overlay);
  for (const PixelBox& b : with_legend.label_boxes()) EXPECT_LE(b.x1, with_legend.LegendPanel().x0);
}

// Trails fade from the newest point back to the oldest.
TEST_F(RenderTest, TrailsAreDrawnFadingTowardsTheOldestPoint) {
  RenderOverlay overlay;
  overlay.trails.push_back({0, {{2, 8}, {5, 8}, {8, 8}}, {0, 0, 0, 255}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const Color old_end = PixelAt(image, {2.5, 8}), new_end = PixelAt(image, {7.5, 8});
  EXPECT_LT(new_end.r, old_end.r) << Str(new_end) << " " << Str(old_end);
  EXPECT_LT(old_end.r, RenderOptions{}.floor.r);
}

// A scenario's scale decides the image size.
TEST(RenderScaleTest, ImageFitsTheArenaAtTheGivenScale) {
  ArenaDef arena;
  arena.width = 10;
  arena.height = 5;
  arena.wall_thickness = 0.1;
  RenderOptions options;
  options.legend = true;
  FitImageToScale(arena, 50, &options);
  EXPECT_EQ(options.width, 510 + 2 * options.margin + options.legend_width);
  EXPECT_EQ(options.height, 260 + 2 * options.margin);
  Renderer renderer(options);
  EXPECT_DOUBLE_EQ(renderer.PixelsPerMetre(arena), 50);
}

fs::path ScratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("coalesce_render_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST_F(RenderTest, PngRoundTripEqualsTheBuffer) {
  RenderOverlay overlay;
  overlay.time = 5;
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const fs::path dir = ScratchDir("png");
  const std::string path = (dir / "frame.png").string();
  WritePng(path, image);
  const Image back = ReadPng(path);
  EXPECT_EQ(back.width, image.width);
  EXPECT_EQ(back.height, image.height);
  EXPECT_EQ(back.rgb, image.rgb);
  WritePng(path, image, 9);
  EXPECT_EQ(ReadPng(path).rgb, image.rgb);
  EXPECT_THROW(WritePng((dir / "no_such_dir" / "x.png").string(), image), std::runtime_error);
  EXPECT_THROW(ReadPng((dir / "missing.png").string()), std::runtime_error);
  fs::remove_all(dir);
}

// The PNG color type byte of the file at `path` (IHDR starts at byte 8, its
// data at 16; the color type is data byte 9): 2 RGB, 3 indexed.
int PngColorType(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return -1;
  unsigned char head[26] = {0};
  const std::size_t n = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  return n == sizeof head ? head[25] : -1;
}

std::string FileBytes(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::string out;
  if (f == nullptr) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  std::fclose(f);
  return out;
}

// An image whose pixel i has color i (r, g, b from the low bits up) for
// i < colors, repeating after.
Image ColorRamp(int width, int height, int colors) {
  Image image(width, height);
  for (int i = 0; i < width * height; ++i) {
    const int c = i % colors;
    image.rgb[3 * i] = static_cast<std::uint8_t>(c & 0xff);
    image.rgb[3 * i + 1] = static_cast<std::uint8_t>((c >> 8) & 0xff);
    image.rgb[3 * i + 2] = static_cast<std::uint8_t>(37 * c & 0xff);
  }
  return image;
}

TEST_F(RenderTest, PngIsIndexedUpTo256ColorsAndRgbBeyond) {
  const fs::path dir = ScratchDir("png_colors");
  const std::string path = (dir / "f.png").string();
  // A rendered frame has few colors: indexed, and the same bytes every time.
  RenderOverlay overlay;
  overlay.fov_wedges.push_back({0, {0.2, 0, 0}, 90, 3.0, {60, 120, 255, 60}});
  const Image frame = renderer_.Render(scene_.def, scene_.bodies, overlay);
  WritePng(path, frame);
  EXPECT_EQ(PngColorType(path), 3);
  EXPECT_EQ(ReadPng(path).rgb, frame.rgb);
  const std::string first = FileBytes(path);
  WritePng(path, frame);
  EXPECT_EQ(FileBytes(path), first);
  // Exactly 256 colors still fit a palette; 257 do not.
  for (int colors : {1, 255, 256, 257, 5000}) {
    const Image ramp = ColorRamp(97, 61, colors);
    for (int level : {0, 1, 9}) {
      WritePng(path, ramp, level);
      EXPECT_EQ(PngColorType(path), colors <= 256 ? 3 : 2) << colors << " colors";
      EXPECT_EQ(ReadPng(path).rgb, ramp.rgb) << colors << " colors, level " << level;
    }
  }
  // One pixel, and a single row.
  const Image dot = ColorRamp(1, 1, 1);
  WritePng(path, dot);
  EXPECT_EQ(ReadPng(path).rgb, dot.rgb);
  const Image row = ColorRamp(300, 1, 300);
  WritePng(path, row);
  EXPECT_EQ(ReadPng(path).rgb, row.rgb);
  EXPECT_THROW(WritePng(path, frame, 10), std::runtime_error);
  Image broken(4, 4);
  broken.rgb.pop_back();
  EXPECT_THROW(WritePng(path, broken), std::runtime_error);
  fs::remove_all(dir);
}

bool HaveFfmpeg() {
  return std::system("ffmpeg -version >/dev/null 2>&1") == 0 &&
         std::system("ffprobe -version >/dev/null 2>&1") == 0;
}

std::string RunCapture(const std::string& command) {
  std::string out;
  std::FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

TEST_F(RenderTest, VideoOfAMovingRobotHasThirtyFrames) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const fs::path dir = ScratchDir("video");
  const std::string path = (dir / "run.mp4").string();
  RenderOptions small;
  small.width = 320;
  small.height = 240;
  Renderer renderer(small);
  VideoWriter video(path, 320, 240, VideoOptions{});
  RenderOverlay overlay;
  for (int i = 0; i < 30; ++i) {
    scene_.bodies[2].pose.x = 2 + 0.1 * i;
    overlay.time = i / 30.0;
    ASSERT_TRUE(video.WriteFrame(renderer.Render(scene_.def, scene_.bodies, overlay))) << video.error();
  }
  ASSERT_EQ(video.Close(), 0) << video.error();
  EXPECT_EQ(video.frames(), 30);
  EXPECT_EQ(RunCapture("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                       "stream=nb_read_frames -of csv=p=0 '" + path + "'"),
            "30");
  fs::remove_all(dir);
}

TEST_F(RenderTest, VideoPadsOddSizes) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const fs::path dir = ScratchDir("odd");
  const std::string path = (dir / "odd.mp4").string();
  {
    VideoWriter video(path, 101, 75);
    Image frame(101, 75);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(video.WriteFrame(frame)) << video.error();
    EXPECT_FALSE(video.WriteFrame(Image(100, 75)));  // wrong size is refused
    EXPECT_NE(video.error().find("expected 101x75"), std::string::npos) << video.error();
    EXPECT_NE(video.Close(), 0);
  }
  const std::string path2 = (dir / "odd2.mp4").string();
  VideoWriter video(path2, 101, 75);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(video.WriteFrame(Image(101, 75)));
  ASSERT_EQ(video.Close(), 0) << video.error();
  EXPECT_EQ(RunCapture("ffprobe -v error -select_streams v:0 -show_entries stream=width,height "
                       "-of csv=p=0 '" + path2 + "'"),
            "102,76");
  fs::remove_all(dir);
}

// The writer's conversion: BT.601 studio swing (the matrix of swscale's
// rgb24 -> yuv420p, which ffmpeg applied before), chroma the average of
// each 2 x 2 block, odd sizes padded with the edge.
TEST(VideoWriterTest, RgbToYuv420pGivesTheBt601Values) {
  struct Case {
    std::uint8_t r, g, b;
    int y, u, v;
  };
  // ITU-R BT.601's studio-swing values of the primaries, white and black.
  const Case cases[] = {{255, 255, 255, 235, 128, 128}, {0, 0, 0, 16, 128, 128}, {255, 0, 0, 81, 90, 240},
                        {0, 255, 0, 145, 54, 34},       {0, 0, 255, 41, 240, 110}, {128, 128, 128, 126, 128, 128}};
  for (const Case& c : cases) {
    Image frame(2, 2);
    for (std::size_t i = 0; i < frame.rgb.size(); i += 3) {
      frame.rgb[i] = c.r;
      frame.rgb[i + 1] = c.g;
      frame.rgb[i + 2] = c.b;
    }
    std::vector<std::uint8_t> yuv;
    RgbToYuv420p(frame, 2, 2, &yuv);
    ASSERT_EQ(yuv.size(), 6u);
    EXPECT_EQ(yuv[0], c.y) << int(c.r) << "," << int(c.g) << "," << int(c.b);
    EXPECT_EQ(yuv[3], c.y);
    EXPECT_EQ(yuv[4], c.u) << int(c.r) << "," << int(c.g) << "," << int(c.b);
    EXPECT_EQ(yuv[5], c.v) << int(c.r) << "," << int(c.g) << "," << int(c.b);
  }
  // 3 x 1, padded to 4 x 2: the last column and the only row repeat; the
  // chroma of the right block is the third pixel's (red), the left one
  // averages white and black.
  Image odd(3, 1);
  const std::uint8_t px[] = {255, 255, 255, 0, 0, 0, 255, 0, 0};
  std::copy(px, px + 9, odd.rgb.begin());
  std::vector<std::uint8_t> yuv;
  RgbToYuv420p(odd, 4, 2, &yuv);
  ASSERT_EQ(yuv.size(), 12u);
  const std::vector<std::uint8_t> luma(yuv.begin(), yuv.begin() + 8);
  EXPECT_EQ(luma, (std::vector<std::uint8_t>{235, 16, 81, 81, 235, 16, 81, 81}));
  EXPECT_EQ(yuv[8], 128);
  EXPECT_EQ(yuv[9], 90);
  EXPECT_EQ(yuv[10], 128);
  EXPECT_EQ(yuv[11], 240);
}

// A video decodes back to the frames sent: blocks of the palette's colours
// through the writer (lossless x264, crf 0) and ffmpeg's decoder come back
// within a few levels at each block's inside (chroma is shared by 2 x 2
// pixels, so block edges blur by design).
TEST_F(RenderTest, VideoDecodesToTheFramesSent) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed";
  const fs::path dir = ScratchDir("decode");
  const std::string path = (dir / "blocks.mp4").string();
  const Color colors[] = {palette::kOrange, palette::kSkyBlue, palette::kBluishGreen, palette::kYellow,
                          palette::kBlue,   palette::kVermillion, palette::kReddishPurple, {250, 250, 244}};
  Image frame(64, 32);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      const Color c = colors[(x / 16) + 4 * (y / 16)];
      std::uint8_t* p = frame.rgb.data() + (static_cast<std::size_t>(y) * 64 + x) * 3;
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  }
  VideoOptions lossless;
  lossless.crf = 0;
  {
    VideoWriter video(path, 64, 32, lossless);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(video.WriteFrame(frame)) << video.error();
    ASSERT_EQ(video.Close(), 0) << video.error();
  }
  const std::string raw = (dir / "decoded.rgb").string();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i '" + path + "' -frames:v 1 -f rawvideo -pix_fmt rgb24 '" + raw + "'").c_str()), 0);
  std::FILE* f = std::fopen(raw.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::vector<std::uint8_t> decoded(frame.rgb.size());
  ASSERT_EQ(std::fread(decoded.data(), 1, decoded.size(), f), decoded.size());
  std::fclose(f);
  int worst = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      if (x % 16 < 2 || x % 16 > 13 || y % 16 < 2 || y % 16 > 13) continue;  // block edges
      for (int k = 0; k < 3; ++k) {
        const std::size_t i = (static_cast<std::size_t>(y) * 64 + x) * 3 + k;
        worst = std::max(worst, std::abs(decoded[i] - frame.rgb[i]));
      }
    }
  }
  EXPECT_LE(worst, 3);
  fs::remove_all(dir);
}

TEST(VideoWriterTest, MissingFfmpegIsAClearError) {
  VideoOptions options;
  options.ffmpeg = "/nonexistent/bin/ffmpeg";
  try {
    VideoWriter video("/tmp/never.mp4", 64, 48, options);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
}

TEST(VideoWriterTest, FailingFfmpegReportsItsStatus) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  // An output folder that does not exist: ffmpeg starts, then fails.
  VideoWriter video("/nonexistent_dir_for_test/out.mp4", 64, 48);
  Image frame(64, 48);
  for (int i = 0; i < 3 && video.WriteFrame(frame); ++i) {
  }
  EXPECT_NE(video.Close(), 0);
  EXPECT_NE(video.error().find("exited with status"), std::string::npos) << video.error();
  EXPECT_NE(video.error().find("No such file or directory"), std::string::npos) << video.error();
}

// Frames are handed to a writer thread: WriteFrame returns while ffmpeg has
// not read a byte yet (a stand-in that reads only once told to), and Close
// delivers every queued frame.
TEST(VideoWriterTest, FramesAreQueuedWhileTheEncoderIsBusy) {
  const fs::path dir = fs::temp_directory_path() / ("coalesce-video-queue-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path go = dir / "go", script = dir / "slow-ffmpeg", got = dir / "bytes";
  {
    std::FILE* f = std::fopen(script.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "#!/bin/sh\nwhile [ ! -e '%s' ]; do sleep 0.01; done\nwc -c > '%s'\n", go.c_str(), got.c_str());
    std::fclose(f);
    fs::permissions(script, fs::perms::owner_all);
  }
  VideoOptions options;
  options.ffmpeg = script.string();
  VideoWriter video((dir / "out.mp4").string(), 640, 480, options);
  // The old writer blocked in the first write (a 64 kB pipe nobody reads).
  for (std::size_t i = 0; i < VideoWriter::kQueued; ++i) ASSERT_TRUE(video.WriteFrame(Image(640, 480)));
  EXPECT_FALSE(fs::exists(got));
  std::fclose(std::fopen(go.c_str(), "w"));
  ASSERT_EQ(video.Close(), 0) << video.error();
  std::FILE* f = std::fopen(got.c_str(), "r");
  ASSERT_NE(f, nullptr);
  long bytes = 0;
  ASSERT_EQ(std::fscanf(f, "%ld", &bytes), 1);
  std::fclose(f);
  // yuv420p: a byte and a half a pixel.
  EXPECT_EQ(bytes, static_cast<long>(VideoWriter::kQueued) * 640 * 480 * 3 / 2);
  fs::remove_all(dir);
}

// The frame rate and the x264 preset reach ffmpeg's command line (a
// stand-in that writes its arguments, one a line).
TEST(VideoWriterTest, FrameRateAndPresetReachTheEncoder) {
  const fs::path dir = fs::temp_directory_path() / ("coalesce-video-args-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path script = dir / "args-ffmpeg", got = dir / "args";
  {
    std::FILE* f = std::fopen(script.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fprintf(f, "#!/bin/sh\nprintf '%%s\\n' \"$@\" > '%s'\ncat > /dev/null\n", got.c_str());
    std::fclose(f);
    fs::permissions(script, fs::perms::owner_all);
  }
  VideoOptions options;
  options.ffmpeg = script.string();
  options.fps = 12.5;
  options.preset = "veryfast";
  options.crf = 30;
  VideoWriter video((dir / "out.mp4").string(), 64, 48, options);
  ASSERT_TRUE(video.WriteFrame(Image(64, 48)));
  ASSERT_EQ(video.Close(), 0) << video.error();
  std::vector<std::string> args;
  {
    std::FILE* f = std::fopen(got.c_str(), "r");
    ASSERT_NE(f, nullptr);
    char line[256];
    while (std::fgets(line, sizeof line, f)) args.emplace_back(line, std::strcspn(line, "\n"));
    std::fclose(f);
  }
  const auto after = [&](const std::string& flag) {
    for (std::size_t i = 0; i + 1 < args.size(); ++i) {
      if (args[i] == flag) return args[i + 1];
    }
    return std::string("(missing)");
  };
  EXPECT_EQ(after("-r"), "12.5");
  EXPECT_EQ(after("-preset"), "veryfast");
  EXPECT_EQ(after("-crf"), "30");
  EXPECT_EQ(after("-s"), "64x48");
  EXPECT_EQ(after("-pix_fmt"), "yuv420p");  // the frames come converted
  fs::remove_all(dir);
}

}  // namespace
}  // namespace coalesce::sim
