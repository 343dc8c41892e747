// The recorder's atomic output folder, events, trajectories and summary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/image.h"
#include "sim/json_value.h"
#include "sim/recorder.h"

namespace coalesce::sim {
namespace {

namespace fs = std::filesystem;

// A strict parser for the JSON the recorder writes, into JsonValue. Throws
// std::runtime_error on anything that is not one complete JSON value.
class JsonParser {
 public:
  static JsonValue Parse(const std::string& text) {
    JsonParser p(text);
    JsonValue v = p.Value();
    p.Space();
    if (p.pos_ != text.size()) p.Fail("trailing characters");
    return v;
  }

 private:
  explicit JsonParser(const std::string& text) : s_(text) {}
  [[noreturn]] void Fail(const std::string& why) {
    throw std::runtime_error("JSON: " + why + " at " + std::to_string(pos_) + " in " + s_);
  }
  void Space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Eat(char c) {
    Space();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  void Expect(char c) {
    if (!Eat(c)) Fail(std::string("expected '") + c + "'");
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\') {
        ++pos_;
        if (pos_ >= s_.size()) Fail("bad escape");
        const char e = s_[pos_];
        if (e == 'u') {
          pos_ += 4;
          out += '?';
        } else {
          out += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
        }
        ++pos_;
      } else {
        if (static_cast<unsigned char>(s_[pos_]) < 0x20) Fail("control character in string");
        out += s_[pos_++];
      }
    }
    Expect('"');
    return out;
  }
  JsonValue Value() {
    Space();
    if (pos_ >= s_.size()) Fail("unexpected end");
    const char c = s_[pos_];
    if (c == '{') {
      ++pos_;
      JsonValue obj = JsonValue::Object();
      if (Eat('}')) return obj;
      do {
        Space();
        const std::string key = String();
        Expect(':');
        if (obj.Find(key) != nullptr) Fail("duplicate key " + key);
        obj.Set(key, Value());
      } while (Eat(','));
      Expect('}');
      return obj;
    }
    if (c == '[') {
      ++pos_;
      JsonValue arr = JsonValue::Array();
      if (Eat(']')) return arr;
      do arr.Push(Value());
      while (Eat(','));
      Expect(']');
      return arr;
    }
    if (c == '"') return String();
    for (const char* word : {"true", "false", "null"}) {
      if (s_.compare(pos_, std::strlen(word), word) == 0) {
        pos_ += std::strlen(word);
        return word[0] == 'n' ? JsonValue() : JsonValue(word[0] == 't');
      }
    }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) Fail("bad value");
    pos_ += static_cast<std::size_t>(end - begin);
    return v;
  }

  const std::string& s_;
  std::size_t pos_ = 0;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

BodyState MakeBody(BodyKind kind, int index, const std::string& id, Pose2 pose) {
  BodyState b;
  b.kind = kind;
  b.index = index;
  b.id = id;
  b.shape.kind = ShapeKind::kBox;
  b.shape.half_extents = {0.2, 0.2};
  b.pose = pose;
  return b;
}

// A 16 x 12 gradient, so a PNG round trip has something to get wrong.
Image ReadyImage() {
  Image image(16, 12);
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 16; ++x) {
      std::uint8_t* p = &image.rgb[(y * 16 + x) * 3];
      p[0] = static_cast<std::uint8_t>(x * 16);
      p[1] = static_cast<std::uint8_t>(y * 20);
      p[2] = static_cast<std::uint8_t>((x + y) * 7);
    }
  }
  return image;
}

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("coalesce_recorder_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    out_ = (root_ / "run").string();
  }
  void TearDown() override { fs::remove_all(root_); }
  RunInfo Info() const { return {"scenarios/test.yaml", 7, "box2d"}; }

  fs::path root_;
  std::string out_;
};

