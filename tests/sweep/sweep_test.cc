// `coalesce sweep`: experiment files, the generator, statistics, and sweeps
// whose results must equal single runs, whatever the pool size and however
// often they are interrupted.
#include "tools/sweep/sweep.h"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "allocation/method.h"
#include "behaviors/live/scenario_file.h"
#include "tests/cli/cli_test.h"

namespace coalesce::sweep {
namespace {

namespace fs = std::filesystem;

// A scenario small enough for 120 runs in seconds: 3 robots, a navigate
// task and a short duration; whether a method takes it depends on the
// method, which is what the sweep compares.
constexpr const char* kTinyScenario = R"(name: tiny
world: {arena: {width: 5, height: 4}}
seed: 1
duration: 2.5
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices: [{kind: gps, rate: 10}, {kind: odometry, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}]
robots:
  - {id: a, type: rover, pose: [1.0, 2.0, 0.0]}
  - {id: b, type: rover, pose: [1.0, 1.0, 0.0]}
  - {id: c, type: rover, pose: [1.0, 3.0, 0.0]}
tasks:
  - {id: go, type: navigate, arrives: 0.2, value: 10, goal: [2.0, 2.0], radius: 0.3, deadline: 2.2, needs: [{kind: gps}]}
allocation: {method: optimal}
controllers: {default: {behavior: wander}}
render: {width: 64, height: 48, fov: false, sight_lines: false}
)";

std::string Exe() { return COALESCE_EXE; }

// results.csv without its wall_ columns: what two sweeps of one experiment
// must agree on byte for byte.
std::string WithoutWallColumns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    // Quoted fields may hold commas: split outside quotes.
    std::string f;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        fields.push_back(f);
        f.clear();
      } else {
        f += c;
      }
    }
    fields.push_back(f);
    if (header) {
      for (const std::string& name : fields) keep.push_back(name.rfind("wall_", 0) != 0);
      header = false;
    }
    for (size_t i = 0; i < fields.size(); ++i) {
      if (i < keep.size() && keep[i]) out += fields[i] + ",";
    }
    out += "\n";
  }
  return out;
}

// Runs the `coalesce` executable with `args`, stdout and stderr into
// `log`; returns its exit status (or 128 + signal).
int Exec(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<std::string> a = {Exe()};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The `"tasks": [...]` section of a summary.json: the run's outcomes.
std::string TasksSection(const std::string& summary) {
  const size_t b = summary.find("\"tasks\"");
  const size_t e = summary.find("\"task_counts\"");
  return b == std::string::npos || e == std::string::npos ? "" : summary.substr(b, e - b);
}

class SweepTest : public cli::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    RegisterCommands();
    Write("tiny.yaml", kTinyScenario);
  }
  int Sweep(std::vector<std::string> args) {
    args.insert(args.begin(), "sweep");
    args.push_back("--coalesce");
    args.push_back(Exe());
    return Main(args);
  }
  std::string Read(const fs::path& p) { return cli::ReadText(p); }
};

// --- Experiment files ---

struct BadExperiment {
  std::string text;
  std::string message;  // after "<file>:"
};

