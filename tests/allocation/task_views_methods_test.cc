// One task, every method (issue 9), the methods' side: each method's view of
// the built-in task types' roles (task_views.h, "Per-method views"), and the
// methods that used to refuse such tasks now allocating them: leader-follower
// a constrained two-pusher task, hierarchical an exact match with its
// default parameters and no groups, iq-asymtre box_push and sentry tasks.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "allocation/hierarchical.h"
#include "allocation/leader_follower.h"
#include "allocation/method.h"
#include "allocation/requirements.h"
#include "allocation/task_views.h"
#include "tests/allocation/test_util.h"

namespace coalesce::allocation {
namespace {

using testing::Dev;

const std::vector<std::string> kSees = {"fiducial", "camera", "laser"};
const std::vector<std::string> kPose = {"gps", "odometry"};

// The built-in role tables (behaviors/), as literal Tasks.
Task BoxPush(int pushers) {
  Task t;
  t.id = "push";
  t.type = "box_push";
  t.value = 50;
  t.roles = {Role{"pusher", pushers, {Need{"", "bumper", 1, {}, 1}},
                  {InfoNeed{"target_pose", kSees, {}}, InfoNeed{"own_pose", kPose, {}}}}};
  return t;
}
Task Navigate(int followers) {
  Task t;
  t.id = "nav";
  t.type = "navigate";
  t.value = 50;
  t.roles = {Role{"leader", 1, {}, {InfoNeed{"own_pose", kPose, {}}}},
             Role{"follower", followers, {}, {InfoNeed{"own_pose", kPose, kSees}}}};
  return t;
}
Task Forage(int foragers, const std::string& type = "forage") {
  Task t;
  t.id = type;
  t.type = type;
  t.value = 50;
  t.roles = {Role{"forager", foragers, {},
                  {InfoNeed{"entity_pose", {"camera"}, {}}, InfoNeed{"own_pose", kPose, {}}}}};
  return t;
}
Task Sentry(int posts) {
  Task t;
  t.id = "watch";
  t.type = "sentry";
  t.value = 50;
  t.roles = {Role{"guard", posts, {},
                  {InfoNeed{"entity_pose", {"laser", "camera", "fiducial"}, {}},
                   InfoNeed{"own_pose", kPose, {}}}}};
  return t;
}
Task FindEntity() {
  Task t;
  t.id = "find";
  t.type = "find_entity";
  t.value = 50;
  t.roles = {Role{"seeker", 1, {},
                  {InfoNeed{"entity_pose", kSees, {}}, InfoNeed{"own_pose", kPose, {}}}}};
  return t;
}

ResourceSpace Space() {
  ResourceSpace s;
  s.kinds = {{"bumper", 2, {{"push", 20, Combine::kSum}}},
             {"fiducial", 3, {{"range", 8, Combine::kMax}, {"fov", 360, Combine::kMax}}},
             {"camera", 3, {{"range", 8, Combine::kMax}, {"fov", 360, Combine::kMax}}},
             {"laser", 3, {{"range", 8, Combine::kMax}, {"fov", 360, Combine::kMax}}},
             {"gps", 4, {}},
             {"odometry", 5, {}},
             {"comm", 5, {}}};
  FinishResourceSpace(s);
  return s;
}

Device Sensor(const std::string& kind) { return Dev(kind, {{"range", 6}, {"fov", 360}}); }

Robot At(const ResourceSpace& space, const std::string& id, double x, double y,
         std::vector<Device> devices) {
  Robot r = testing::DeviceRobot(space, id, std::move(devices));
  r.pose = Position{x, y, 0};
  return r;
}

// Pushers p1-p3 (bumper, camera, gps), scouts s1-s2 (laser, odometry), and
// d1 with two bumpers and a camera and gps: Chen et al.'s device counts let
// d1 push alone, the task's `different` constraint does not.
Problem Team(std::vector<Task> tasks) {
  Problem p;
  p.name = "views";
  p.space = Space();
  const Device bumper = Dev("bumper", {{"push", 10}});
  p.robots = {At(p.space, "p1", 0, 0, {bumper, Sensor("camera"), Dev("gps")}),
              At(p.space, "p2", 1, 0, {bumper, Sensor("camera"), Dev("gps")}),
              At(p.space, "p3", 9, 9, {bumper, Sensor("camera"), Dev("gps")}),
              At(p.space, "s1", 2, 0, {Sensor("laser"), Dev("odometry")}),
              At(p.space, "s2", 9, 8, {Sensor("laser"), Dev("odometry")})};
  p.tasks = std::move(tasks);
  return p;
}

std::set<std::string> Slots(const Task& t) {
  std::set<std::string> s;
  for (const Need& n : t.needs) s.insert(n.slot + ":" + n.kind);
  return s;
}

// ------------------------------------------------------------ the views

TEST(DeviceView, BoxPushGivesEachPusherItsBumperAndTheKindsItPerceivesWith) {
  const Problem p = Team({BoxPush(2)});
  const Task v = DeviceView(p, p.tasks[0]);
  // camera: 3 carriers, laser 2, fiducial 0; gps 3, odometry 2.
  EXPECT_EQ(Slots(v), (std::set<std::string>{"pusher1.bumper:bumper", "pusher2.bumper:bumper",
                                             "pusher1.target_pose:camera", "pusher2.target_pose:camera",
                                             "pusher1.own_pose:gps", "pusher2.own_pose:gps"}));
  ASSERT_EQ(v.constraints.size(), 3u);
  EXPECT_EQ(v.constraints[0].kind, Constraint::Kind::kSame);
  EXPECT_EQ(v.constraints[0].slots,
            (std::vector<std::string>{"pusher1.bumper", "pusher1.target_pose", "pusher1.own_pose"}));
  EXPECT_EQ(v.constraints[2].kind, Constraint::Kind::kDifferent);
  EXPECT_EQ(v.constraints[2].slots, (std::vector<std::string>{"pusher1.bumper", "pusher2.bumper"}));
  // Chen et al.'s key resource is the rarest kind the view needs: bumper.
  Problem vp = WithDeviceViews(p);
  const TaskConstraints c = BuildTaskConstraints(vp, 0);
  ASSERT_FALSE(c.needs.empty());
  EXPECT_EQ(vp.space.kinds[c.needs[0].kind].name, "bumper");
  EXPECT_EQ(c.needs[0].count, 2);
}

TEST(DeviceView, ATaskThatStatesItsNeedsIsItsOwnView) {
  Task t = BoxPush(2);
  t.needs = {Need{"pusher1", "bumper", 1, {}, 1}, Need{"pusher2", "bumper", 1, {}, 1}};
  t.constraints = {{Constraint::Kind::kDifferent, {"pusher1", "pusher2"}}};
  const Problem p = Team({t});
  const Task v = DeviceView(p, p.tasks[0]);
  // Nothing is added to what a file states (the papers' files read as
  // before); the role binding checks what the needs leave out.
  EXPECT_EQ(v.needs.size(), 2u);
  EXPECT_EQ(v.constraints.size(), 1u);
}

TEST(DeviceView, RolesWithoutDevicesGetTheirInformationSlots) {
  const Problem p = Team({Forage(2), Sentry(2), FindEntity(), Navigate(2)});
  EXPECT_EQ(Slots(DeviceView(p, p.tasks[0])),
            (std::set<std::string>{"forager1.entity_pose:camera", "forager1.own_pose:gps",
                                   "forager2.entity_pose:camera", "forager2.own_pose:gps"}));
  // laser (2 carriers) loses to camera (3) even though it is listed first.
  EXPECT_EQ(Slots(DeviceView(p, p.tasks[1])),
            (std::set<std::string>{"guard1.entity_pose:camera", "guard1.own_pose:gps",
                                   "guard2.entity_pose:camera", "guard2.own_pose:gps"}));
  EXPECT_EQ(Slots(DeviceView(p, p.tasks[2])),
            (std::set<std::string>{"seeker1.entity_pose:camera", "seeker1.own_pose:gps"}));
  // A follower takes a robot of its own: one with gps or with the fiducial
  // it derives its pose with (gps, the commonest of the two here).
  EXPECT_EQ(Slots(DeviceView(p, p.tasks[3])),
            (std::set<std::string>{"follower1.own_pose:gps", "follower2.own_pose:gps", "leader1.own_pose:gps"}));
  // A task without roles is its own view (the papers' files).
  Task plain = BoxPush(2);
  plain.roles.clear();
  EXPECT_TRUE(DeviceView(p, plain).needs.empty());
}

TEST(RenRequirement, DeviceCountsOfTheNeeds) {
  Task t = BoxPush(2);
  const Problem p0 = Team({t});
  Task v = DeviceView(p0, t);
  for (Need& n : v.needs) {
    if (n.kind == "bumper") n.min["push"] = 6;
  }
  const Problem p = Team({v});
  const std::vector<double> f = RenRequirement(p, p.tasks[0]);
  EXPECT_EQ(f[p.space.DimensionIndex("bumper")], 2);
  EXPECT_EQ(f[p.space.DimensionIndex("camera")], 2);
  EXPECT_EQ(f[p.space.DimensionIndex("gps")], 2);
  EXPECT_EQ(f[p.space.DimensionIndex("laser")], 0);
  EXPECT_EQ(f[p.space.DimensionIndex("bumper.push")], 0);  // minimums: the needs check's
}

TEST(IqExecutorViews, OneExecutorPerRoleInstance) {
  const std::vector<IqExecutorView> nav = IqExecutorViews(Navigate(2));
  ASSERT_EQ(nav.size(), 3u);
  EXPECT_EQ(nav[0].role, "leader");
  EXPECT_FALSE(nav[0].own_pose_via_teammate);
  EXPECT_EQ(nav[2].role, "follower");
  EXPECT_EQ(nav[2].instance, 2);
  EXPECT_TRUE(nav[2].own_pose_via_teammate);
  EXPECT_EQ(nav[2].own_pose_sources, kPose);
  const std::vector<IqExecutorView> push = IqExecutorViews(BoxPush(2));
  ASSERT_EQ(push.size(), 2u);
  ASSERT_EQ(push[1].perceived.size(), 1u);
  EXPECT_EQ(push[1].perceived[0].what, "target_pose");
  ASSERT_EQ(push[1].needs.size(), 1u);
  EXPECT_EQ(push[1].needs[0].kind, "bumper");
  EXPECT_EQ(IqExecutorViews(Forage(1)).size(), 1u);
  EXPECT_EQ(IqExecutorViews(Sentry(3)).size(), 3u);
  EXPECT_EQ(IqExecutorViews(FindEntity())[0].perceived[0].sources, kSees);
  const Problem p = Team({});
  EXPECT_EQ(IqExecutorShortfall(p.robots[0], push[0]), "");
  EXPECT_EQ(IqExecutorShortfall(p.robots[3], push[0]), "no bumper meeting the role's minimum");
}

// ------------------------------------------------------------ leader-follower

// Two pushers on different robots: d1 alone holds two bumpers, two cameras
// and two gps, which eq. 8 counts as enough, so (15) would pick {d1}; the
// roles' `different` constraint needs a second robot: the common check
// refines leader-follower's {d1} and drops exhaustive-15's.
TEST(LeaderFollowerRoles, AllocatesAConstrainedTwoPusherTask) {
  Problem p = Team({BoxPush(2)});
  const Device bumper = Dev("bumper", {{"push", 10}});
  std::vector<Device> two;
  for (Device d : {bumper, Sensor("camera"), Dev("gps")}) {
    for (int i = 1; i <= 2; ++i) {
      d.name = d.kind + std::to_string(i);
      two.push_back(d);
    }
  }
  p.robots.push_back(At(p.space, "d1", 0.5, 0.5, two));
  for (const char* method : {"leader-follower", "exhaustive-15"}) {
    SCOPED_TRACE(method);
    const Result r = RunMethod(method, p, Tree());
    ASSERT_EQ(r.assignments.size(), 1u) << (r.unassigned.empty() ? "" : r.unassigned[0].reason);
    const Assignment& a = r.assignments[0];
    EXPECT_EQ(a.robots.size(), 2u);
    std::string why;
    EXPECT_TRUE(MeetsTask(WithDeviceViews(p), 0, a.robots, &why)) << why;
    EXPECT_TRUE(MeetsTask(p, 0, a.robots, &why)) << why;
  }
}

// A task stated by hand with a locational constraint and a coalition vector
// (no roles), which leader-follower used to refuse.
TEST(LeaderFollowerRoles, ReadsLocationalConstraintsAndRequires) {
  Problem p = Team({});
  Task t;
  t.id = "t";
  t.value = 10;
  t.needs = {Need{"a", "bumper", 1, {}, 1}, Need{"b", "bumper", 1, {}, 1}};
  t.constraints = {{Constraint::Kind::kDifferent, {"a", "b"}}};
  t.coalition_requires.assign(p.space.dimensions.size(), 0);
  t.coalition_requires[p.space.DimensionIndex("laser")] = 1;
  p.tasks = {t};
  const Result r = RunMethod("leader-follower", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u) << r.unassigned[0].reason;
  // p1 and p2 push; s1 (within d = 3 m) brings the laser.
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1, 3}));
  bool refined = false;
  for (const TraceEntry& e : r.trace) refined |= e.step == "common check" && e.verdict == "refined";
  EXPECT_TRUE(refined);
}

