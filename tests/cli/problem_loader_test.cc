#include "behaviors/live/problem_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "allocation/method.h"
#include "allocation/visibility.h"
#include "tools/cli/app.h"

namespace coalesce::cli {
namespace {

// The run library under test (behaviors/live).
using live::ParseProblemText;
using live::ProblemFile;
using sim::Document;
using sim::LoadError;

struct BadCase {
  const char* file;
  const char* message;
};

// Each file under tests/cli/bad_problems/ with its exact message.
const BadCase kBadCases[] = {
    {"malformed.yaml", "4:7: (top): expected well-formed YAML, got end of map flow not found"},
    {"undeclared_resource.yaml",
     "9:32: tasks[0].requires.range: expected a declared resource dimension (lift), got \"range\""},
    {"negative_value.yaml", "7:21: tasks[1].value: expected a number >= 0, got the number -5"},
    {"negative_capacity.yaml",
     "5:32: robots[1].resources.lift: expected a number >= 0, got the number -1"},
    {"group_depth.yaml",
     "6:43: robots[2].group: expected a group path of depth 2 like robots[0], got a path of "
     "depth 1"},
    {"unknown_key.yaml",
     "4:36: robots[0].speed: expected one of the keys {id, type, devices, resources, pose, group, "
     "busy, fiducial, fiducial_id, color, controller}, got unknown key 'speed'"},
    {"wrong_type.yaml", "7:12: tasks[0].value: expected a number, got the string \"high\""},
    {"explicit_rows.json",
     "2:12: values: expected a list of 2^2 = 4 rows (one per coalition bitmask), got a list of 3"},
    {"explicit_row_length.json",
     "3:13: values[1]: expected a list of 2 numbers (one per task), got a list of 1"},
    {"unknown_slot.yaml",
     "13:35: tasks[0].constraints[0].different[1]: expected a slot named in tasks[0].needs (a, "
     "b), got \"c\""},
    {"undeclared_kind.yaml",
     "9:20: tasks[0].needs[0].kind: expected a device kind declared in resource_space (bumper), "
     "got \"sonar\""},
    {"duplicate_robot.yaml",
     "5:10: robots[1].id: expected a unique robot id, got \"r1\" (also robots[0])"},
    {"slot_count.yaml",
     "10:40: tasks[0].needs[0].count: expected 1 (a need with a slot name is one device), got "
     "the number 2"},
    {"negative_max_size.yaml",
     "6:35: tasks[0].max_size: expected a whole number >= 0 (0: unbounded), got the number -2"},
    {"unknown_expect_task.yaml",
     "9:12: expect[0].task: expected the id of a task in tasks, got the string \"t2\""},
    {"bad_param.yaml",
     "9:24: allocation.params.node_limit: expected a whole number in [1, 1000000000000], got the "
     "number -3"},
    // Ended in std::terminate: nothing caught the method's InputError.
    {"nan_cost_unused.yaml",
     "10:25: allocation.params.cost_unused: expected a finite number, got the number nan"},
    {"huge_k.yaml",
     "10:15: allocation.params.k: expected a whole number in [0, 64], got the number 2.14748e+09"},
    {"unknown_task_robot.yaml",
     "8:62: tasks[0].params.robot: expected a robot id, got the string \"r9\""},
    {"device_range_zero.yaml",
     "5:44: robots[0].devices[0].range: expected a number in (0, 1000], got the number 0"},
    {"unknown_device_attribute.yaml",
     "5:54: robots[0].devices[0].zoom: expected an attribute of laser "
     "(rate|fov|range|beams|noise_range), got \"zoom\""},
};

std::string Dir() { return "tests/cli/bad_problems/"; }

int RunCli(const std::vector<std::string>& args, std::string* out, std::string* err) {
  std::ostringstream o, e;
  Io io{o, e, false};
  const int rc = Main(args, io);
  if (out) *out = o.str();
  if (err) *err = e.str();
  return rc;
}

TEST(ProblemLoaderTest, BadProblemFilesGiveTheirExactMessageAndExit2) {
  int n = 0;
  for (const BadCase& c : kBadCases) {
    const std::string path = Dir() + c.file;
    std::string out, err;
    EXPECT_EQ(RunCli({"allocate", path}, &out, &err), kExitBadInput) << path;
    EXPECT_EQ(err, path + ":" + c.message + "\n");
    EXPECT_EQ(out, "") << path << ": nothing half-written";
    ++n;
  }
  EXPECT_GE(n, 10);
}

TEST(ProblemLoaderTest, UnknownMethodListsTheRegisteredOnes) {
  std::string names;
  for (const auto* m : allocation::Registry::Global().List()) {
    names += (names.empty() ? "" : ", ") + m->name;
  }
  const std::string path = Dir() + "unknown_method.yaml";
  std::string err;
  EXPECT_EQ(RunCli({"allocate", path}, nullptr, &err), kExitBadInput);
  EXPECT_EQ(err, path + ":7:22: allocation.method: expected one of {" + names +
                     "}, got the string \"leader-folower\"\n");
  // The same name on the command line.
  EXPECT_EQ(RunCli({"allocate", Dir() + "negative_value.yaml", "--method", "nope"}, nullptr, &err),
            kExitBadInput);
  EXPECT_EQ(err, "coalesce allocate: --method: expected one of {" + names + "}, got \"nope\"\n");
}

TEST(ProblemLoaderTest, DeviceFormFillsTheModel) {
  const ProblemFile f = ParseProblemText(R"(
name: demo
resource_space:
  camera: {rarity: 2, attributes: {fov: {max: 180, combine: max}, range: {max: 6, combine: max}}}
  arm:    {rarity: 1, attributes: {lift: {max: 8, combine: sum}}}
robot_types:
  pusher: {body: {shape: box}, color: [1, 2, 3], devices: [{kind: bumper, push: 12}, {kind: camera, fov: 60, range: 6, rate: 10, mount: [0.2, 0, 0]}, {kind: camera, fov: 90, range: 4}]}
robots:
  - {id: r1, type: pusher, pose: [1.0, 2.0, 0.5], group: [m2_1, m3_1], busy: true}
  - {id: r2, devices: [{kind: arm, lift: 5}, {kind: arm, name: second, lift: 2}], pose: [3, 4], group: [m2_1, m3_2]}
tasks:
  - id: t1
    type: box_push
    value: 100
    priority: 1
    arrives: 2
    place: [5, 5]
    max_size: 3
    needs:
      - {slot: a, kind: camera, min: {range: 4}, weight: 0.5}
      - {slot: b, kind: arm}
      - {kind: arm, count: 2}
    constraints: [{same: [a, b]}, {different: [a, b]}]
    requires: {arm.lift: 5, camera: 1}
    robot_requires: {camera.range: 2}
    params: {motor_schemas: [go_to], k: 2}
    target: crate1
allocation: {method: optimal, params: {node_limit: 1000}}
world: worlds/arena_10x10.yaml
seed: 7
expect:
  - {object: crate1, displacement: {min: 1.0}}
  - {task: t1, outcome: succeeded}
  - {task: t1, unassigned: true}
)", "demo.yaml");
  const allocation::Problem& p = f.problem;
  EXPECT_FALSE(f.is_explicit);
  EXPECT_EQ(p.name, "demo");
  ASSERT_EQ(p.space.dimensions.size(), 5u);
  EXPECT_EQ(p.space.dimensions[0].name, "arm");
  EXPECT_EQ(p.space.dimensions[2].name, "camera");
  ASSERT_EQ(p.robots.size(), 2u);
  const allocation::Robot& r1 = p.robots[0];
  EXPECT_EQ(r1.type, "pusher");
  ASSERT_EQ(r1.devices.size(), 3u);
  EXPECT_EQ(r1.devices[1].name, "camera");
  EXPECT_EQ(r1.devices[2].name, "camera_2");
  EXPECT_EQ(r1.devices[1].attributes.at("rate"), 10);
  EXPECT_EQ(r1.devices[1].attributes.count("mount"), 0u);
  EXPECT_EQ(r1.resources, (std::vector<double>{0, 0, 2, 90, 6}));
  EXPECT_TRUE(r1.busy);
  ASSERT_TRUE(r1.pose.has_value());
  EXPECT_EQ(r1.pose->theta, 0.5);
  EXPECT_EQ(r1.group, (std::vector<std::string>{"m2_1", "m3_1"}));
  EXPECT_EQ(p.robots[1].resources, (std::vector<double>{2, 7, 0, 0, 0}));
  EXPECT_EQ(p.robots[1].devices[1].name, "second");
  const allocation::Task& t = p.tasks[0];
  EXPECT_EQ(t.arrival, 2);
  EXPECT_EQ(t.max_size, 3);
  ASSERT_EQ(t.needs.size(), 3u);
  EXPECT_EQ(t.needs[0].min.at("range"), 4);
  EXPECT_EQ(t.needs[0].weight, 0.5);
  EXPECT_EQ(t.needs[2].count, 2);
  ASSERT_EQ(t.constraints.size(), 2u);
  EXPECT_EQ(t.constraints[0].kind, allocation::Constraint::Kind::kSame);
  EXPECT_EQ(t.coalition_requires, (std::vector<double>{0, 5, 1, 0, 0}));
  EXPECT_EQ(t.robot_requires, (std::vector<double>{0, 0, 0, 0, 2}));
  EXPECT_EQ(t.params.At("k").AsNumber(), 2);
  EXPECT_EQ(t.params.At("k").path(), "tasks[0].params.k");
  EXPECT_EQ(f.method, "optimal");
  EXPECT_EQ(f.params.At("node_limit").path(), "allocation.params.node_limit");
  // Run criteria belong to `coalesce run`: only the allocation one is kept.
  ASSERT_EQ(f.expectations.size(), 1u);
  EXPECT_NE(f.expectations[0].check.Find("unassigned"), nullptr);
  // The default visibility is geometric from poses: r1 at (1, 2) facing 0.5 rad
  // cannot see r2 at (3, 4) (bearing 0.785 - 0.5 = 0.285 rad, camera_2's half
  // field 45 deg, distance 2.83 of 4).
  ASSERT_NE(p.visibility, nullptr);
  auto s = p.visibility->Sees(0, 2, 1);
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->range, std::sqrt(8.0), 1e-12);
}

TEST(ProblemLoaderTest, ScenarioTeamComesFromItsWorldFile) {
  // No robots and no robot_types here: the team is the world file's, as
  // `coalesce run` builds it; a type given here replaces the world's.
  const char* kText = R"(
world: worlds/arena_10x10.yaml
resource_space:
  laser: {rarity: 1, attributes: {range: {max: 10, combine: max}}}
  bumper: {rarity: 1, attributes: {push: {max: 20, combine: sum}}}
%s
tasks:
  - {id: t1, value: 1, needs: [{kind: laser}]}
)";
  char text[1024];
  std::snprintf(text, sizeof text, kText, "");
  const ProblemFile f = ParseProblemText(text, "scenario.yaml");
  ASSERT_GE(f.problem.robots.size(), 3u);
  EXPECT_EQ(f.problem.robots[0].id, "r1");
  EXPECT_EQ(f.problem.robots[2].id, "w1");
  ASSERT_EQ(f.problem.robots[2].devices.size(), 2u);
  EXPECT_EQ(f.problem.robots[2].devices[0].kind, "laser");
  EXPECT_EQ(f.problem.robots[2].devices[0].attributes.at("range"), 8);
  EXPECT_EQ(f.problem.robots[0].devices[0].kind, "bumper");
  std::snprintf(text, sizeof text, kText,
                "robot_types: {watcher: {devices: [{kind: laser, range: 3}]}}");
  const ProblemFile g = ParseProblemText(text, "scenario.yaml");
  EXPECT_EQ(g.problem.robots[2].devices[0].attributes.at("range"), 3);
  EXPECT_EQ(g.problem.robots[0].devices[0].kind, "bumper");  // pusher: still the world's
}