TEST_F(RecorderTest, CommitRenamesTheStagingFolder) {
  std::string staging;
  {
    Recorder rec(out_, Info());
    staging = rec.staging_dir();
    EXPECT_EQ(staging, out_ + ".partial-" + std::to_string(::getpid()));
    EXPECT_TRUE(fs::is_directory(staging));
    EXPECT_FALSE(fs::exists(out_));
    rec.Record(0, {MakeBody(BodyKind::kRobot, 0, "r1", {1, 1, 0})});
    rec.Commit();
    EXPECT_TRUE(rec.committed());
  }
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out_) / "summary.json"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out_) / "events.jsonl"));
  EXPECT_TRUE(fs::is_regular_file(fs::path(out_) / "trajectories.csv"));
}

TEST_F(RecorderTest, AbortAndDestructorLeaveNothing) {
  {
    Recorder rec(out_, Info());
    rec.Record(0, {MakeBody(BodyKind::kRobot, 0, "r1", {1, 1, 0})});
    rec.Event(0, "started");
    rec.WriteSnapshot(0, Image(8, 8));
    rec.Abort();
    EXPECT_FALSE(fs::exists(rec.staging_dir()));
    rec.Abort();  // twice is harmless
  }
  EXPECT_FALSE(fs::exists(out_));
  {
    Recorder rec(out_, Info());
    rec.Event(0, "started");
    // A run that throws: the recorder goes out of scope without Commit.
  }
  EXPECT_FALSE(fs::exists(out_));
  EXPECT_TRUE(fs::is_empty(root_)) << "left behind: " << fs::directory_iterator(root_)->path();
}

TEST_F(RecorderTest, CommitReplacesAnExistingOutputOnlyAtTheEnd) {
  fs::create_directories(out_);
  std::ofstream(fs::path(out_) / "stale.txt") << "old run";
  {
    Recorder rec(out_, Info());
    rec.Record(0, {MakeBody(BodyKind::kRobot, 0, "r1", {1, 1, 0})});
    // Until Commit the old output is untouched.
    EXPECT_TRUE(fs::exists(fs::path(out_) / "stale.txt"));
    rec.Commit();
  }
  EXPECT_FALSE(fs::exists(fs::path(out_) / "stale.txt"));
  EXPECT_TRUE(fs::exists(fs::path(out_) / "summary.json"));
  // Nothing but the output folder remains next to it.
  int entries = 0;
  for (auto it = fs::directory_iterator(root_); it != fs::directory_iterator(); ++it) ++entries;
  EXPECT_EQ(entries, 1);

  // An aborted rerun keeps the previous output.
  {
    Recorder rec(out_, Info());
    rec.Abort();
  }
  EXPECT_TRUE(fs::exists(fs::path(out_) / "summary.json"));
}

TEST_F(RecorderTest, EventsAreJsonObjectsInTimeOrder) {
  {
    Recorder rec(out_, Info());
    rec.Event(0, "run_started");
    rec.Event(1.25, "contact_began", JsonValue::Object({{"a", "r1"}, {"b", "crate1"}, {"force", 3.5}}));
    rec.Event(1.25, "note", JsonValue::Object({{"text", "quote \" and \\ and\nnewline"}}));
    rec.Event(2.5, "task_done", JsonValue::Object().Set("task", "push_crate").Set("ok", true).Set("robots", JsonValue::Array({1, 2})));
    EXPECT_THROW(rec.Event(2.0, "late"), std::logic_error);
    EXPECT_THROW(rec.Event(3.0, "bad", JsonValue::Object({{"t", 1}})), std::invalid_argument);
    rec.Commit();
  }
  const std::vector<std::string> lines = Lines(ReadFile(fs::path(out_) / "events.jsonl"));
  ASSERT_EQ(lines.size(), 4u);
  double last_t = -1;
  std::vector<std::string> types;
  for (const std::string& line : lines) {
    const JsonValue v = JsonParser::Parse(line);
    ASSERT_TRUE(v.IsObject()) << line;
    ASSERT_EQ(v.keys().at(0), "t");
    ASSERT_EQ(v.keys().at(1), "type");
    EXPECT_GE(v.Find("t")->number(), last_t);
    last_t = v.Find("t")->number();
    types.push_back(v.Find("type")->string());
  }
  EXPECT_EQ(types, (std::vector<std::string>{"run_started", "contact_began", "note", "task_done"}));
  const JsonValue contact = JsonParser::Parse(lines[1]);
  EXPECT_EQ(contact.Find("t")->number(), 1.25);
  EXPECT_EQ(contact.Find("b")->string(), "crate1");
  EXPECT_EQ(contact.Find("force")->number(), 3.5);
  EXPECT_EQ(JsonParser::Parse(lines[2]).Find("text")->string(), "quote \" and \\ and\nnewline");
  EXPECT_EQ(JsonParser::Parse(lines[3]).Find("robots")->items().size(), 2u);
}