// ------------------------------------------------------------ hierarchical

// No robot has a group; the task needs exactly what p1 and p2 have
// (degree 0). With the paper's window [0.5, 1.5] this was never allocated.
TEST(HierarchicalRoles, AllocatesAnExactMatchWithDefaultParamsAndNoGroups) {
  Problem p = Team({BoxPush(2)});
  p.tasks[0].roles[0].info.clear();  // bumpers only: {p1, p2} is an exact match
  for (int i = 0; i < 6; ++i) {
    p.robots.push_back(At(p.space, "x" + std::to_string(i), 5 + i * 0.2, 5, {Dev("odometry")}));
  }
  const Result r = RunMethod("hierarchical", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u) << r.unassigned[0].reason;
  EXPECT_NEAR(r.assignments[0].score, 0, 1e-12);
  const std::vector<int>& robots = r.assignments[0].robots;
  EXPECT_EQ(std::count_if(robots.begin(), robots.end(), [](int x) { return x <= 2; }), 2);
  // 11 robots in spatial groups of at most 6: a top manager over two groups.
  EXPECT_EQ(r.stats.extra.at("managers"), 3);
  EXPECT_EQ(r.stats.extra.at("layers"), 3);
}

TEST(HierarchicalRoles, SpatialGroupsAreCompactAndOfTheSetSize) {
  Problem p = Team({});
  p.robots.clear();
  for (int i = 0; i < 12; ++i) {
    p.robots.push_back(At(p.space, "r" + std::to_string(i), i % 2 == 0 ? 0.1 * i : 50 + 0.1 * i, 0,
                          {Dev("gps")}));
  }
  const auto paths = HierarchicalCoalition::SpatialGroups(p, 6);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(paths[i], (std::vector<std::string>{i % 2 == 0 ? "g1" : "g2"})) << i;
  }
  const HierarchicalCoalition::ManagerTree tree = HierarchicalCoalition::BuildManagerTree(p, 6);
  EXPECT_EQ(tree.managers.size(), 3u);
  EXPECT_EQ(HierarchicalCoalition::BuildManagerTree(p, 12).managers.size(), 1u);
}

