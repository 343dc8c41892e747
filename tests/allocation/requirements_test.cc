#include "allocation/requirements.h"

#include <algorithm>
#include <cstdint>

#include "allocation/instances.h"

#include <gtest/gtest.h>

#include "tests/allocation/test_util.h"

namespace coalesce::allocation {
namespace {

using testing::Dev;
using testing::DeviceRobot;
using testing::PusherSpace;

// Vig and Adams, Fig. 1: two pushers with bumpers, a watcher whose laser and
// camera must sit on one robot, and no robot doing two jobs.
Problem PusherWatcher() {
  Problem p;
  p.space = PusherSpace();
  p.robots = {
      DeviceRobot(p.space, "p1", {Dev("bumper", {{"push", 12}}), Dev("camera", {{"fov", 60}})}),
      DeviceRobot(p.space, "p2", {Dev("bumper", {{"push", 11}})}),
      DeviceRobot(p.space, "w1", {Dev("laser", {{"range", 8}}), Dev("camera", {{"fov", 60}})}),
      DeviceRobot(p.space, "l1", {Dev("laser", {{"range", 8}})}),
      DeviceRobot(p.space, "weak", {Dev("bumper", {{"push", 5}}), Dev("laser", {{"range", 3}}),
                                    Dev("camera", {{"fov", 30}})}),
  };
  Task t;
  t.id = "push";
  t.value = 10;
  t.needs = {Need{"push_a", "bumper", 1, {{"push", 10}}, 1},
             Need{"push_b", "bumper", 1, {{"push", 10}}, 1},
             Need{"watch_laser", "laser", 1, {}, 1}, Need{"watch_camera", "camera", 1, {}, 1}};
  t.constraints = {{Constraint::Kind::kSame, {"watch_laser", "watch_camera"}},
                   {Constraint::Kind::kDifferent, {"push_a", "push_b"}},
                   {Constraint::Kind::kDifferent, {"push_a", "watch_laser"}},
                   {Constraint::Kind::kDifferent, {"push_b", "watch_laser"}}};
  p.tasks.push_back(t);
  return p;
}

TEST(MeetsTaskTest, PusherWatcherNeedsSameAndDifferentRobots) {
  const Problem p = PusherWatcher();
  std::map<std::string, int> slots;
  std::string why;
  ASSERT_TRUE(MeetsTask(p, 0, {0, 1, 2}, &why, &slots)) << why;
  EXPECT_EQ(slots.at("push_a"), 0);
  EXPECT_EQ(slots.at("push_b"), 1);
  EXPECT_EQ(slots.at("watch_laser"), 2);
  EXPECT_EQ(slots.at("watch_camera"), 2);
  // Laser on l1, camera only on p1 (a pusher): `same` fails.
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1, 3}, &why));
  EXPECT_EQ(why, "no filling of the slots meets the locational constraints");
  // The weak robot's bumper is below min push 10 (eq. 8): one bumper short.
  EXPECT_FALSE(MeetsTask(p, 0, {0, 2, 4}, &why));
  EXPECT_EQ(why, "the devices cannot fill every slot (one device per slot)");
  // No bumper at all.
  EXPECT_FALSE(MeetsTask(p, 0, {2, 3}, &why));
  EXPECT_EQ(why, "needs 1 bumper (slot push_a), 0 qualifying device(s) in the coalition");
}

TEST(MeetsTaskTest, ADeviceFillsOneSlotOnly) {
  Problem p;
  p.space = PusherSpace();
  p.robots = {DeviceRobot(p.space, "a", {Dev("camera", {{"range", 5}})}),
              DeviceRobot(p.space, "b", {Dev("camera", {{"range", 3}}), Dev("camera", {{"range", 6}})})};
  Task t;
  t.id = "watch";
  t.needs = {Need{"", "camera", 2, {{"range", 4}}, 1}};
  p.tasks.push_back(t);
  std::string why;
  EXPECT_FALSE(MeetsTask(p, 0, {0}, &why));
  EXPECT_EQ(why, "needs 2 camera, 1 qualifying device(s) in the coalition");
  EXPECT_FALSE(MeetsTask(p, 0, {1}));  // one camera of b is too short-sighted
  EXPECT_TRUE(MeetsTask(p, 0, {0, 1}));
  p.tasks[0].needs[0].count = 3;
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1}));
  p.tasks[0].needs[0].min.clear();
  EXPECT_TRUE(MeetsTask(p, 0, {0, 1}));
  // Two needs of the same kind compete for the same devices.
  p.tasks[0].needs = {Need{"", "camera", 2, {}, 1}, Need{"x", "camera", 1, {{"range", 6}}, 1}};
  EXPECT_TRUE(MeetsTask(p, 0, {0, 1}));
  p.tasks[0].needs[0].min = {{"range", 4}};  // both range>=4 cameras: a, b#2; x needs b#2 too
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1}));
}