TEST(ProblemLoaderTest, VisibilityTableAndPlainForm) {
  const ProblemFile f = ParseProblemText(R"(
resources: {lift: {combine: sum}, range: {combine: max, max: 10}}
robots:
  - {id: r1, resources: {lift: 3, range: 8}, group: [g1, g2]}
  - {id: r2, resources: {lift: 1}, group: [g1, g3]}
tasks: [{id: t1, value: 5, requires: {lift: 4}}]
allocation: {method: optimal}
expect:
  - {task: t1, robots: [r1, r2]}
  - {method: optimal, params: {max_coalition_size: 1}, task: t1, unassigned: true}
)", "plain.yaml");
  EXPECT_EQ(f.problem.robots[1].resources, (std::vector<double>{1, 0}));
  EXPECT_EQ(f.problem.space.dimensions[1].max, 10);
  ASSERT_EQ(f.expectations.size(), 2u);
  EXPECT_EQ(f.expectations[1].method, "optimal");
  EXPECT_EQ(f.expectations[1].mark.line, 10);  // the text starts with a newline

  const ProblemFile g = ParseProblemText(R"(
resource_space: {fiducial: {attributes: {range: {max: 4, combine: max}}}}
robots:
  - {id: a, devices: [{kind: fiducial, range: 4}]}
  - {id: b, devices: [{kind: fiducial, name: front, range: 3}]}
visibility:
  - {observer: b, device: front, target: a, quality: 0.8, range: 2.5}
)", "vis.yaml");
  ASSERT_NE(g.problem.visibility, nullptr);
  ASSERT_TRUE(g.problem.visibility->Sees(1, 0, 0).has_value());
  EXPECT_EQ(g.problem.visibility->Sees(1, 0, 0)->quality, 0.8);
  EXPECT_FALSE(g.problem.visibility->Sees(0, 0, 1).has_value());
  try {
    ParseProblemText("resource_space: {fiducial: {}}\nrobots: [{id: a}]\nvisibility:\n"
                     "  - {observer: a, device: laser, target: a, quality: 1}\n",
                     "v.yaml");
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "v.yaml:4:27: visibility[0].device: expected the name or kind of a device of "
                 "robot a, got the string \"laser\"");
  }
}

