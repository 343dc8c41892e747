// The run library (behaviors/live/run.h): a scenario loaded once, stepped by the
// caller, observed by hooks; the same outcome as `coalesce run`; options
// that override the file; what a run refuses.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "behaviors/live/run.h"
#include "behaviors/live/run_output.h"
#include "tests/cli/cli_test.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::LoadRunScenario;
using live::LoadedScenario;
using live::OutputOptions;
using live::Run;
using live::RunEvent;
using live::RunObserver;
using live::RunOptions;
using live::RunOutput;
using live::RunResult;
using live::UsageError;
using live::kMaxDuration;

namespace fs = std::filesystem;

using RunApiTest = CliTest;

// A scripted robot drives east at 0.3 m/s for 2 s and bumps nothing; a
// wanderer roams. Short, so every test here is cheap.
constexpr const char* kScenario = R"(name: api
seed: 5
duration: 3
world:
  arena: {width: 6, height: 4}
  objects:
    - {id: box1, kind: box, shape: box, size: [0.4, 0.4], pose: [4.5, 3.0, 0], mass: 2, color: yellow}
robot_types:
  bot:
    body: {shape: box, size: [0.45, 0.38], mass: 9, wheel_base: 0.33, max_wheel_speed: 0.7, max_force: 25}
    devices: [{kind: bumper}, {kind: fiducial, fov: 180, range: 4}]
robots:
  - {id: a, type: bot, pose: [1.0, 1.0, 0.0]}
  - {id: b, type: bot, pose: [3.0, 2.5, 1.0]}
controllers: {default: {behavior: wander, speed: 0.3}}
script:
  - {robot: a, at: 0, left: 0.3, right: 0.3}
  - {robot: a, at: 2, left: 0, right: 0}
expect:
  - {robot: a, position: [1.6, 1.0], within: 0.1}
)";

// Counts what a run tells its observers.
class Counter : public RunObserver {
 public:
  void OnStart(const Run&) override { ++starts; }
  void OnStep(const Run& run) override {
    ++steps;
    last_time = run.Time();
  }
  void OnEvent(const Run&, const RunEvent& e) override { events.push_back(e.type); }
  void OnFinish(const Run&, const RunResult& r) override {
    ++finishes;
    passed = r.passed;
  }
  int starts = 0, steps = 0, finishes = 0;
  double last_time = -1;
  bool passed = false;
  std::vector<std::string> events;
};

// Kills and reaps a forked child whose test failed before it finished, so
// no run of 100000 simulated seconds outlives the test.
struct ChildGuard {
  pid_t pid;
  ~ChildGuard() {
    if (pid <= 0) return;
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
  }
};

// Starts `coalesce ARGS...` in a child process; its exit status is the
// command's.
pid_t StartChild(const std::vector<std::string>& args) {
  const pid_t child = fork();
  if (child == 0) {
    std::ostringstream o, e;
    Io io{o, e, false};
    _exit(cli::Main(args, io));
  }
  return child;
}

// Waits (up to a minute: a loaded machine starts slowly) for `path`.
bool AppearsWithinAMinute(const fs::path& path) {
  for (int i = 0; i < 1200 && !fs::exists(path); ++i) usleep(50000);
  return fs::exists(path);
}

int CountLines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST_F(RunApiTest, SteppedRunMeasuresWhatHappenedAndWritesNothing) {
  const LoadedScenario s = LoadRunScenario(Write("s.yaml", kScenario).string());
  live::Run run(s);
  Counter counter;
  run.AddObserver(&counter);
  int steps = 0;
  while (!run.Done()) {
    run.Step();
    ++steps;
  }
  const RunResult r = run.Finish();
  EXPECT_EQ(steps, 180);  // 3 s at 60 Hz
  EXPECT_EQ(counter.starts, 1);
  EXPECT_EQ(counter.steps, 181);  // the first state and every step
  EXPECT_EQ(counter.finishes, 1);
  EXPECT_NEAR(counter.last_time, 3.0, 1e-9);
  ASSERT_EQ(r.motions.size(), 3u);  // a, b, box1
  const auto a = std::find_if(r.motions.begin(), r.motions.end(),
                              [](const sim::BodyMotion& m) { return m.id == "a"; });
  ASSERT_NE(a, r.motions.end());
  EXPECT_NEAR(a->last.x, 1.6, 0.1);  // 0.3 m/s for 2 s
  EXPECT_NEAR(a->distance, 0.6, 0.05);
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(counter.passed);
  EXPECT_EQ(r.seed, 5u);
  // Nothing on disk without an output observer.
  EXPECT_FALSE(fs::exists("out/api"));
  // Finish is idempotent: the observers hear of it once.
  run.Finish();
  EXPECT_EQ(counter.finishes, 1);
}