TEST_F(SweepTest, BadExperimentFilesExitTwoWithPositionAndWriteNothing) {
  const std::string head = "scenarios: [{file: tiny.yaml}]\n";
  const std::vector<BadExperiment> cases = {
      {head + "methods: [optimal]\nseeds: [1]\ncolour: red\n", "4:1: colour: expected one of"},
      {head + "methods: [optimal, greedy]\nseeds: [1]\n",
       "2:20: methods[1]: expected one of {exhaustive-15, hierarchical, iq-asymtre, leader-follower, optimal, "
       "optimal-ilp, vig-adams}, got the string \"greedy\""},
      {head + "methods: [{name: vig-adams, params: {k: [2, 0]}}]\nseeds: [1]\n",
       "2:45: methods[0].params.k[1]: expected a integer in [1, 64], got 0"},
      {head + "methods: [{name: vig-adams, params: {ftc: {lamda: 0.5}}}]\nseeds: [1]\n",
       "2:51: methods[0].params.ftc.lamda: expected a parameter of vig-adams (k, window,"},
      {head + "methods: all\nseeds: {first: 1, count: 0}\n", "3:26: seeds.count: expected a whole number in [1, 100000], got the number 0"},
      {head + "methods: all\nseeds: [1, 1]\n", "3:12: seeds[1]: expected distinct seeds, got seed 1 again"},
      {"scenarios: [{file: nowhere.yaml}]\nmethods: all\nseeds: [1]\n",
       "1:20: scenarios[0].file: expected a scenario file (relative to the experiment or a folder above it), "
       "got \"nowhere.yaml\", not found"},
      {head + "methods: all\nseeds: [1]\nduration: 2\nfaults: [{name: late, drive: {p: 0.5, window: [1, 3]}}]\n",
       "5:47: faults[0].drive.window: expected a window ending before the duration (2 s)"},
      {head + "methods: all\nseeds: [1]\nfaults: [{name: f, drive: {p: 1.5, window: [1, 2]}}]\n",
       "4:31: faults[0].drive.p: expected a number in [0, 1], got the number 1.5"},
      {"scenarios: [{generate: {robots: 10}}]\nmethods: all\nseeds: [1]\n",
       "1:1: (top): expected a duration: (generated scenarios have no duration of their own), got none"},
      // A few lines of grid or seeds that would expand past memory (fuzz_experiment).
      {head + "methods: [{name: vig-adams, params: {k: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11], "
              "window: [0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9], "
              "ftc: {lambda: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1]}}}]\nseeds: [1]\n",
       "2:37: methods[0].params: expected a grid of at most 1000 cells, got 1100 cells"},
      {head + "methods: all\nseeds: {first: 1, count: 100000}\nfaults: [none, {name: d, drive: {p: 0.5, window: [1, 2]}}]\n",
       "3:8: seeds: expected an experiment of at most 1000000 runs (scenarios x methods x faults x seeds), "
       "got 1400000 runs"},
      // A share of 1e308 made the generator's count inf (tools/mutate-inputs: a hang).
      {"scenarios: [{generate: {robots: 10, mix: {laser: 0.5, camera: 1e308}}}]\nmethods: all\nseeds: [1]\n"
       "duration: 5\n",
       "1:63: scenarios[0].generate.mix.camera: expected a number in [0, 1e+06], got the number 1e+308"},
      {"scenarios: [{file: bad_scenario.yaml}]\nmethods: all\nseeds: [1]\n", "bad_scenario.yaml:2:1: wrold: expected one of the keys"},
  };
  Write("bad_scenario.yaml", "name: x\nwrold: {}\n");
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].text);
    const fs::path file = Write("bad" + std::to_string(i) + ".yaml", cases[i].text);
    const fs::path out = dir_ / ("out" + std::to_string(i));
    EXPECT_EQ(Sweep({file.string(), "--out", out.string(), "--jobs", "1"}), cli::kExitBadInput);
    const std::string where = i + 1 == cases.size() ? "" : file.string() + ":";
    EXPECT_NE(err_.str().find(where + cases[i].message), std::string::npos) << "GOT " << err_.str();
    EXPECT_FALSE(fs::exists(out)) << "a bad experiment wrote " << out;
  }
}

