// Faults in the live loop: the fault monitor notices a dead drive and a
// silent device from commands and readings alone (synthetic readings), and
// the task manager, in real physics, drops the faulty member and repairs
// the task by reallocation, or fails it with the measured reason.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <optional>

#include "behaviors/fault_monitor.h"
#include "behaviors/task_manager.h"
#include "tests/behaviors/nav_harness.h"

namespace coalesce::behaviors {
namespace {

// One robot, wheel base 0.3 m, with a gps and a laser at 10 Hz and a bumper.
struct Synthetic {
  sim::WorldDef def;
  sim::DeviceDef gps, laser, bumper;
  sim::RobotReadings readings;

  Synthetic() {
    sim::RobotTypeDef t = testing::RoundRobot("bot", true);
    def.robot_types["bot"] = t;
    def.robots = {testing::Robot("a", "bot", {1, 1, 0})};
    gps.kind = "gps";
    gps.name = "gps";
    gps.attributes["rate"] = 10;
    laser.kind = "laser";
    laser.name = "laser";
    laser.attributes["rate"] = 10;
    bumper.kind = "bumper";
    bumper.name = "bumper";
    for (sim::DeviceDef* d : {&gps, &laser, &bumper})
      allocation::ResolveDeviceDefaults(d->kind, d->attributes);
    readings.robot = 0;
    readings.robot_id = "a";
    readings.devices.resize(3);
    readings.devices[0].name = "gps";
    readings.devices[0].kind = sim::DeviceKind::kGps;
    readings.devices[0].def = &gps;
    readings.devices[1].name = "laser";
    readings.devices[1].kind = sim::DeviceKind::kLaser;
    readings.devices[1].def = &laser;
    readings.devices[2].name = "bumper";
    readings.devices[2].kind = sim::DeviceKind::kBumper;
    readings.devices[2].def = &bumper;
  }
  // Readings at `time`: every device reports (the laser only when
  // `laser_alive`); the gps reads `pose` every 0.1 s.
  void Report(double time, sim::Pose2 pose, bool laser_alive = true, bool front_bump = false) {
    for (size_t i = 0; i < readings.devices.size(); ++i) {
      sim::DeviceReading& d = readings.devices[i];
      if (i == 1 && !laser_alive) {
        d.valid = false;
        continue;
      }
      const bool due = i == 2 || std::floor(time * 10 + 1e-9) > std::floor(d.stamp * 10 + 1e-9) ||
                       d.updates == 0;
      if (!due) continue;
      d.valid = true;
      d.stamp = time;
      ++d.updates;
      if (i == 0) d.pose.pose = pose;
      if (i == 2) d.bumper.contact = d.bumper.front = front_bump;
    }
  }
};

constexpr double kDt = 1.0 / 60;

// Drives the monitor for `seconds` from `start`: the robot is commanded
// `cmd`; `pose_at(t)` is where its gps says it is.
std::vector<FaultDetection> Drive(FaultMonitor& m, Synthetic& s, double start, double seconds,
                                  WheelCommand cmd, const std::function<sim::Pose2(double)>& pose_at,
                                  bool front_bump = false) {
  std::vector<FaultDetection> out;
  for (double t = start; t < start + seconds - 1e-9; t += kDt) {
    s.Report(t, pose_at(t), true, front_bump);
    const WheelCommand c = m.Probing(0) ? m.ProbeCommand(0) : cmd;
    m.Observe(t, 0, c, true, s.readings, &out);
  }
  return out;
}

std::vector<std::string> Hows(const std::vector<FaultDetection>& d) {
  std::vector<std::string> h;
  for (const FaultDetection& f : d) h.push_back(f.how);
  return h;
}

FaultMonitorOptions On() {
  FaultMonitorOptions o;
  o.enabled = true;
  return o;
}

TEST(FaultMonitorTest, ARobotThatIsCommandedButDoesNotMoveIsProbedThenStalled) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  // Commanded 0.3 m/s forward; the gps reads the same pose throughout.
  const auto found = Drive(m, s, 0, 4.0, {0.3, 0.3}, [](double) { return sim::Pose2{1, 1, 0}; });
  ASSERT_EQ(Hows(found), (std::vector<std::string>{"probe_started", "stalled"}));
  EXPECT_TRUE(m.Stalled(0));
  EXPECT_NE(found[1].detail.find("reverse probe moved it 0.000 m"), std::string::npos)
      << found[1].detail;
}

// A dead drive's gps fixes scatter by some 5 cm round where it stands; the
// probe's samples, kept once it is found stalled, average that out: the
// coalition re-plans round the robot from MeanPose (fails when the samples
// are dropped with the probe, as they were).
TEST(FaultMonitorTest, AStalledRobotsMeanPoseIsWhereItStands) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  const auto noisy = [](double t) {
    return sim::Pose2{1 + 0.05 * std::sin(97.3 * t), 1 + 0.05 * std::cos(53.1 * t),
                      0.5 + 0.02 * std::sin(71.7 * t)};
  };
  const auto found = Drive(m, s, 0, 4.0, {0.3, 0.3}, noisy);
  ASSERT_EQ(Hows(found), (std::vector<std::string>{"probe_started", "stalled"}));
  const std::optional<sim::Pose2> mean = m.MeanPose(0);
  ASSERT_TRUE(mean.has_value());
  EXPECT_LT(std::hypot(mean->x - 1, mean->y - 1), 0.02);
  EXPECT_NEAR(mean->theta, 0.5, 0.01);
}