TEST_F(RecorderTest, DistancesMatchAScriptedSquarePath) {
  // Robot r1 drives a 2 m square in 1 cm steps at 60 Hz and turns on the
  // spot at the corners; the crate is pushed 1 m east while turning a full
  // turn; the obstacle is not tracked.
  RecorderOptions options;
  options.trajectory_rate = 10;
  Recorder rec(out_, Info(), options);
  std::vector<BodyState> bodies = {MakeBody(BodyKind::kObstacle, 0, "pillar", {8, 8, 0}),
                                   MakeBody(BodyKind::kObject, 0, "crate1", {5, 5, 0}),
                                   MakeBody(BodyKind::kRobot, 0, "r1", {1, 1, 0})};
  const double dt = 1.0 / 60.0;
  const int steps_per_side = 200;
  const Vec2 dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  std::int64_t step = 0;
  rec.Record(0, bodies);
  for (int side = 0; side < 4; ++side) {
    for (int i = 1; i <= steps_per_side; ++i) {
      ++step;
      BodyState& r = bodies[2];
      r.pose.x = (side == 0 ? 1 : side == 1 ? 3 : side == 2 ? 3 : 1) + dirs[side].x * 0.01 * i;
      r.pose.y = (side == 0 ? 1 : side == 1 ? 1 : side == 2 ? 3 : 3) + dirs[side].y * 0.01 * i;
      BodyState& c = bodies[1];
      const int k = side * steps_per_side + i;
      c.pose.x = 5 + 1.0 * k / (4 * steps_per_side);
      c.pose.theta = WrapAngle(2 * M_PI * k / (4 * steps_per_side));
      rec.Record(step * dt, bodies);
    }
    ++step;
    bodies[2].pose.theta = WrapAngle(bodies[2].pose.theta + M_PI / 2);
    rec.Record(step * dt, bodies);
  }
  ASSERT_EQ(rec.motions().size(), 2u);
  const BodyMotion& crate = rec.motions()[0];
  const BodyMotion& robot = rec.motions()[1];
  EXPECT_EQ(robot.id, "r1");
  EXPECT_NEAR(robot.distance, 8.0, 1e-9);
  EXPECT_NEAR(robot.displacement, 0.0, 1e-9);
  EXPECT_NEAR(robot.rotation, 2 * M_PI, 1e-9);
  EXPECT_EQ(crate.id, "crate1");
  EXPECT_NEAR(crate.displacement, 1.0, 1e-9);
  EXPECT_NEAR(crate.distance, 1.0, 1e-9);
  EXPECT_NEAR(crate.rotation, 2 * M_PI, 1e-9);

  rec.AddWarning("robot r2 stalled");
  rec.SetSection("tasks", JsonValue::Array({JsonValue::Object({{"id", "push_crate"}, {"outcome", "succeeded"}})}));
  rec.SetSection("expectations", JsonValue::Object({{"passed", 1}}));
  EXPECT_THROW(rec.SetSection("seed", 3), std::invalid_argument);
  EXPECT_EQ(rec.WriteSnapshot(5, ReadyImage()), "snapshots/t0005.00.png");
  rec.Commit();

  const JsonValue summary = JsonParser::Parse(ReadFile(fs::path(out_) / "summary.json"));
  EXPECT_EQ(summary.Find("scenario")->string(), "scenarios/test.yaml");
  EXPECT_EQ(summary.Find("seed")->number(), 7);
  EXPECT_EQ(summary.Find("engine")->string(), "box2d");
  EXPECT_EQ(summary.Find("steps")->number(), static_cast<double>(step));
  EXPECT_NEAR(summary.Find("duration")->number(), step * dt, 1e-12);
  const JsonValue& robots = *summary.Find("robots");
  ASSERT_EQ(robots.items().size(), 1u);
  EXPECT_NEAR(robots.items()[0].Find("distance")->number(), 8.0, 1e-9);
  const JsonValue& objects = *summary.Find("objects");
  ASSERT_EQ(objects.items().size(), 1u);
  EXPECT_NEAR(objects.items()[0].Find("displacement")->number(), 1.0, 1e-9);
  EXPECT_NEAR(objects.items()[0].Find("rotation_deg")->number(), 360.0, 1e-6);
  EXPECT_EQ(summary.Find("warnings")->items().at(0).string(), "robot r2 stalled");
  EXPECT_EQ(summary.Find("tasks")->items().at(0).Find("outcome")->string(), "succeeded");
  EXPECT_EQ(summary.Find("expectations")->Find("passed")->number(), 1);
  EXPECT_EQ(summary.Find("snapshots")->items().at(0).string(), "snapshots/t0005.00.png");
  EXPECT_EQ(summary.Find("video")->type(), JsonValue::Type::kNull);
  EXPECT_TRUE(fs::is_regular_file(fs::path(out_) / "snapshots" / "t0005.00.png"));
  EXPECT_EQ(ReadPng((fs::path(out_) / "snapshots" / "t0005.00.png").string()).rgb, ReadyImage().rgb);
}