// Drives robot `robot` at `speed` [m/s] straight ahead; the others it leaves
// to the run.
class Forward : public live::TeamDriver {
 public:
  Forward(int robot, double speed) : robot_(robot), speed_(speed) {}
  void Step(double, const live::Run&) override { ++steps; }
  bool Drives(int robot) const override { return robot == robot_; }
  behaviors::WheelCommand Command(int) const override { return {speed_, speed_}; }
  int steps = 0;

 private:
  int robot_;
  double speed_;
};

// A scenario built in code (the file's world only): robots without a
// controller stand still, a team driver drives its robot, a fault of the
// program's own stops it, and a fault aimed at a task nobody serves is none.
TEST_F(RunApiTest, AScenarioBuiltInCodeRunsWithATeamDriverAndItsOwnFaults) {
  const LoadedScenario file = LoadRunScenario(Write("s.yaml", kScenario).string());
  LoadedScenario s = live::ScenarioFromDef(file.scenario.world, "built");
  s.scenario.duration = 2;
  live::FaultSpec stop;
  stop.at = 1.0;
  stop.robot = 0;
  stop.stop = true;
  live::FaultSpec nobody = stop;
  nobody.task = "no_such_task";
  s.scenario.faults = {nobody, stop};
  Forward team(0, 0.3);
  RunOptions options;
  options.team = &team;
  live::Run run(s, options);
  Counter counter;
  run.AddObserver(&counter);
  const RunResult r = run.RunToEnd();
  EXPECT_EQ(team.steps, 120);
  EXPECT_EQ(std::count(counter.events.begin(), counter.events.end(), "fault_injected"), 1);
  auto motion = [&](const std::string& id) {
    return *std::find_if(r.motions.begin(), r.motions.end(), [&](const sim::BodyMotion& m) { return m.id == id; });
  };
  ASSERT_EQ(r.motions.size(), 3u);
  EXPECT_NEAR(motion("a").last.x, 1.3, 0.06);  // 0.3 m/s until its drive died at 1 s
  EXPECT_NEAR(motion("b").distance, 0.0, 1e-6);  // idle
  EXPECT_TRUE(r.tasks.empty());
  // A fault on a robot the world does not have is refused.
  s.scenario.faults[1].robot = 7;
  EXPECT_THROW(live::Run(s, options), std::invalid_argument);
}

TEST_F(RunApiTest, TheOutputObserverWritesWhatTheCommandWrites) {
  const fs::path file = Write("s.yaml", kScenario);
  ASSERT_EQ(Run({file.string(), "--out", (dir_ / "cli").string(), "--quiet"}), kExitOk) << err_.str();

  const LoadedScenario s = LoadRunScenario(file.string());
  live::Run run(s);
  OutputOptions oo;
  oo.out_dir = (dir_ / "api").string();
  RunOutput output(run, oo);
  Counter counter;
  run.AddObserver(&output);
  run.AddObserver(&counter);
  run.RunToEnd();
  for (const char* f : {"events.jsonl", "trajectories.csv"}) {
    std::ifstream a(dir_ / "cli" / f), b(dir_ / "api" / f);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    EXPECT_EQ(sa.str(), sb.str()) << f;
    EXPECT_FALSE(sa.str().empty()) << f;
  }
  // Every event an observer heard is a line of events.jsonl.
  EXPECT_EQ(static_cast<int>(counter.events.size()), CountLines(dir_ / "api" / "events.jsonl"));
}

TEST_F(RunApiTest, OptionsOverrideSeedAndDuration) {
  const LoadedScenario s = LoadRunScenario(Write("s.yaml", kScenario).string());
  RunOptions o;
  o.seed = 9;
  o.duration = 1.0;
  live::Run run(s, o);
  const RunResult r = run.RunToEnd();
  EXPECT_EQ(r.seed, 9u);
  EXPECT_NEAR(r.simulated, 1.0, 1e-9);
  EXPECT_EQ(r.steps, 60);
  EXPECT_FALSE(r.passed);  // a has not reached 1.6 m after 1 s
}

