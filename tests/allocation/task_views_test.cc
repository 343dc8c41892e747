// One task declaration, every method's view: needs derived from roles, the
// role binding, and RunMethod refusing a coalition that cannot play the roles.
#include "allocation/task_views.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "allocation/method.h"
#include "allocation/requirements.h"
#include "allocation/visibility.h"
#include "tests/allocation/test_util.h"

namespace coalesce::allocation {
namespace {

using testing::Dev;
using testing::DeviceRobot;

// box_push's table (behaviors/task_roles.cc): pushers with a bumper that see
// the box and know their pose.
Role Pusher(int count) {
  Need bumper;
  bumper.kind = "bumper";
  return {"pusher", count, {bumper},
          {{"target_pose", {"fiducial", "camera", "laser"}, {}}, {"own_pose", {"gps", "odometry"}, {}}}};
}

// Two pushers that see (a: fiducial, c: laser), one blind (b), one without
// a bumper (d). The space declares only bumpers, as a scenario would.
Problem PushProblem() {
  Problem p;
  p.space.kinds = {{"bumper", 1, {{"push", 20, Combine::kSum}}}};
  FinishResourceSpace(p.space);
  p.robots = {DeviceRobot(p.space, "a", {Dev("bumper", {{"push", 12}}), Dev("fiducial"), Dev("gps")}),
              DeviceRobot(p.space, "b", {Dev("bumper", {{"push", 12}}), Dev("gps")}),
              DeviceRobot(p.space, "c", {Dev("bumper", {{"push", 12}}), Dev("laser"), Dev("odometry")}),
              DeviceRobot(p.space, "d", {Dev("camera"), Dev("gps")})};
  Task t;
  t.id = "push";
  t.type = "box_push";
  t.value = 10;
  t.roles = {Pusher(2)};
  p.tasks.push_back(t);
  return p;
}

TEST(DeriveNeedsFromRolesTest, OneSlotPerDeviceAndInformationNeedBoundPerInstance) {
  Problem p = PushProblem();
  DeriveNeedsFromRoles(p, 0);
  const Task& t = p.tasks[0];
  std::vector<std::string> slots;
  for (const Need& n : t.needs) slots.push_back(n.slot);
  EXPECT_EQ(slots, (std::vector<std::string>{"pusher1.bumper", "pusher1.target_pose", "pusher1.own_pose",
                                             "pusher2.bumper", "pusher2.target_pose", "pusher2.own_pose"}));
  EXPECT_EQ(t.needs[1].kind, "fiducial");
  EXPECT_EQ(t.needs[1].alternatives, (std::vector<std::string>{"camera", "laser"}));
  ASSERT_EQ(t.constraints.size(), 3u);
  EXPECT_EQ(t.constraints[0].kind, Constraint::Kind::kSame);
  EXPECT_EQ(t.constraints[2].kind, Constraint::Kind::kDifferent);
  EXPECT_EQ(t.constraints[2].slots, (std::vector<std::string>{"pusher1.bumper", "pusher2.bumper"}));
  // The sensors the roles imply joined the resource space.
  for (const char* kind : {"fiducial", "camera", "laser", "gps", "odometry"}) {
    EXPECT_GE(p.space.KindIndex(kind), 0) << kind;
  }
  // The common check now reads the roles: the blind pusher cannot fill one.
  EXPECT_TRUE(MeetsTask(p, 0, {0, 2}));
  EXPECT_FALSE(MeetsTask(p, 0, {0, 1}));
  EXPECT_FALSE(MeetsTask(p, 0, {0, 3}));
}

TEST(BindRolesTest, BindsPushersThatSeeTheBoxAndSaysWhoCannot) {
  const Problem p = PushProblem();
  RoleBinding b = BindRoles(p, 0, {0, 2});
  ASSERT_TRUE(b.ok) << b.why;
  EXPECT_EQ(b.role_of.at(0), "pusher");
  EXPECT_EQ(b.role_of.at(2), "pusher");
  b = BindRoles(p, 0, {0, 1});
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.why,
            "1 of the coalition's 2 members can play pusher (2 needed): b has no fiducial, camera or laser "
            "for the target_pose");
  // Members beyond the instances play the first role they can, or none.
  b = BindRoles(p, 0, {0, 2, 3});
  ASSERT_TRUE(b.ok) << b.why;
  EXPECT_EQ(b.role_of.at(3), kSpareRole);
}

TEST(BindRolesTest, AFollowerWithoutPoseLocalizesThroughATeammateWithOne) {
  // navigate.cc's chain: a follower without gps derives its pose from its own
  // fiducial sighting of a teammate that has one (F_G(self) <= F_G(X) + F_R(self, X)).
  Problem p;
  p.robots = {DeviceRobot(p.space, "leader", {Dev("gps")}), DeviceRobot(p.space, "blind", {}),
              DeviceRobot(p.space, "eyes", {Dev("fiducial")}), DeviceRobot(p.space, "eyes2", {Dev("fiducial")})};
  Task t;
  t.id = "go";
  t.roles = {{"leader", 1, {}, {{"own_pose", {"gps"}, {}}}},
             {"follower", 2, {}, {{"own_pose", {"gps"}, {"fiducial"}}}}};
  p.tasks.push_back(t);
  // Without visibility, a teammate with gps is enough.
  RoleBinding b = BindRoles(p, 0, {0, 2, 3});
  ASSERT_TRUE(b.ok) << b.why;
  EXPECT_EQ(b.role_of.at(0), "leader");
  EXPECT_EQ(b.role_of.at(2), "follower");
  // A follower with no fiducial of its own cannot localize through anyone.
  b = BindRoles(p, 0, {0, 1, 2});
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.why,
            "its members cannot fill every role with a different robot: blind has no gps for the own_pose "
            "(nor a fiducial to derive it through a teammate)");
  // Nobody with a pose to derive one through.
  b = BindRoles(p, 0, {1, 2, 3});
  EXPECT_FALSE(b.ok);
}