TEST(FaultMonitorTest, TheProbeCommandsTheOppositeMotion) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  Drive(m, s, 0, 2.2, {0.3, 0.3}, [](double) { return sim::Pose2{1, 1, 0}; });
  ASSERT_TRUE(m.Probing(0));
  EXPECT_LT(m.ProbeCommand(0).left, 0);
  EXPECT_LT(m.ProbeCommand(0).right, 0);
  // A pure turn to the left is probed by a turn to the right while backing off.
  Synthetic s2;
  FaultMonitor m2(s2.def, On());
  Drive(m2, s2, 0, 2.2, {-0.2, 0.2}, [](double) { return sim::Pose2{1, 1, 0}; });
  ASSERT_TRUE(m2.Probing(0));
  EXPECT_GT(m2.ProbeCommand(0).left, m2.ProbeCommand(0).right);
  EXPECT_LT(m2.ProbeCommand(0).left + m2.ProbeCommand(0).right, 0);
}

TEST(FaultMonitorTest, ABlockedRobotThatBacksOffInTheProbeIsHealthy) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  // Against an obstacle for 2 s (no bumper on that side reports it), then it
  // follows the probe backwards at 0.2 m/s.
  double probe_start = -1;
  std::vector<FaultDetection> out;
  for (double t = 0; t < 4.0; t += kDt) {
    if (m.Probing(0) && probe_start < 0) probe_start = t;
    const double x = probe_start < 0 ? 1.0 : 1.0 - 0.2 * (t - probe_start);
    s.Report(t, {x, 1, 0});
    m.Observe(t, 0, m.Probing(0) ? m.ProbeCommand(0) : WheelCommand{0.3, 0.3}, true, s.readings,
              &out);
  }
  EXPECT_GE(probe_start, 0);
  EXPECT_EQ(Hows(out), (std::vector<std::string>{"probe_started", "probe_cleared"}));
  EXPECT_FALSE(m.Stalled(0));
}