TEST(ProblemLoaderTest, ExplicitFormRunsByIndex) {
  const std::string path = testing::TempDir() + "explicit.json";
  {
    std::ofstream f(path);
    f << R"({"n_agents": 2, "n_tasks": 2, "partition": false,
 "values": [[0, 0], [1, 4], [2, 1], [10, 3]],
 "expect": [{"total_value": 10}, {"task": 0, "robots": [0, 1]}, {"task": 1, "unassigned": true}]})";
  }
  std::string out, err;
  EXPECT_EQ(RunCli({"allocate", path, "--json"}, &out, &err), kExitOk) << err;
  EXPECT_EQ(out,
            "{\"method\":\"optimal\",\"assignments\":[{\"task\":0,\"robots\":[0,1],\"score\":10,"
            "\"score_name\":\"value\",\"leader\":null,\"slots\":{},\"details\":{}}],"
            "\"unassigned\":[{\"task\":1,\"reason\":\"no coalition adds value\"}],\"plan\":[],"
            "\"idle\":[],"
            "\"total_value\":10,\"stats\":{\"generated\":0,\"evaluated\":6,\"feasible\":0,"
            "\"executable\":0,\"messages\":0,\"message_bytes\":0,\"extra\":{\"dp_states\":6,"
            "\"proven_optimal\":1}},\"trace\":[]}\n");
  EXPECT_NE(err.find("all 3 expectation(s) passed"), std::string::npos);
}