TEST_F(RunApiTest, RefusesDurationsBeyondTheMaximumAndUnknownMethods) {
  const LoadedScenario s = LoadRunScenario(Write("s.yaml", kScenario).string());
  RunOptions o;
  o.duration = 2 * kMaxDuration;
  EXPECT_THROW(live::Run(s, o), LoadError);
  RunOptions m;
  m.method = "no-such-method";
  EXPECT_THROW(live::Run(s, m), UsageError);

  const fs::path out = dir_ / "out";
  EXPECT_EQ(Run({(dir_ / "s.yaml").string(), "--duration", "2e17", "--out", out.string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("--duration: expected at most"), std::string::npos) << err_.str();
  EXPECT_EQ(Run({(dir_ / "s.yaml").string(), "--method", "nope", "--out", out.string()}), kExitBadInput);
  EXPECT_NE(err_.str().find("--method: expected one of {"), std::string::npos) << err_.str();
  EXPECT_FALSE(fs::exists(out));
}

// Two gps rovers, one navigate task; the file allocates with `optimal` and
// asserts its coalition.
constexpr const char* kTaskScenario = R"(name: api_tasks
world: {arena: {width: 8, height: 6}}
seed: 5
duration: 6
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices: [{kind: laser, fov: 180, range: 4, beams: 31, rate: 10}, {kind: gps, rate: 10}, {kind: bumper}]
robots:
  - {id: a, type: rover, pose: [1.0, 3.0, 0.0]}
  - {id: b, type: rover, pose: [1.0, 1.0, 0.0]}
tasks:
  - {id: go, type: navigate, arrives: 0.5, value: 10, goal: [3.0, 3.0], radius: 0.3, needs: [{kind: gps}]}
allocation: {method: optimal}
expect:
  - {task: go, outcome: succeeded}
  - {task: go, size: 1}
)";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The live loop under another method than the file's: the run says which
// method allocated, and the file's own allocation criteria (about its
// method) are not held against it.
TEST_F(RunApiTest, MethodFlagRunsTheLiveLoopWithAnotherMethod) {
  const fs::path file = Write("t.yaml", kTaskScenario);
  ASSERT_EQ(Run({file.string(), "--out", (dir_ / "file").string(), "--quiet"}), kExitOk) << err_.str();
  const std::string own = ReadFile(dir_ / "file" / "summary.json");
  EXPECT_NE(own.find("\"method\": \"optimal\""), std::string::npos);
  EXPECT_NE(own.find("live allocation"), std::string::npos) << own;

  ASSERT_EQ(Run({file.string(), "--method", "leader-follower", "--out", (dir_ / "lf").string(), "--quiet"}),
            kExitOk)
      << err_.str();
  const std::string other = ReadFile(dir_ / "lf" / "summary.json");
  EXPECT_NE(other.find("\"method\": \"leader-follower\""), std::string::npos) << other;
  EXPECT_EQ(other.find("live allocation"), std::string::npos) << other;
  EXPECT_NE(other.find("\"outcome\": \"succeeded\""), std::string::npos) << other;
}

// SIGINT during a run: the command stops at the next step, says so, exits
// 130 and leaves neither the output folder nor its staging folder.
TEST_F(RunApiTest, SigintStopsTheRunAndLeavesNothing) {
  const fs::path file = Write("s.yaml", kScenario);
  const fs::path out = dir_ / "out";
  ChildGuard guard{StartChild({"run", file.string(), "--duration", "100000", "--realtime-factor", "1",
                               "--out", out.string(), "--quiet"})};
  const pid_t child = guard.pid;
  ASSERT_GT(child, 0);
  // The staging folder appears once the run has started.
  const fs::path staging = out.string() + ".partial-" + std::to_string(child);
  ASSERT_TRUE(AppearsWithinAMinute(staging));
  kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  guard.pid = 0;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitInterrupted);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(staging));
}

// With --keep-partial the staging folder stays, uncommitted, with what was
// recorded up to the signal.
TEST_F(RunApiTest, SigintWithKeepPartialKeepsTheStagingFolder) {
  const fs::path file = Write("s.yaml", kScenario);
  const fs::path out = dir_ / "out";
  ChildGuard guard{StartChild({"run", file.string(), "--duration", "100000", "--realtime-factor", "1",
                               "--out", out.string(), "--quiet", "--keep-partial"})};
  const pid_t child = guard.pid;
  ASSERT_GT(child, 0);
  const fs::path staging = out.string() + ".partial-" + std::to_string(child);
  ASSERT_TRUE(AppearsWithinAMinute(staging));
  usleep(200000);
  kill(child, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  guard.pid = 0;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitInterrupted);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(staging / "trajectories.csv"));
  EXPECT_GT(CountLines(staging / "trajectories.csv"), 1);
  fs::remove_all(staging);
}

}  // namespace
}  // namespace coalesce::cli