// A spare wedged against a dead robot's face, told to turn in place, is
// probed with a back-off and a turn; pressed on that face it gives 40 % of
// the back-off and 45 % of the turn: blocked, not broken (it was judged
// stalled when either half alone had to reach one half, and the task failed
// for want of a coalition). A drive that gives a tenth of each is stalled.
TEST(FaultMonitorTest, ATurnProbeThatGivesPartOfEachMotionIsHealthy) {
  const double wheel_base = Synthetic().def.robot_types["bot"].wheel_base;
  for (const double give : {0.42, 0.1}) {
    SCOPED_TRACE(give);
    Synthetic s;
    FaultMonitor m(s.def, On());
    double probe_start = -1;
    std::vector<FaultDetection> out;
    for (double t = 0; t < 4.0; t += kDt) {
      if (m.Probing(0) && probe_start < 0) probe_start = t;
      const double dt = probe_start < 0 ? 0 : t - probe_start;
      // The probe asks for 0.2 m/s back and 0.2 / wheel_base rad/s right.
      const double back = (give < 0.2 ? give : 0.40) * 0.2 * dt;
      const double turn = (give < 0.2 ? give : 0.45) * 0.2 / wheel_base * dt;
      s.Report(t, {1.0 - back, 1, -turn});
      m.Observe(t, 0, m.Probing(0) ? m.ProbeCommand(0) : WheelCommand{-0.2, 0.2}, true, s.readings,
                &out);
    }
    ASSERT_GE(probe_start, 0);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[1].how, give < 0.2 ? "stalled" : "probe_cleared") << out[1].detail;
  }
}

TEST(FaultMonitorTest, AFrontBumpWhileDrivingForwardIsBlockedNotSuspect) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  const auto found =
      Drive(m, s, 0, 4.0, {0.3, 0.3}, [](double) { return sim::Pose2{1, 1, 0}; }, true);
  EXPECT_TRUE(found.empty());
}

// A forager that died carrying has its puck at its bumper: a 0.2 kg puck
// gives way to any drive, so pressing on one that does not move is no block
// and the dead drive is probed and found stalled within stall_window +
// probe_time (it was read as blocked until its behavior backed off, 2.5-8 s
// late). A 10 kg crate at the bumper still blocks.
TEST(FaultMonitorTest, APuckAtTheBumperDoesNotHideADeadDrive) {
  for (const double mass : {0.2, 10.0}) {
    SCOPED_TRACE(mass);
    Synthetic s;
    sim::ObjectDef object;
    object.id = "o";
    object.mass = mass;
    s.def.objects = {object};
    FaultMonitor m(s.def, On());
    sim::BodyState body;
    body.kind = sim::BodyKind::kObject;
    body.index = 0;
    m.NoteBodies({body});
    s.readings.devices[2].bumper.contacts = {{0, {0.2, 0}, sim::BumpSide::kFront}};
    const auto found =
        Drive(m, s, 0, 4.0, {0.3, 0.3}, [](double) { return sim::Pose2{1, 1, 0}; }, true);
    if (mass < 1) {
      EXPECT_EQ(Hows(found), (std::vector<std::string>{"probe_started", "stalled"}));
    } else {
      EXPECT_TRUE(found.empty());
    }
  }
}

// The probe is measured between the mean times of its averaged ends (1.0 s
// of a 1.5 s probe): f3 of fault_forage seed 8, wedged on a teammate, backed
// off at 70 % of the probe's speed and was judged stalled against the whole
// probe's 0.3 m. Fixes that drift 0.11 m, gps noise, still read stalled.
TEST(FaultMonitorTest, AProbeIsMeasuredOverTheTimesItsEndsStandFor) {
  for (const double speed : {0.14, 0.11}) {
    SCOPED_TRACE(speed);
    Synthetic s;
    FaultMonitor m(s.def, On());
    double probe_start = -1;
    std::vector<FaultDetection> out;
    for (double t = 0; t < 4.0; t += kDt) {
      if (m.Probing(0) && probe_start < 0) probe_start = t;
      const double x = probe_start < 0 ? 1.0 : 1.0 - speed * (t - probe_start);
      s.Report(t, {x, 1, 0});
      m.Observe(t, 0, m.Probing(0) ? m.ProbeCommand(0) : WheelCommand{0.3, 0.3}, true, s.readings,
                &out);
    }
    ASSERT_GE(probe_start, 0);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[1].how, speed > 0.12 ? "probe_cleared" : "stalled") << out[1].detail;
  }
}

