// Sentry duty in real physics: two sentries walk to their posts, face the
// arena centre and watch with their lasers; a scripted robot walks through
// the arena (or stands still). Outcomes: when and where the intruder was
// reported against where it really was.
#include "behaviors/sentry.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "tests/behaviors/task_harness.h"

namespace coalesce::behaviors {
namespace {

using harness::TaskRun;

using harness::SentryType;

// An 8 x 8 m arena; sentries start 1 m from their posts; the intruder waits
// in the north-west corner.
sim::WorldDef SentryArena() {
  sim::WorldDef def;
  def.arena.width = 8;
  def.arena.height = 8;
  def.robot_types["sentry"] = SentryType();
  def.robot_types["walker"] = SentryType();
  def.robots.push_back(harness::Robot("s1", "sentry", {1.5, 2.5, 1.0}));
  def.robots.push_back(harness::Robot("s2", "sentry", {5.5, 1.5, 2.0}));
  def.robots.push_back(harness::Robot("intruder", "walker", {0.8, 6.0, 0.0}));
  return def;
}

TaskSpec SentryTask() {
  TaskSpec t;
  t.id = "sentry1";
  t.type = "sentry";
  t.posts = {{1.5, 1.5}, {6.5, 1.5}};
  t.numbers = {{"arena_width", 8}, {"arena_height", 8}};
  t.time_limit = 20;
  return t;
}

TEST(SentryTest, DetectsAnIntruderWalkingThroughTheArena) {
  TaskRun run(SentryArena(), 11);
  // It starts walking east at 0.4 m/s at t = 8 s, when both stand watch.
  run.Script(2, {{0.0, {0, 0}}, {8.0, {0.4, 0.4}}});
  SentryBehavior sentry;
  std::vector<sim::Vec2> intruder_at;  // per step
  std::vector<double> times;
  int watching_at_8 = -1;
  run.Run(sentry, SentryTask(), {run.MemberFor("s1", "sentry"), run.MemberFor("s2", "sentry")}, 20,
          [&] {
            const sim::Pose2 p = run.Robot(2).pose;
            intruder_at.push_back({p.x, p.y});
            times.push_back(run.World().Time());
            if (watching_at_8 < 0 && run.World().Time() >= 8.0) watching_at_8 = sentry.Watching();
          });
  const BehaviorStatus& s = sentry.Status();
  ASSERT_EQ(s.state, BehaviorState::kDone) << s.phase << ": " << s.reason;
  EXPECT_EQ(watching_at_8, 2);
  // Seen within two seconds of starting to move, not before.
  EXPECT_GT(sentry.DetectionTime(), 8.0);
  EXPECT_LT(sentry.DetectionTime(), 10.0);
  ASSERT_TRUE(sentry.Estimate().has_value());
  // The estimate lies on the intruder (radius 0.2 m) within half a metre.
  std::size_t k = 0;
  while (k + 1 < times.size() && times[k] < sentry.DetectionTime()) ++k;
  const sim::Vec2 truth = intruder_at[k];
  EXPECT_LT(std::hypot(sentry.Estimate()->x - truth.x, sentry.Estimate()->y - truth.y), 0.5)
      << s.reason << " truth " << truth.x << ", " << truth.y;
  EXPECT_EQ(run.Messages().Count("intruder"), 1);
  EXPECT_NE(s.reason.find("intruder"), std::string::npos);
  RecordProperty("reason", s.reason);
  // Both sentries stood at their posts.
  EXPECT_LT(std::hypot(run.Robot(0).pose.x - 1.5, run.Robot(0).pose.y - 1.5), 0.15);
  EXPECT_LT(std::hypot(run.Robot(1).pose.x - 6.5, run.Robot(1).pose.y - 1.5), 0.15);
}

TEST(SentryTest, ReportsNoIntruderWhenNothingMoves) {
  TaskRun run(SentryArena(), 11);
  run.Script(2, {{0.0, {0, 0}}});
  SentryBehavior sentry;
  // Walking to their posts, each sees the other move: that is the coalition,
  // not an intruder.
  run.Run(sentry, SentryTask(), {run.MemberFor("s1", "sentry"), run.MemberFor("s2", "sentry")}, 21);
  const BehaviorStatus& s = sentry.Status();
  EXPECT_EQ(s.state, BehaviorState::kFailed) << s.reason;
  EXPECT_EQ(s.phase, "timeout");
  EXPECT_NE(s.reason.find("no intruder (2 of 2 watching)"), std::string::npos) << s.reason;
  EXPECT_FALSE(sentry.Estimate().has_value());
  EXPECT_EQ(run.Messages().Count("intruder"), 0);
}

TEST(SentryTest, SameSeedSameTrajectory) {
  auto trace = [](std::uint64_t seed) {
    TaskRun run(SentryArena(), seed);
    run.Script(2, {{0.0, {0, 0}}, {8.0, {0.4, 0.4}}});
    SentryBehavior sentry;
    std::vector<std::uint64_t> hashes;
    run.Run(sentry, SentryTask(), {run.MemberFor("s1", "sentry"), run.MemberFor("s2", "sentry")}, 20,
            [&] { hashes.push_back(run.World().StateHash()); });
    return std::make_pair(hashes, sentry.DetectionTime());
  };
  const auto a = trace(11), b = trace(11);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, trace(12).first);
}

// After a repair: s1, whose laser died, still stands on its post (2, 2),
// watching (4, 4); the spare s3 comes from (0.8, 1.0). Its post moves 0.6 m
// from s1, turned from straight across the watch direction toward the
// watched area as far as its straight drive still passes s1 0.5 m off
// (from (0.3, 2.6) most of the way): it keeps more of the range the post
// had (straight across, as before, none), and it never touches s1.
TEST(SentryTest, APostOnADeadSentryMovesTowardTheAreaAsFarAsTheWayAllows) {
  sim::WorldDef def;
  def.arena.width = 8;
  def.arena.height = 8;
  def.robot_types["sentry"] = SentryType();
  def.robots.push_back(harness::Robot("s1", "sentry", {2.0, 2.0, M_PI / 4}));
  def.robots.push_back(harness::Robot("s3", "sentry", {0.3, 2.6, 0.0}));
  TaskRun run(def, 11);
  SentryBehavior sentry;
  TaskSpec task = SentryTask();
  task.posts = {{2.0, 2.0}};
  task.numbers = {{"centre_x", 4}, {"centre_y", 4}};
  task.blocked = {{2.0, 2.0}};
  task.time_limit = 15;
  double closest = 1e9;
  run.Run(sentry, task, {run.MemberFor("s3", "sentry")}, 15, [&] {
    const sim::Pose2 p = run.Robot(1).pose, d = run.Robot(0).pose;
    closest = std::min(closest, std::hypot(p.x - d.x, p.y - d.y));
  });
  const sim::Pose2 p = run.Robot(1).pose;
  const double ahead = ((p.x - 2.0) + (p.y - 2.0)) / std::sqrt(2.0);  // along the watch direction
  EXPECT_NEAR(std::hypot(p.x - 2.0, p.y - 2.0), 0.6, 0.15);
  EXPECT_GT(ahead, 0.3) << "at (" << p.x << ", " << p.y << ")";
  EXPECT_GT(closest, 0.45);
}

}  // namespace
}  // namespace coalesce::behaviors