TEST_F(RecorderTest, TrajectoryRowsAtTheConfiguredRate) {
  RecorderOptions options;
  options.trajectory_rate = 10;
  {
    Recorder rec(out_, Info(), options);
    std::vector<BodyState> bodies = {MakeBody(BodyKind::kWall, 0, "wall_s", {5, -0.05, 0}),
                                     MakeBody(BodyKind::kObject, 0, "crate1", {5, 5, 0}),
                                     MakeBody(BodyKind::kRobot, 0, "r1", {1, 1, 0})};
    for (int step = 0; step <= 60; ++step) {
      bodies[2].pose.x = 1 + 0.01 * step;
      rec.Record(step / 60.0, bodies);
    }
    rec.Commit();
  }
  const std::vector<std::string> lines = Lines(ReadFile(fs::path(out_) / "trajectories.csv"));
  ASSERT_EQ(lines.size(), 1u + 11u * 2u);  // t = 0, 0.1, ..., 1.0; crate and robot
  EXPECT_EQ(lines[0], "t,id,x,y,theta");
  EXPECT_EQ(lines[1], "0.000000,crate1,5.000000000,5.000000000,0.000000000");
  EXPECT_EQ(lines[2], "0.000000,r1,1.000000000,1.000000000,0.000000000");
  EXPECT_EQ(lines[4], "0.100000,r1,1.060000000,1.000000000,0.000000000");
  EXPECT_EQ(lines[22], "1.000000,r1,1.600000000,1.000000000,0.000000000");
}

TEST_F(RecorderTest, RecordRejectsAChangingBodyList) {
  Recorder rec(out_, Info());
  rec.Record(0, {MakeBody(BodyKind::kRobot, 0, "r1", {1, 1, 0})});
  EXPECT_THROW(rec.Record(0.1, {}), std::logic_error);
}

TEST_F(RecorderTest, VideoLandsInTheOutputFolder) {
  if (std::system("ffmpeg -version >/dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg not installed";
  {
    Recorder rec(out_, Info());
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(rec.AddVideoFrame(ReadyImage()));
    rec.Commit();
  }
  EXPECT_GT(fs::file_size(fs::path(out_) / "video.mp4"), 0u);
  const JsonValue summary = JsonParser::Parse(ReadFile(fs::path(out_) / "summary.json"));
  EXPECT_EQ(summary.Find("video")->string(), "video.mp4");
}

TEST_F(RecorderTest, SnapshotNames) {
  EXPECT_EQ(Recorder::SnapshotName(5), "snapshots/t0005.00.png");
  EXPECT_EQ(Recorder::SnapshotName(12.345), "snapshots/t0012.35.png");
  EXPECT_EQ(Recorder::SnapshotName(1234.5), "snapshots/t1234.50.png");
}

}  // namespace
}  // namespace coalesce::sim