TEST(FaultMonitorTest, ARobotThatMovesAsCommandedOrIsNotCommandedIsNeverSuspect) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  auto found = Drive(m, s, 0, 5.0, {0.3, 0.3}, [](double t) { return sim::Pose2{1 + 0.3 * t, 1, 0}; });
  EXPECT_TRUE(found.empty());
  // Standing still when told to stand still.
  found = Drive(m, s, 5.0, 5.0, {0, 0}, [](double) { return sim::Pose2{2.5, 1, 0}; });
  EXPECT_TRUE(found.empty());
  // Told to move for half a second only, then to stop: not a stall.
  found = Drive(m, s, 10.0, 0.5, {0.5, 0.5}, [](double) { return sim::Pose2{2.5, 1, 0}; });
  const auto more = Drive(m, s, 10.5, 3.0, {0, 0}, [](double) { return sim::Pose2{2.5, 1, 0}; });
  EXPECT_TRUE(found.empty());
  EXPECT_TRUE(more.empty());
}

// A pusher turns a little on the spot (align: 0.2 rad/s, not enough turn to
// count), then sets off at 0.2 m/s, its drive 0.4 s behind the command. A
// window holding both had 0.19 m commanded and 0.11 m moved: it was probed
// as the push began (fault_midpush seed 50), and the push failed.
TEST(FaultMonitorTest, ATurnOnTheSpotThenASlowStartIsNotSuspect) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  const double w = 0.2, half = 0.5 * w * s.def.robot_types["bot"].wheel_base;
  auto found = Drive(m, s, 0, 1.0, {-half, half}, [&](double t) {
    return sim::Pose2{1, 1, w * t};
  });
  const auto more = Drive(m, s, 1.0, 1.6, {0.2, 0.2}, [&](double t) {
    return sim::Pose2{1 + 0.2 * std::max(0.0, t - 1.4), 1, w};
  });
  found.insert(found.end(), more.begin(), more.end());
  EXPECT_TRUE(found.empty()) << found.front().how << ": " << found.front().detail;
  // A drive dead from the start of the same drive is still found.
  const auto dead = Drive(m, s, 2.6, 4.0, {0.2, 0.2}, [&](double) {
    return sim::Pose2{1.24, 1, w};
  });
  EXPECT_EQ(Hows(dead), (std::vector<std::string>{"probe_started", "stalled"}));
}

TEST(FaultMonitorTest, AWatchdogProbeTellsADeadDriveFromAHealthyOne) {
  // When a behavior gives up, its members are probed whatever their history:
  // one that backs off is healthy, one that does not is stalled.
  for (const bool healthy : {true, false}) {
    SCOPED_TRACE(healthy ? "healthy" : "dead");
    Synthetic s;
    FaultMonitor m(s.def, On());
    s.Report(0, {2, 1, 0});
    ASSERT_TRUE(m.StartProbe(0, 0, s.readings));
    EXPECT_FALSE(m.StartProbe(0, 0, s.readings));  // already probing
    EXPECT_LT(m.ProbeCommand(0).left, 0);
    const auto found = Drive(m, s, kDt, 2.0, {}, [&](double t) {
      return sim::Pose2{healthy ? 2 - 0.2 * t : 2.0, 1, 0};
    });
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].how, healthy ? "probe_cleared" : "stalled");
    EXPECT_EQ(m.Stalled(0), !healthy);
  }
}

TEST(FaultMonitorTest, ADeviceSilentForMoreThanFivePeriodsIsLostOnce) {
  Synthetic s;
  FaultMonitor m(s.def, On());
  std::vector<FaultDetection> out;
  double detected = -1;
  for (double t = 0; t < 3.0; t += kDt) {
    s.Report(t, {1, 1, 0}, /*laser_alive=*/t < 1.0);
    const size_t before = out.size();
    m.Observe(t, 0, {}, false, s.readings, &out);
    if (out.size() > before && detected < 0) detected = t;
  }
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].how, "silent_device");
  EXPECT_EQ(out[0].device, "laser");
  EXPECT_EQ(out[0].kind, "laser");
  // The last scan was at t = 0.9 s: lost just after 0.9 + 5 / 10 s.
  EXPECT_GT(detected, 1.4);
  EXPECT_LT(detected, 1.4 + 2 * kDt);
  EXPECT_EQ(m.LostDevices(0), (std::vector<std::string>{"laser"}));
}