TEST(ProblemLoaderTest, FailedExpectationExits1AndParamOverrides) {
  const std::string path = testing::TempDir() + "lift.yaml";
  {
    std::ofstream f(path);
    f << "resources: {lift: {combine: sum}}\n"
         "robots: [{id: a, resources: {lift: 3}}, {id: b, resources: {lift: 3}}]\n"
         "tasks: [{id: t, value: 5, requires: {lift: 6}}]\n"
         "allocation: {method: optimal}\n"
         "expect:\n"
         "  - {task: t, robots: [a, b]}\n"
         "  - {total_value: {min: 6}}\n";
  }
  std::string out, err;
  EXPECT_EQ(RunCli({"allocate", path}, &out, &err), kExitExpectFailed);
  EXPECT_NE(out.find("PASS  " + path + ":6  [optimal] expected task t robots [a, b]; measured task t "
                     "robots [a, b]"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("FAIL  " + path + ":7  [optimal] expected total_value >= 6; measured "
                     "total_value 5"),
            std::string::npos)
      << out;
  // A size bound of 1 leaves the task unserved; a bad value is bad input.
  EXPECT_EQ(RunCli({"allocate", path, "--param", "max_coalition_size=1", "--json"}, &out, &err),
            kExitExpectFailed);
  EXPECT_NE(out.find("\"unassigned\":[{\"task\":\"t\""), std::string::npos) << out;
  EXPECT_EQ(RunCli({"allocate", path, "--param", "node_limit=zero"}, &out, &err), kExitBadInput);
  EXPECT_EQ(err,
            "coalesce allocate: --param node_limit: expected a finite number, got the string "
            "\"zero\"\n");
}

// Every ```yaml block of allocation/README.md is a complete problem file.
TEST(ProblemLoaderTest, ReadmeExamplesParse) {
  std::ifstream in("allocation/README.md");
  ASSERT_TRUE(in) << "run from the repository root";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  int parsed = 0, waiting = 0;
  for (size_t at = text.find("```yaml\n"); at != std::string::npos;
       at = text.find("```yaml\n", at)) {
    at += 8;
    const size_t end = text.find("```", at);
    const std::string block = text.substr(at, end - at);
    // Examples of methods not registered in this build (before every method
    // is merged) are only syntax-checked.
    auto doc = Document::Parse(block, "README.md");
    bool all_known = true;
    for (const std::string& m : {std::string("leader-follower"), std::string("exhaustive-15"),
                                 std::string("vig-adams"), std::string("hierarchical"),
                                 std::string("iq-asymtre")}) {
      if (block.find("method: " + m) != std::string::npos &&
          allocation::Registry::Global().Find(m) == nullptr) {
        all_known = false;
      }
    }
    if (!all_known) {
      ++waiting;
      at = end + 3;
      continue;
    }
    try {
      ProblemFile f = ParseProblemText(block, "README.md");
      (void)f;
      ++parsed;
    } catch (const LoadError& e) {
      ADD_FAILURE() << e.what() << "\n" << block;
    }
    at = end + 3;
  }
  EXPECT_GE(parsed, 3);
  EXPECT_EQ(parsed + waiting, 7);
}

}  // namespace
}  // namespace coalesce::cli