TEST(RunMethodRolesTest, ACoalitionThatCannotPlayTheRolesIsTheMethodsInfeasibleAnswer) {
  // The task states its own needs (two bumpers on different robots), which
  // say nothing of seeing the box: Chen et al.'s needs pick {a, b} (fewest
  // robots, first in order), and b is blind.
  Problem p = PushProblem();
  Need bumper;
  bumper.kind = "bumper";
  bumper.slot = "push_a";
  p.tasks[0].needs = {bumper, bumper};
  p.tasks[0].needs[1].slot = "push_b";
  p.tasks[0].constraints = {{Constraint::Kind::kDifferent, {"push_a", "push_b"}}};
  for (int i = 0; i < 4; ++i)
    p.robots[i].pose = Position{1.0 * i, 0, 0};  // all within Chen et al.'s d
  Result r = RunMethod("exhaustive-15", p, Tree());
  EXPECT_TRUE(r.assignments.empty());
  ASSERT_EQ(r.unassigned.size(), 1u);
  EXPECT_EQ(r.unassigned[0].reason,
            "the method's coalition {a, b} cannot play the task's roles: 1 of the coalition's 2 members can "
            "play pusher (2 needed): b has no fiducial, camera or laser for the target_pose");
  // Vig and Adams' CSP solves the roles too (vig_adams.cc, stage 2): the
  // refused pair goes as a false positive does, and the next best, {a, c}, forms.
  r = RunMethod("vig-adams", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 2}));
  EXPECT_EQ(r.stats.extra.at("role_binding.rejects"), 1);
  // optimal searches the coalitions the binding accepts: {a, c}, though the
  // stated needs alone would take {a, b} as well.
  r = RunMethod("optimal", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 2}));
  // With the needs derived from the roles the same method finds {a, c}, and
  // the members arrive bound to their roles.
  p = PushProblem();
  DeriveNeedsFromRoles(p, 0);
  r = RunMethod("optimal", p, Tree());
  ASSERT_EQ(r.assignments.size(), 1u);
  EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 2}));
  EXPECT_EQ(r.assignments[0].roles.at(0), "pusher");
  EXPECT_EQ(r.assignments[0].roles.at(2), "pusher");
}

