// Pixel-level checks of the off-screen renderer, PNG round trips and the
// ffmpeg video path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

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
  // The label beside the target point has purple pixels to its right.
  const Vec2 p = renderer_.WorldToPixel(scene_.def.arena, {2, 8});
  int purple = 0;
  for (int y = static_cast<int>(p.y) - 20; y < static_cast<int>(p.y); ++y) {
    for (int x = static_cast<int>(p.x) + 7; x < static_cast<int>(p.x) + 7 + TextWidth("push_crate", 2); ++x) {
      purple += Same(image.At(x, y), Color{170, 0, 170});
    }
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
  EXPECT_GT(dark_in_corner(image), 100);
  // "t = 12.50 s" is 11 glyphs of 6 x 2 px advance.
  EXPECT_EQ(TextWidth("t = 12.50 s", 2), (11 * 6 - 1) * 2);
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
  for (int y = static_cast<int>(p.y); y < static_cast<int>(p.y) + 14; ++y) {
    for (int x = static_cast<int>(p.x); x < static_cast<int>(p.x) + TextWidth("AB", 2); ++x) {
      blue += Same(image.At(x, y), Color{0, 0, 200});
    }
  }
  EXPECT_GT(blue, 40);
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

// The 5x7 font cells, drawn translucent: every lit cell is the same blended
// color (each pixel covered exactly once) and every unlit cell is floor.
TEST_F(RenderTest, GlyphCellsAreLitOnceEach) {
  const char* const kT[7] = {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."};
  const char* const k8[7] = {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."};
  const char* const kM[7] = {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"};
  RenderOverlay overlay;
  overlay.labels.push_back({{4, 9}, "T8M", {0, 0, 200, 128}});
  const Image image = renderer_.Render(scene_.def, scene_.bodies, overlay);
  const Vec2 p = renderer_.WorldToPixel(scene_.def.arena, {4, 9});
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  const int scale = RenderOptions{}.text_scale;
  const Color lit = image.At(x, y);  // top-left cell of 'T' is lit
  EXPECT_FALSE(Same(lit, RenderOptions{}.floor));
  EXPECT_GT(lit.b, lit.r);
  const char* const* glyphs[3] = {kT, k8, kM};
  int lit_pixels = 0;
  for (int g = 0; g < 3; ++g) {
    for (int row = 0; row < 7; ++row) {
      for (int col = 0; col < 5; ++col) {
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) {
            const Color c = image.At(x + (6 * g + col) * scale + dx, y + row * scale + dy);
            const bool on = glyphs[g][row][col] == '#';
            EXPECT_TRUE(Same(c, on ? lit : RenderOptions{}.floor))
                << "glyph " << g << " row " << row << " col " << col << " " << Str(c);
            lit_pixels += on;
          }
        }
      }
    }
  }
  EXPECT_EQ(lit_pixels, (11 + 17 + 18) * scale * scale);
}

TEST_F(RenderTest, RobotIdsBesideTheRobotAndClippedAtTheEdge) {
  const Image image = renderer_.Render(scene_.def, scene_.bodies);
  // "r1" is written up and to the right of the robot at (2, 3), in (20,20,20).
  const Vec2 c = renderer_.WorldToPixel(scene_.def.arena, {2, 3});
  const double r_px = 0.225 * renderer_.PixelsPerMetre(scene_.def.arena);
  int ink = 0;
  for (int y = static_cast<int>(c.y - r_px) - 8; y < static_cast<int>(c.y - r_px); ++y) {
    for (int x = static_cast<int>(c.x + r_px); x < static_cast<int>(c.x + r_px) + 14; ++x) {
      ink += Same(image.At(x, y), Color{20, 20, 20});
    }
  }
  EXPECT_GT(ink, 10);
  // Ids running past the right edge of a small image, one of them past the
  // top edge too (9 px/m, robots 2 px in radius, ids 1 px per cell: the
  // lower id's rows are 0..6, the upper one's -4..2).
  RenderOptions small;
  small.width = 120;
  small.height = 90;
  small.margin = 0;
  Renderer renderer(small);
  scene_.def.arena.walls = false;
  scene_.bodies[2].pose = {9.9, 9.0, 0};
  scene_.bodies[2].id = "r123456789";
  BodyState upper = scene_.bodies[2];
  upper.index = 1;
  upper.pose = {9.3, 9.5, 0};
  scene_.bodies.push_back(upper);
  const Image edge = renderer.Render(scene_.def, scene_.bodies);
  int right_ink = 0, top_ink = 0;
  for (int y = 0; y < 7; ++y) {
    for (int x = 110; x < 120; ++x) right_ink += Same(edge.At(x, y), Color{20, 20, 20});
  }
  for (int x = 95; x < 120; ++x) top_ink += Same(edge.At(x, 0), Color{20, 20, 20});
  EXPECT_GT(right_ink, 5);
  EXPECT_GE(top_ink, 3);
  // The upper id starts at column 102, its rows 5 and 6 on image rows 0 and
  // 1: the 'r' has only its stem there.
  EXPECT_TRUE(Same(edge.At(102, 0), Color{20, 20, 20})) << Str(edge.At(102, 0));
  EXPECT_TRUE(Same(edge.At(102, 1), Color{20, 20, 20})) << Str(edge.At(102, 1));
  EXPECT_FALSE(Same(edge.At(103, 0), Color{20, 20, 20})) << Str(edge.At(103, 0));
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

}  // namespace
}  // namespace coalesce::sim