// ------------------------------------------------------------ iq-asymtre

TEST(IqAsymtreRoles, AllocatesABoxPushWithRoles) {
  const Problem p = Team({BoxPush(2)});
  const Result r = RunMethod("iq-asymtre", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u) << r.unassigned[0].reason;
  const Assignment& a = r.assignments[0];
  ASSERT_EQ(a.slots.size(), 2u);
  EXPECT_NE(a.slots.at("pusher1"), a.slots.at("pusher2"));
  for (const auto& [slot, x] : a.slots) {
    EXPECT_LE(x, 2) << slot << ": only p1-p3 carry a bumper and a sensor";
  }
  EXPECT_EQ(a.robots.size(), 2u);
  // Motor 1 + gps PS 2 + the box's EPS 2, per pusher; quality 1.
  EXPECT_DOUBLE_EQ(a.details.at("cost"), 10);
}

TEST(IqAsymtreRoles, AllocatesASentryWithRolesAndRefusesRolesNobodyCanPlay) {
  Problem p = Team({Sentry(2), BoxPush(4)});
  p.tasks[1].id = "push4";
  const Result r = RunMethod("iq-asymtre", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  const Assignment& a = r.assignments[0];
  EXPECT_EQ(a.task, 0);
  EXPECT_EQ(a.slots.size(), 2u);
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_EQ(r.unassigned[0].task, 1);
  EXPECT_NE(r.unassigned[0].reason.find("no free robot can execute role pusher"), std::string::npos)
      << r.unassigned[0].reason;
}

// A forager localized through a teammate (F_G(self) <= F_G(X) + F_R(self, X)):
// f1 carries the camera the pucks need but no gps; g1's laser sees f1 and
// g1's gps position reaches f1 by comm. g1 cannot forage (no camera).
TEST(IqAsymtreRoles, ForagerOwnPoseThroughATeammate) {
  Problem p = Team({});
  Task t = Forage(1);
  t.roles[0].info[1].via_teammate = kSees;
  t.roles[0].info[1].sources = {"gps"};
  p.tasks = {t};
  p.robots = {At(p.space, "f1", 0, 0, {Sensor("camera"), Dev("comm", {{"range", 10}})}),
              At(p.space, "g1", 2, 0, {Sensor("laser"), Dev("gps"), Dev("comm", {{"range", 10}})})};
  const Result r = RunMethod("iq-asymtre", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u) << r.unassigned[0].reason;
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1}));
  EXPECT_EQ(r.assignments[0].slots.at("forager1"), 0);
  // Without the teammate route the forager has no own pose.
  p.tasks[0].roles[0].info[1].via_teammate = {};
  const Result alone = RunMethod("iq-asymtre", p, Tree());
  EXPECT_TRUE(alone.assignments.empty());
}

}  // namespace
}  // namespace coalesce::allocation