TEST(CombineResourcesTest, SumMaxMinPerDimension) {
  Problem p;
  p.space.dimensions = {{"lift", Combine::kSum, 0}, {"range", Combine::kMax, 0},
                        {"tolerance", Combine::kMin, 0}};
  Robot a, b, c;
  a.id = "a"; a.resources = {2, 5, 0.5};
  b.id = "b"; b.resources = {3, 8, 0.2};
  c.id = "c"; c.resources = {1, 1, 0.9};
  p.robots = {a, b, c};
  EXPECT_EQ(CombineResources(p, {0, 1, 2}), (std::vector<double>{6, 8, 0.2}));
  EXPECT_EQ(CombineResources(p, {2}), (std::vector<double>{1, 1, 0.9}));
  EXPECT_EQ(CombineResources(p, {}), (std::vector<double>{0, 0, 0}));
}

TEST(MeetsTaskTest, VectorsSizeAndBusy) {
  Problem p;
  p.space.dimensions = {{"lift", Combine::kSum, 0}, {"range", Combine::kMax, 0},
                        {"tolerance", Combine::kMin, 0}};
  const auto robot = [](const std::string& id, std::vector<double> res) {
    Robot r;
    r.id = id;
    r.resources = std::move(res);
    return r;
  };
  p.robots = {robot("a", {2, 5, 0.5}), robot("b", {3, 8, 0.2}), robot("c", {4, 1, 0.9})};
  Task t;
  t.id = "t";
  t.coalition_requires = {5, 6, 0.3};
  p.tasks.push_back(t);
  std::string why;
  EXPECT_FALSE(MeetsTask(p, 0, {0, 2}, &why));  // range: max(5, 1) < 6
  EXPECT_EQ(why, "coalition has range 5 < 6 required");
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1}, &why));  // tolerance: min 0.2 < 0.3
  EXPECT_EQ(why, "coalition has tolerance 0.2 < 0.3 required");
  p.tasks[0].coalition_requires = {5, 6, 0};
  EXPECT_TRUE(MeetsTask(p, 0, {0, 1}));
  EXPECT_TRUE(MeetsTask(p, 0, {0, 1, 2}));
  p.tasks[0].robot_requires = {0, 2, 0};
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1, 2}, &why));
  EXPECT_EQ(why, "robot c has range 1 < 2 required of every member");
  p.tasks[0].robot_requires.clear();
  p.tasks[0].max_size = 2;
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1, 2}, &why));
  EXPECT_EQ(why, "3 robots exceed max_size 2");
  EXPECT_TRUE(MeetsTask(p, 0, {1, 0}));
  p.robots[1].busy = true;
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1}, &why));
  EXPECT_EQ(why, "robot b is busy");
  EXPECT_FALSE(MeetsTask(p, 0, {}, &why));
  EXPECT_EQ(why, "the coalition is empty");
}

TEST(TaskCheckerTest, AnswersAsMeetsTaskOnRandomCoalitions) {
  // Every task of random device- and plain-form problems, random coalitions
  // of 1-5 robots in random order: the checker's yes/no is MeetsTask's.
  int yes = 0, no = 0;
  std::uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<int>(state >> 33);
  };
  for (int i = 0; i < 40; ++i) {
    InstanceOptions o;
    o.robots = 12;
    o.tasks = 4;
    o.device_form = i % 3 != 2;
    o.robot_types = i % 4 == 1 ? 4 : 0;
    const Problem p = RandomInstance(o, 300 + i);
    for (int t = 0; t < static_cast<int>(p.tasks.size()); ++t) {
      const TaskChecker checker(p, t);
      for (int c = 0; c < 200; ++c) {
        std::vector<int> robots;
        const int size = 1 + next() % 5;
        while (static_cast<int>(robots.size()) < size) {
          const int r = next() % o.robots;
          if (std::find(robots.begin(), robots.end(), r) == robots.end()) robots.push_back(r);
        }
        const bool expected = MeetsTask(p, t, robots);
        EXPECT_EQ(checker.Meets(robots), expected) << "instance " << i << " task " << t;
        std::vector<int> sorted = robots;
        std::sort(sorted.begin(), sorted.end());
        const std::vector<double> combined = CombineResources(p, sorted);
        EXPECT_EQ(checker.Meets(sorted, &combined), expected);
        (expected ? yes : no) += 1;
      }
    }
  }
  EXPECT_GT(yes, 500);  // both answers are exercised
  EXPECT_GT(no, 500);
}

}  // namespace
}  // namespace coalesce::allocation