TEST(RequireMemberTest, EveryMethodTakesTheRobotATaskIsAbout) {
  // Zhang and Parker's "F navigates" (params.robot: F): F has no gps and
  // localizes through a leader. Without the member need every method sent a
  // leader alone (the roles count one leader, followers beyond it), and F
  // stayed where it was (zhang_parker_fig6_live). Two leaders, so the need,
  // not the count, decides.
  Problem p;
  p.space.kinds = {{"gps", 1, {}}, {"fiducial", 2, {}}};
  FinishResourceSpace(p.space);
  p.robots = {DeviceRobot(p.space, "L1", {Dev("gps"), Dev("fiducial")}),
              DeviceRobot(p.space, "L2", {Dev("gps"), Dev("fiducial")}),
              DeviceRobot(p.space, "F", {Dev("fiducial")})};
  for (int r = 0; r < 3; ++r) p.robots[r].pose = Position{1.0 * r, 0, 0};
  Task t;
  t.id = "nav_F";
  t.type = "navigate";
  t.value = 100;
  t.place = Position{5, 0, 0};
  t.roles = {{"leader", 1, {}, {{"own_pose", {"gps"}, {}}}},
             {"follower", 0, {}, {{"own_pose", {"gps"}, {"fiducial"}}}}};
  p.tasks.push_back(t);
  DeriveNeedsFromRoles(p, 0);
  RequireMember(p, 0, 2);
  ASSERT_EQ(p.tasks[0].needs.back().kind, "member:F");
  EXPECT_EQ(p.robots[2].devices.back().kind, "member:F");
  EXPECT_EQ(RequiredMember(p, p.tasks[0]), 2);
  EXPECT_FALSE(MeetsTask(p, 0, {0}));
  EXPECT_TRUE(MeetsTask(p, 0, {0, 2}));
  for (const char* method : {"leader-follower", "exhaustive-15", "vig-adams", "hierarchical", "optimal",
                             "optimal-ilp"}) {
    SCOPED_TRACE(method);
    const Result r = RunMethod(method, p, Tree());
    ASSERT_EQ(r.assignments.size(), 1u);
    const std::vector<int>& robots = r.assignments[0].robots;
    EXPECT_NE(std::find(robots.begin(), robots.end(), 2), robots.end());
    EXPECT_EQ(r.assignments[0].roles.at(2), "follower");
  }
}

// Zhang and Parker's Fig. 4 line as an allocation-only problem: F1
// navigates, and its fiducial (4 m, 180 degrees ahead) sees only F2, 2.5 m
// ahead; F2 sees F3, F3 the leader. A coalition {L, F1} has the devices but
// F1 would never get a fix; only the chain through F2 and F3 can carry the
// task out. X, a second gps robot behind F1, is seen by nobody.
Problem LineProblem() {
  Problem p;
  p.space.kinds = {{"gps", 1, {}},
                   {"fiducial", 2, {{"range", 10, Combine::kMax}, {"fov", 360, Combine::kMax}}}};
  FinishResourceSpace(p.space);
  const Device eye = Dev("fiducial", {{"range", 4}, {"fov", 180}});
  p.robots = {DeviceRobot(p.space, "L", {Dev("gps"), eye}), DeviceRobot(p.space, "F3", {eye}),
              DeviceRobot(p.space, "F2", {eye}), DeviceRobot(p.space, "F1", {eye}),
              DeviceRobot(p.space, "X", {Dev("gps"), eye})};
  const double xs[] = {8.5, 6.0, 3.5, 1.0, -4.0};
  for (int r = 0; r < 5; ++r) p.robots[r].pose = Position{xs[r], 0, 0};
  Task t;
  t.id = "nav_F1";
  t.type = "navigate";
  t.value = 100;
  t.place = Position{12, 0, 0};
  t.roles = {{"leader", 1, {}, {{"own_pose", {"gps"}, {}}}},
             {"follower", 0, {}, {{"own_pose", {"gps"}, {"fiducial"}}}}};
  p.tasks.push_back(t);
  DeriveNeedsFromRoles(p, 0);
  RequireMember(p, 0, 3);
  p.visibility = std::make_shared<GeometricVisibility>(p.robots);
  return p;
}