using testing::Live;

// The live loop in physics: robots a and b (gps, odometry, laser, fiducial,
// bumper) in an empty 8 x 6 arena, one navigate task to (7, 3) needing gps.
Live MakeLive(bool b_has_gps) {
  Live l;
  l.def.arena.width = 8;
  l.def.arena.height = 6;
  l.def.robot_types["gps_bot"] = testing::RoundRobot("gps_bot", true);
  l.def.robot_types["plain_bot"] = testing::RoundRobot("plain_bot", false);
  l.def.robots = {testing::Robot("a", "gps_bot", {1, 3, 0}),
                  testing::Robot("b", b_has_gps ? "gps_bot" : "plain_bot", {1, 1, 0})};
  testing::AddGpsNavigateTask(&l, {7, 3}, 28);
  return l;
}

struct Outcome {
  std::vector<TaskEvent> events;
  std::vector<TaskRecord> records;
  TaskCounts counts;
  sim::Pose2 a, b;
};

// Runs `seconds`; at `stop_at` (< 0: never) the robot the task drives has
// its drive stopped, at `kill_at` its gps (the kind the task needs) is killed.
// `kill_robot` >= 0 names the robot whose gps dies instead.
Outcome RunLive(Live& l, double seconds, double stop_at, double kill_at = -1, int kill_robot = -1) {
  testing::LiveOptions options;
  options.fault_monitor = true;
  testing::LiveLoop loop(l, 1, options);
  if (stop_at >= 0) loop.Fault(testing::StopServing("go", stop_at));
  if (kill_at >= 0) {
    live::FaultSpec kill = testing::KillDevice(kill_robot, "gps", kill_at);
    if (kill_robot < 0) kill.task = "go";  // whoever serves the task then
    loop.Fault(kill);
  }
  Outcome out;
  out.events = loop.Run(seconds);
  out.records = loop.Manager().Records();
  out.counts = loop.Manager().Counts();
  out.a = loop.RobotPose(0);
  out.b = loop.RobotPose(1);
  return out;
}

const TaskEvent* FindEvent(const Outcome& o, const std::string& type) {
  for (const TaskEvent& e : o.events) {
    if (e.type == type) return &e;
  }
  return nullptr;
}

TEST(TaskRepairTest, AStoppedMemberIsNoticedDroppedAndReplacedAndTheTaskStillSucceeds) {
  Live l = MakeLive(true);
  const Outcome o = RunLive(l, 25, 3.0);
  const TaskEvent* detected = FindEvent(o, "fault_detected");
  ASSERT_NE(detected, nullptr);
  EXPECT_EQ(detected->texts.at("how"), "stalled");
  ASSERT_EQ(detected->robots.size(), 1u);
  const std::string victim = detected->robots[0];
  // Noticed within a window, a probe and a little coasting.
  ASSERT_TRUE(detected->numbers.count("delay"));
  EXPECT_GT(detected->numbers.at("delay"), 1.5);
  EXPECT_LT(detected->numbers.at("delay"), 4.5);
  const TaskEvent* repaired = FindEvent(o, "task_repaired");
  ASSERT_NE(repaired, nullptr);
  ASSERT_EQ(repaired->robots.size(), 1u);
  EXPECT_NE(repaired->robots[0], victim);
  ASSERT_EQ(o.records.size(), 1u);
  EXPECT_EQ(o.records[0].state, TaskState::kSucceeded) << o.records[0].reason;
  EXPECT_EQ(o.records[0].failed_members, std::vector<std::string>{victim});
  EXPECT_EQ(o.records[0].repairs, 1);
  // The replacement is at the goal in the world; the victim stayed behind.
  const sim::Pose2 spare = victim == "a" ? o.b : o.a;
  const sim::Pose2 dead = victim == "a" ? o.a : o.b;
  EXPECT_LT(std::hypot(spare.x - 7, spare.y - 3), 0.35);
  EXPECT_GT(std::hypot(dead.x - 7, dead.y - 3), 3.0);
  EXPECT_EQ(o.counts.completed, 1);
  EXPECT_EQ(o.counts.completed_despite_faults, 1);
  EXPECT_EQ(o.counts.faults_injected, 1);
  EXPECT_EQ(o.counts.faults_detected, 1);
  EXPECT_EQ(o.counts.repairs, 1);
}