TEST_F(SweepTest, GridsExpandIntoCellsAndFlagsAreChecked) {
  const fs::path file = Write("grid.yaml",
                              "scenarios: [{file: tiny.yaml}]\n"
                              "methods: [optimal, {name: vig-adams, params: {k: [2, 3], ftc: {lambda: [0.5, 1]}}}]\n"
                              "seeds: {first: 5, count: 3}\n"
                              "faults: [none, {name: d, drive: {p: 1, window: [0.5, 1]}}]\n");
  const Experiment e = LoadExperiment(file.string());
  ASSERT_EQ(e.methods.size(), 5u);
  EXPECT_EQ(e.methods[4].params, (std::vector<std::pair<std::string, std::string>>{{"k", "3"}, {"ftc.lambda", "1"}}));
  const Plan plan = MakePlan(e, (dir_ / "o").string());
  EXPECT_EQ(plan.runs.size(), 5u * 3 * 2);
  EXPECT_EQ(plan.runs[0].seed, 5u);
  EXPECT_EQ(plan.runs[0].team_size, 3);
  // p = 1: every team robot's drive stops, at a drawn instant in the window,
  // the same draw for every method of a seed.
  const RunSpec& faulty = plan.runs[15];
  EXPECT_EQ(faulty.faults, "d");
  EXPECT_EQ(std::count(faulty.derived_text.begin(), faulty.derived_text.end(), '\n') > 0, true);
  const live::Scenario s = live::ParseScenario(faulty.derived_text, faulty.scenario_file);
  ASSERT_EQ(s.faults.size(), 3u);
  for (const live::FaultSpec& f : s.faults) {
    EXPECT_TRUE(f.stop);
    EXPECT_GE(f.at, 0.5);
    EXPECT_LT(f.at, 1.0);
  }
  const live::Scenario same_seed_other_method = live::ParseScenario(plan.runs[18].derived_text, "x.yaml");
  EXPECT_EQ(plan.runs[18].seed, faulty.seed);
  EXPECT_EQ(same_seed_other_method.faults[0].at, s.faults[0].at);
  EXPECT_EQ(Sweep({file.string(), "--shard", "3/3"}), cli::kExitBadInput);
  EXPECT_NE(err_.str().find("--shard: expected I/N with 0 <= I < N, got \"3/3\""), std::string::npos);
  EXPECT_EQ(Sweep({file.string(), "--jobs", "0"}), cli::kExitBadInput);
}

// --- Statistics against textbook values ---

TEST(SweepStatsTest, WilsonQuantilesMcNemarAndWilcoxon) {
  // Wilson 95 %: 0/10 -> [0, 0.2775]; 5/10 -> [0.2366, 0.7634].
  EXPECT_NEAR(Wilson(0, 10).lo, 0, 1e-12);
  EXPECT_NEAR(Wilson(0, 10).hi, 0.27753, 1e-4);
  EXPECT_NEAR(Wilson(5, 10).lo, 0.23659, 1e-4);
  EXPECT_NEAR(Wilson(5, 10).hi, 0.76341, 1e-4);
  EXPECT_NEAR(Wilson(20, 20).lo, 0.83889, 1e-4);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.25), 1.75);  // numpy's default
  // McNemar exact: 0 vs 5 discordant pairs: 2 * 0.5^5.
  EXPECT_DOUBLE_EQ(McNemarP(0, 5), 0.0625);
  EXPECT_DOUBLE_EQ(McNemarP(3, 3), 1.0);
  EXPECT_NEAR(McNemarP(1, 9), 0.021484375, 1e-12);
  // Wilcoxon exact: all 6 differences positive: 2 / 2^6; scipy gives the same.
  EXPECT_DOUBLE_EQ(WilcoxonP({1, 2, 3, 4, 5, 6}), 2.0 / 64);
  // {1, -2, 3, 4, 5}: W- = 2, P(W <= 2) = 3 / 32, two-sided 0.1875.
  EXPECT_DOUBLE_EQ(WilcoxonP({1, -2, 3, 4, 5}), 0.1875);
  EXPECT_DOUBLE_EQ(WilcoxonP({0, 0}), 1.0);
  // Ties: the normal approximation, in (0, 1).
  const double p = WilcoxonP({1, 1, 1, 2, 2, -1});
  EXPECT_GT(p, 0.05);
  EXPECT_LT(p, 1.0);
}

// --- The generator ---

double Radius(const sim::Shape& shape) {
  const sim::Vec2 h = sim::HalfExtents(shape);
  return std::hypot(h.x, h.y);
}