TEST(SightingChainTest, TheTasksOwnRobotNeedsAChainOfSightingsToASource) {
  const Problem p = LineProblem();
  RoleBinding b = BindRoles(p, 0, {0, 3});
  EXPECT_FALSE(b.ok);
  EXPECT_EQ(b.why,
            "F1, the task's own robot, can play none of its roles: leader: F1 has no gps for the "
            "own_pose; "
            "follower: F1 has no gps for the own_pose, and its fiducial sees no coalition member "
            "that has it, "
            "nor one that derives it so, in any direction");
  EXPECT_EQ(ChainFrontier(p, 0, {0, 3}), (std::vector<int>{2}));
  EXPECT_EQ(ChainFrontier(p, 0, {0, 2, 3}), (std::vector<int>{1}));
  EXPECT_EQ(ChainFrontier(p, 0, {0, 1, 2, 3}), std::nullopt);  // it binds
  b = BindRoles(p, 0, {0, 1, 2, 3});
  ASSERT_TRUE(b.ok) << b.why;
  EXPECT_EQ(b.role_of.at(3), "follower");
  // A follower turns on the spot to find its localizer (navigate.cc): F1
  // facing away from F2 still has its chain (Fig. 8's F3 and L3).
  Problem turned = p;
  turned.robots[3].pose->theta = 3.14159;
  turned.visibility = std::make_shared<GeometricVisibility>(turned.robots);
  EXPECT_FALSE(turned.visibility->Sees(3, 0, 2).has_value());
  EXPECT_TRUE(BindRoles(turned, 0, {0, 1, 2, 3}).ok);
  // Without sightings the devices alone decide, as before.
  Problem blind = p;
  blind.visibility = nullptr;
  EXPECT_TRUE(BindRoles(blind, 0, {0, 3}).ok);
}

TEST(SightingChainTest, ExactMethodsFindTheChainAndTheOthersSayWhyTheirsCannotPlay) {
  const Problem p = LineProblem();
  for (const char* method : {"optimal", "optimal-ilp", "hierarchical"}) {
    SCOPED_TRACE(method);
    const Result r = RunMethod(method, p, Tree());
    ASSERT_EQ(r.assignments.size(), 1u);
    EXPECT_EQ(r.assignments[0].robots, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(r.assignments[0].roles.at(3), "follower");
  }
  const Result ilp = RunMethod("optimal-ilp", p, Tree());
  EXPECT_EQ(ilp.stats.extra.at("proven_optimal"), 1);
  EXPECT_EQ(ilp.stats.extra.at("binding_cuts"), 2);  // F2 must join, then F3 (ChainFrontier)
  // Chen et al.'s and Vig and Adams' models see devices only: their
  // coalition {L, F1} is refused, with the reason.
  for (const char* method : {"leader-follower", "exhaustive-15", "vig-adams"}) {
    SCOPED_TRACE(method);
    const Result r = RunMethod(method, p, Tree());
    EXPECT_TRUE(r.assignments.empty());
    ASSERT_EQ(r.unassigned.size(), 1u);
    EXPECT_NE(r.unassigned[0].reason.find("cannot play the task's roles: F1, the task's own robot"),
              std::string::npos)
        << r.unassigned[0].reason;
  }
}

}  // namespace
}  // namespace coalesce::allocation