TEST(TaskRepairTest, WithoutASpareTheTaskFailsWithTheReason) {
  Live l = MakeLive(false);  // b has no gps: it cannot take the task
  const Outcome o = RunLive(l, 10, 3.0);
  ASSERT_NE(FindEvent(o, "fault_detected"), nullptr);
  EXPECT_EQ(FindEvent(o, "task_repaired"), nullptr);
  ASSERT_EQ(o.records.size(), 1u);
  EXPECT_EQ(o.records[0].state, TaskState::kFailed);
  EXPECT_NE(o.records[0].reason.find("no coalition could be formed without a stalled"),
            std::string::npos)
      << o.records[0].reason;
  // Judged in the world as it stood: a is far from the goal.
  EXPECT_GT(o.records[0].measured.at("farthest_from_goal"), 3.0);
  EXPECT_EQ(o.counts.failed, 1);
  EXPECT_EQ(o.counts.completed_despite_faults, 0);
}

TEST(TaskRepairTest, ASilentNeededDeviceDropsTheMember) {
  Live l = MakeLive(true);
  const Outcome o = RunLive(l, 25, -1, 2.0);
  const TaskEvent* detected = FindEvent(o, "fault_detected");
  ASSERT_NE(detected, nullptr);
  EXPECT_EQ(detected->texts.at("how"), "silent_device");
  EXPECT_NEAR(detected->numbers.at("delay"), 0.5, 0.05);
  EXPECT_EQ(o.records[0].state, TaskState::kSucceeded) << o.records[0].reason;
  EXPECT_EQ(o.records[0].repairs, 1);
}

TEST(TaskRepairTest, ADeviceLostOnAnIdleRobotIsNoResourceAnyMore) {
  // a (which the method takes when both qualify) loses its gps at 0.2 s,
  // before the task arrives at 2 s: the round sees only b with a gps.
  Live l = MakeLive(true);
  l.problem.tasks[0].arrival = 2.0;
  const Outcome o = RunLive(l, 3, -1, 0.2, 0);
  const TaskEvent* detected = FindEvent(o, "fault_detected");
  ASSERT_NE(detected, nullptr);
  EXPECT_EQ(detected->task, "");
  EXPECT_EQ(detected->texts.at("consequence"), "resource lost");
  const TaskEvent* allocated = FindEvent(o, "task_allocated");
  ASSERT_NE(allocated, nullptr);
  EXPECT_EQ(allocated->robots, std::vector<std::string>{"b"});
  // With both gps working the method takes a: the loss made the difference.
  Live healthy = MakeLive(true);
  healthy.problem.tasks[0].arrival = 2.0;
  const Outcome h = RunLive(healthy, 3, -1);
  ASSERT_NE(FindEvent(h, "task_allocated"), nullptr);
  EXPECT_EQ(FindEvent(h, "task_allocated")->robots, std::vector<std::string>{"a"});
}

TEST(TaskRepairTest, AHealthyRunWithTheMonitorOnReportsNoFault) {
  Live l = MakeLive(true);
  const Outcome o = RunLive(l, 20, -1);
  for (const TaskEvent& e : o.events) {
    EXPECT_NE(e.type, "fault_detected") << e.texts.at("detail");
    EXPECT_NE(e.type, "drive_probe_started") << e.texts.at("detail");
  }
  EXPECT_EQ(o.records[0].state, TaskState::kSucceeded);
  EXPECT_EQ(o.counts.faults_detected, 0);
}

}  // namespace
}  // namespace coalesce::behaviors