TEST(SweepGeneratorTest, DeterministicSizedMixedAndTrapFree) {
  GeneratorSpec g;
  for (int n : {10, 100, 1000}) {
    SCOPED_TRACE(n);
    g.robots = n;
    const std::string a = GenerateScenario(g, 7, 60, "gen");
    EXPECT_EQ(a, GenerateScenario(g, 7, 60, "gen"));
    EXPECT_NE(a, GenerateScenario(g, 8, 60, "gen"));
    const live::Scenario s = live::ParseScenario(a, "gen.yaml");  // loads and validates
    ASSERT_EQ(static_cast<int>(s.world.robots.size()), n);
    std::map<std::string, int> types;
    for (const sim::RobotDef& r : s.world.robots) ++types[r.type];
    EXPECT_EQ(types["laser"], n / 2);
    EXPECT_EQ(types["laser"] + types["camera"] + types["bumper"], n);
    EXPECT_EQ(static_cast<int>(s.tasks.size()), static_cast<int>(std::lround(n * 0.1)) + static_cast<int>(std::lround(n * 0.05)));
    // Trap-free: every obstacle's bounding circle keeps a robot-sized gap
    // (> 0.45 m) to every other obstacle, crate and robot and to the walls.
    const double w = s.world.arena.width, h = s.world.arena.height;
    std::vector<std::pair<sim::Vec2, double>> bodies;
    for (const sim::ObstacleDef& o : s.world.obstacles) bodies.push_back({{o.pose.x, o.pose.y}, Radius(o.shape)});
    const size_t obstacles = bodies.size();
    EXPECT_GT(obstacles, 0u);
    for (const sim::ObjectDef& o : s.world.objects) bodies.push_back({{o.pose.x, o.pose.y}, Radius(o.shape) + 1.15});
    for (const sim::RobotDef& r : s.world.robots) bodies.push_back({{r.pose.x, r.pose.y}, 0.3});
    for (size_t i = 0; i < obstacles; ++i) {
      const auto& [p, r] = bodies[i];
      EXPECT_GT(std::min({p.x, p.y, w - p.x, h - p.y}) - r, 0.45);
      for (size_t j = 0; j < bodies.size(); ++j) {
        if (j == i) continue;
        const double d = std::hypot(p.x - bodies[j].first.x, p.y - bodies[j].first.y);
        EXPECT_GT(d - r - bodies[j].second, 0.45) << i << " " << j;
      }
    }
  }
}

// --- Sweeps equal single runs, at any pool size, interrupted or not ---

// 20 seeds in the normal build; the sanitizer build (tests/CMakeLists.txt)
// runs 3: it checks memory errors, the normal build checks breadth.
#ifndef COALESCE_SWEEP_TEST_SEEDS
#define COALESCE_SWEEP_TEST_SEEDS 20
#endif

TEST_F(SweepTest, SixMethodsTwentySeedsEqualSingleRunsAtAnyPoolSizeAndAfterResume) {
  constexpr int kSeeds = COALESCE_SWEEP_TEST_SEEDS;
  const fs::path file = Write("six.yaml", "name: six\nscenarios: [{file: tiny.yaml}]\nmethods: all\nseeds: {first: 1, count: " +
                                              std::to_string(kSeeds) + "}\n");
  const fs::path out2 = dir_ / "jobs2", out1 = dir_ / "jobs1", out_r = dir_ / "resumed";
  ASSERT_EQ(Sweep({file.string(), "--out", out2.string(), "--jobs", "2"}), cli::kExitOk) << err_.str();
  const Plan plan = ReadPlan(out2.string());
  // `methods: all` is every registered method (the papers' six and optimal-ilp).
  const int runs = static_cast<int>(plan.runs.size());
  ASSERT_EQ(runs, kSeeds * static_cast<int>(allocation::Registry::Global().List().size()));

  // Each run alone, as its command line says, gives the same outcomes.
  std::set<std::string> outcomes;
  for (const RunSpec& r : plan.runs) {
    std::vector<std::string> args = r.args;
    const fs::path alone = dir_ / "alone" / r.id;
    args.insert(args.end(), {"--out", alone.string()});
    fs::create_directories(alone.parent_path());
    const int rc = Exec(args, (dir_ / "alone.log").string());
    EXPECT_EQ(rc, ReadStatus(StatusFile(plan, r)).exit_code) << r.id;
    const std::string swept = TasksSection(Read(RunDir(plan, r) + "/summary.json"));
    EXPECT_FALSE(swept.empty());
    EXPECT_EQ(swept, TasksSection(Read(alone / "summary.json"))) << r.id;
    EXPECT_EQ(Read(RunDir(plan, r) + "/events.jsonl"), Read(alone / "events.jsonl")) << r.id;
    outcomes.insert(r.method + ":" + (swept.find("\"succeeded\"") != std::string::npos ? "ok" : "not"));
  }
  // The methods differ here (else the comparison would be vacuous).
  EXPECT_GE(outcomes.size(), 7u);

  ASSERT_EQ(Sweep({file.string(), "--out", out1.string(), "--jobs", "1"}), cli::kExitOk);
  const std::string results = WithoutWallColumns(Read(out2 / "results.csv"));
  EXPECT_EQ(results, WithoutWallColumns(Read(out1 / "results.csv")));
  EXPECT_EQ(WithoutWallColumns(Read(out2 / "summary.csv")), WithoutWallColumns(Read(out1 / "summary.csv")));
  EXPECT_EQ(Read(out2 / "comparisons.csv"), Read(out1 / "comparisons.csv"));
  EXPECT_NE(results.find(",optimal,,none,1,c004-s1,ok,0,go,navigate,succeeded,"), std::string::npos) << results;

  // Interrupted (SIGINT to the sweep process) after some runs, then resumed.
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open((dir_ / "interrupted.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    dup2(fd, 1);
    execl(Exe().c_str(), Exe().c_str(), "sweep", file.c_str(), "--out", out_r.c_str(), "--jobs", "2",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto done = [&] {
    std::error_code ec;
    int n = 0;
    for (auto it = fs::directory_iterator(out_r / "status", ec); !ec && it != fs::directory_iterator(); ++it) ++n;
    return n;
  };
  // Interrupted after a quarter of the runs (30 of 140 in the normal build).
  const int quarter = std::max(1, runs * 3 / 14);
  while (done() < quarter && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << Read(dir_ / "interrupted.log");
  const int finished = done();
  EXPECT_GE(finished, quarter);
  EXPECT_LT(finished, runs);
  EXPECT_FALSE(fs::exists(out_r / "results.csv"));
  // Only complete runs are left: a folder for each status file, no staging folder.
  int folders = 0;
  for (const auto& entry : fs::directory_iterator(out_r / "runs")) {
    EXPECT_EQ(entry.path().string().find(".partial-"), std::string::npos) << entry.path();
    EXPECT_TRUE(fs::exists(out_r / "status" / (entry.path().filename().string() + ".json"))) << entry.path();
    ++folders;
  }
  EXPECT_EQ(folders, finished);
  ASSERT_EQ(Sweep({file.string(), "--out", out_r.string(), "--jobs", "2", "--resume"}), cli::kExitOk);
  EXPECT_NE(err_.str().find("--resume: " + std::to_string(finished) + " run(s) already done"), std::string::npos)
      << err_.str();
  EXPECT_EQ(results, WithoutWallColumns(Read(out_r / "results.csv")));

}

TEST_F(SweepTest, CrashTimeoutAndExitThreeAreRowsAndTheSweepGoesOn) {
  // A stand-in executable: seed 2 crashes (SIGSEGV), seed 3 hangs, seed 4
  // exits 3; the others run the real command.
  const fs::path fake = Write("fake-coalesce",
                              "#!/bin/sh\ncase \"$*\" in\n  *'--seed 2 '*) kill -SEGV $$ ;;\n"
                              "  *'--seed 3 '*) exec sleep 300 ;;\n  *'--seed 4 '*) exit 3 ;;\nesac\nexec " +
                                  Exe() + " \"$@\"\n");
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path file = Write("crash.yaml", "scenarios: [{file: tiny.yaml}]\nmethods: [optimal]\nseeds: [1, 2, 3, 4, 5]\n");
  const fs::path out = dir_ / "out";
  std::vector<std::string> args = {"sweep", file.string(), "--out", out.string(), "--jobs", "2",
                                   // Well above a normal run's time on a loaded machine (a 2 s
                                   // limit killed ordinary runs under a CI load of 20).
                                   "--run-timeout", "15", "--coalesce", fake.string()};
  ASSERT_EQ(Main(args), cli::kExitOk) << err_.str();
  const std::string csv = Read(out / "results.csv");
  EXPECT_NE(csv.find(",optimal,,none,1,c000-s1,ok,0,go,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",optimal,,none,2,c000-s2,crashed (signal 11),,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",optimal,,none,3,c000-s3,timeout,,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",optimal,,none,4,c000-s4,run_failed,3,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",optimal,,none,5,c000-s5,ok,0,go,"), std::string::npos) << csv;
  EXPECT_FALSE(fs::exists(out / "runs" / "c000-s3"));
  // The cell counts them: 5 runs, 2 with a record, the rest named.
  const std::string summary = Read(out / "summary.csv");
  EXPECT_NE(summary.find(",5,2,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("crashed (signal 11)=1;ok=2;run_failed=1;timeout=1"), std::string::npos) << summary;
}

TEST_F(SweepTest, AnUnallocatedTaskCarriesTheMethodsReason) {
  // A task for four robots in a team of three: no round can allocate it,
  // its outcome is `unassigned` and its row says why in the method's words
  // (the last round's reason, summary.json tasks[].reason).
  std::string text = kTinyScenario;
  text.replace(text.find("allocation:"), 0,
               "  - {id: four, type: navigate, arrives: 0.2, value: 5, goal: [3.0, 2.0], radius: 0.3, "
               "needs: [{kind: gps}, {kind: gps}, {kind: gps}, {kind: gps}]}\n");
  Write("four.yaml", text);
  const fs::path file = Write("e.yaml", "scenarios: [{file: four.yaml}]\nmethods: [vig-adams]\nseeds: [1]\n");
  ASSERT_EQ(Sweep({file.string(), "--out", (dir_ / "out").string()}), cli::kExitOk) << err_.str();
  const std::string csv = Read(dir_ / "out" / "results.csv");
  EXPECT_NE(csv.find(",four,navigate,unassigned,vig-adams: no coalition of at most k robots"), std::string::npos)
      << csv;
}

// results.csv as rows of column -> field (quoted fields may hold commas).
std::vector<std::map<std::string, std::string>> CsvRows(const std::string& csv) {
  std::istringstream in(csv);
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) fields.emplace_back();
      else if (c != '"') fields.back() += c;
    }
    lines.push_back(fields);
  }
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < lines[0].size() && k < lines[i].size(); ++k) row[lines[0][k]] = lines[i][k];
    rows.push_back(row);
  }
  return rows;
}

TEST_F(SweepTest, RowsCarryMessagesTheRoundOptimumAndAnEntrysOwnSeeds) {
  // go (value 10) takes one gps robot, four (value 5) four of the three:
  // the only round's optimum is 10, whatever the method answered.
  std::string text = kTinyScenario;
  text.replace(text.find("allocation:"), 0,
               "  - {id: four, type: navigate, arrives: 0.2, value: 5, goal: [3.0, 2.0], radius: 0.3, "
               "needs: [{kind: gps}, {kind: gps}, {kind: gps}, {kind: gps}]}\n");
  Write("four.yaml", text);
  const fs::path file = Write("m.yaml",
                              "scenarios: [{file: four.yaml}, {file: tiny.yaml, name: own, seeds: [7]}]\n"
                              "methods: [optimal, vig-adams, leader-follower]\nseeds: [1, 2]\n");
  const Plan plan = MakePlan(LoadExperiment(file.string()), (dir_ / "p").string());
  ASSERT_EQ(plan.runs.size(), 3u * 2 + 3u * 1);
  EXPECT_EQ(plan.runs.back().scenario, "own");
  EXPECT_EQ(plan.runs.back().seed, 7u);
  ASSERT_EQ(Sweep({file.string(), "--out", (dir_ / "out").string(), "--jobs", "2"}), cli::kExitOk) << err_.str();
  int started = 0, compared = 0;
  for (const auto& row : CsvRows(Read(dir_ / "out" / "results.csv"))) {
    if (!row.at("started_at").empty()) {
      // A gps member of a navigate coalition posts its pose on every fix.
      EXPECT_GT(std::stoi(row.at("messages")), 0) << row.at("run");
      ++started;
    }
    if (row.at("scenario") != "four") continue;
    ASSERT_FALSE(row.at("optimal_value_round").empty()) << row.at("run") << " " << row.at("optimal_note");
    EXPECT_EQ(std::stod(row.at("optimal_value_round")), 10) << row.at("run");
    EXPECT_LE(std::stod(row.at("round_value")), 10) << row.at("run");
    if (row.at("method") == "optimal") {
      EXPECT_EQ(row.at("round_value"), row.at("optimal_value_round"));
    }
    ++compared;
  }
  EXPECT_GE(started, 4);
  EXPECT_EQ(compared, 3 * 2 * 2);
}

TEST_F(SweepTest, EmittedCommandsRunOneRunEachAndCollectAgrees) {
  const fs::path file = Write("emit.yaml", "scenarios: [{file: tiny.yaml}]\nmethods: [optimal, vig-adams]\nseeds: [1, 2]\n");
  const fs::path local = dir_ / "local", emitted = dir_ / "emitted";
  ASSERT_EQ(Sweep({file.string(), "--out", local.string(), "--jobs", "2"}), cli::kExitOk);
  ASSERT_EQ(Sweep({file.string(), "--out", emitted.string(), "--emit-commands"}), cli::kExitOk);
  std::istringstream lines(out_.str());
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    // Each line: EXE sweep --run DIR ID, run here as a shell would.
    EXPECT_EQ(std::system((line + " > /dev/null 2>&1").c_str()) == -1, false);
  }
  EXPECT_EQ(n, 4);
  ASSERT_EQ(Main({"sweep", "--collect", emitted.string()}), cli::kExitOk);
  EXPECT_EQ(WithoutWallColumns(Read(local / "results.csv")), WithoutWallColumns(Read(emitted / "results.csv")));
  // Sharded by hand: 0/2 and 1/2 together are the whole sweep.
  const fs::path sharded = dir_ / "sharded";
  ASSERT_EQ(Sweep({file.string(), "--out", sharded.string(), "--shard", "0/2"}), cli::kExitOk);
  EXPECT_FALSE(fs::exists(sharded / "results.csv"));
  ASSERT_EQ(Sweep({file.string(), "--out", sharded.string(), "--shard", "1/2"}), cli::kExitOk);
  ASSERT_EQ(Main({"sweep", "--collect", sharded.string()}), cli::kExitOk);
  EXPECT_EQ(WithoutWallColumns(Read(local / "results.csv")), WithoutWallColumns(Read(sharded / "results.csv")));
  // --resume skips runs whose hash matches; a changed scenario changes every
  // run's hash, so --resume redoes them.
  ASSERT_EQ(Sweep({file.string(), "--out", local.string(), "--resume"}), cli::kExitOk);
  EXPECT_NE(err_.str().find("--resume: 4 run(s) already done"), std::string::npos) << err_.str();
  Write("tiny.yaml", std::string(kTinyScenario) + "# changed\n");
  ASSERT_EQ(Sweep({file.string(), "--out", local.string(), "--resume"}), cli::kExitOk);
  EXPECT_EQ(err_.str().find("already done"), std::string::npos) << err_.str();
  const std::string prov = Read(local / "provenance.json");
  EXPECT_NE(prov.find("\"version\": \"" + cli::VersionText() + "\""), std::string::npos) << prov;
  EXPECT_NE(prov.find("\"commit\": \""), std::string::npos);
  EXPECT_NE(prov.find("\"sweep_wall_seconds\": "), std::string::npos);
  EXPECT_EQ(Read(local / "experiment.yaml"), Read(file));
}

}  // namespace
}  // namespace coalesce::sweep
