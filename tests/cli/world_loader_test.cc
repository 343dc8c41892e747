// World loading: the example worlds load into the structs they describe, and
// every file in tests/cli/bad_worlds/ fails with exactly the message in its
// sidecar .expected file (file:line:col: path: expected X, got Y).
#include "sim/world_file.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/world.h"
#include "tests/cli/bad_files.h"

namespace coalesce::cli {
namespace {

using sim::CheckWorld;
using sim::Document;
using sim::Node;
using sim::LoadWorldFile;
using sim::ParseWorld;
using sim::ReadRobots;
using sim::ReadRobotTypes;
using sim::ReadWorldKeys;
using sim::WorldFile;

namespace fs = std::filesystem;

TEST(WorldLoaderTest, EveryBadWorldFailsWithItsExpectedMessage) {
  ExpectEveryBadFileFails(fs::path(COALESCE_SOURCE_DIR) / "tests/cli/bad_worlds", 25,
                          [](const std::string& text, const std::string& path) {
                            ParseWorld(text, path);
                          });
}

// Issue 11: defaults are resolved once, at load, from the one table; a device
// that states nothing carries every attribute of its kind with its default.
TEST(WorldLoaderTest, ADeviceWithoutAttributesGetsTheTablesDefaults) {
  const sim::WorldDef def = ParseWorld(R"(
robot_types:
  bare: {devices: [{kind: bumper}, {kind: camera}, {kind: fiducial}, {kind: laser}, {kind: sonar},
                   {kind: gps}, {kind: odometry}, {kind: arm}, {kind: container}, {kind: comm}]}
  given: {devices: [{kind: camera, range: 3}]}
)", "d.yaml").def;
  const std::vector<sim::DeviceDef>& devices = def.robot_types.at("bare").devices;
  ASSERT_EQ(devices.size(), allocation::DeviceTable().size());
  for (size_t i = 0; i < devices.size(); ++i) {
    const allocation::DeviceKindSpec& spec = allocation::DeviceTable()[i];
    ASSERT_EQ(devices[i].kind, spec.kind);
    EXPECT_EQ(devices[i].attributes.size(), spec.attributes.size() + 1) << spec.kind;  // + rate
    EXPECT_EQ(devices[i].Attr("rate"), 10) << spec.kind;
    for (const allocation::DeviceAttribute& a : spec.attributes)
      EXPECT_EQ(devices[i].Attr(a.name), a.default_value) << spec.kind << "." << a.name;
  }
  // The disputed ones, by value: what the sensor models simulate.
  EXPECT_EQ(devices[1].Attr("range"), 6);   // camera (forage assumed 5)
  EXPECT_EQ(devices[3].Attr("fov"), 180);   // laser (the overlay drew 270)
  EXPECT_EQ(devices[9].Attr("range"), 10);  // comm (IQ-ASyMTRe assumed no limit)
  const sim::DeviceDef& given = def.robot_types.at("given").devices[0];
  EXPECT_EQ(given.Attr("range"), 3);  // a stated value wins
  EXPECT_EQ(given.Attr("fov"), 60);
  // A definition built in code without the loader fails loudly, not with a guess.
  sim::DeviceDef raw;
  raw.kind = "camera";
  EXPECT_THROW(raw.Attr("range"), std::logic_error);
}

TEST(WorldLoaderTest, ExampleArenaLoadsAndBuilds) {
  const std::string path = std::string(COALESCE_SOURCE_DIR) + "/worlds/arena_10x10.yaml";
  const sim::WorldDef def = LoadWorldFile(path);
  EXPECT_EQ(def.name, "arena_10x10");
  EXPECT_EQ(def.arena.width, 10);
  EXPECT_TRUE(def.arena.walls);
  ASSERT_GE(def.obstacles.size(), 3u);
  ASSERT_GE(def.objects.size(), 4u);
  const sim::ObjectDef& crate = def.objects[0];
  EXPECT_EQ(crate.id, "crate1");
  EXPECT_EQ(crate.kind, "box");
  EXPECT_EQ(crate.mass, 15);
  EXPECT_EQ(crate.ground_friction, 0.25);
  EXPECT_EQ(crate.fiducial_id, 101);
  EXPECT_EQ(crate.shape.half_extents.x, 0.5);
  ASSERT_TRUE(def.robot_types.count("pusher"));
  const sim::RobotTypeDef& pusher = def.robot_types.at("pusher");
  EXPECT_EQ(pusher.max_force, 25);
  ASSERT_EQ(pusher.devices.size(), 3u);
  EXPECT_EQ(pusher.devices[1].kind, "camera");
  EXPECT_EQ(pusher.devices[1].name, "camera");
  EXPECT_EQ(pusher.devices[1].Attr("fov"), 60);
  EXPECT_EQ(pusher.devices[2].mount.x, 0.2);
  ASSERT_GE(def.robots.size(), 2u);
  EXPECT_EQ(def.robots[0].group, (std::vector<std::string>{"m2_1", "m3_1"}));
  auto world = sim::MakeBox2dWorld(def);
  EXPECT_EQ(world->Bodies().size(), 4 + def.obstacles.size() + def.objects.size() + def.robots.size());
}

TEST(WorldLoaderTest, ColorsPolygonsAndDeviceNames) {
  WorldFile w = ParseWorld(R"(
obstacles:
  - {id: wedge, shape: polygon, vertices: [[0, 0], [0, 1], [1, 0]], pose: [7, 7]}
objects:
  - {id: p1, kind: puck, shape: circle, radius: 0.05, pose: [2, 8], color: red}
  - {id: p2, kind: puck, shape: circle, radius: 0.05, pose: [3, 8], color_name: blue}
  - {id: p3, kind: puck, shape: circle, radius: 0.05, pose: [4, 8], color: [1, 2, 3], color_name: dark}
robot_types:
  eye:
    devices: [{kind: camera}, {kind: camera}, {kind: sonar, name: s}]
)",
                           "w.yaml");
  // Clockwise vertices are reversed into counter-clockwise order.
  const auto& v = w.def.obstacles[0].shape.vertices;
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].x, 1);
  EXPECT_EQ(v[2].y, 0);
  EXPECT_EQ(w.def.objects[0].color_name, "red");
  EXPECT_EQ(w.def.objects[0].color.r, 220);
  EXPECT_EQ(w.def.objects[1].color_name, "blue");
  EXPECT_EQ(w.def.objects[1].color.b, 220);
  EXPECT_EQ(w.def.objects[2].color_name, "dark");
  EXPECT_EQ(w.def.objects[2].color.g, 2);
  const auto& d = w.def.robot_types.at("eye").devices;
  EXPECT_EQ(d[0].name, "camera");
  EXPECT_EQ(d[1].name, "camera_2");
  EXPECT_EQ(d[2].name, "s");
}

TEST(WorldLoaderTest, PiecesServeAScenarioLoader) {
  // A scenario holds world keys beside its own and declares extra kinds.
  auto doc = Document::Parse(R"(
seed: 3
arena: {width: 6, height: 4}
robot_types:
  lifter:
    cost: 3
    devices: [{kind: gripper, lift: 4}]
robots:
  - {id: r1, type: lifter, pose: [1, 1]}
  - {id: r2, type: lifter, pose: [1.2, 1], busy: true}
)",
                             "s.yaml");
  const Node root = doc->Root();
  root.CheckKeys({"seed", "arena", "robot_types", "robots"});
  sim::WorldDef def;
  ReadWorldKeys(root, def);
  EXPECT_THROW(ReadRobotTypes(root.Get("robot_types"), def, {"gripper"}), LoadError);  // cost
  EXPECT_THROW(ReadRobotTypes(root.Get("robot_types"), def, {}, {"cost"}), LoadError);  // gripper
  ReadRobotTypes(root.Get("robot_types"), def, {"gripper"}, {"cost"});
  EXPECT_EQ(def.robot_types.at("lifter").devices[0].Attr("lift"), 4);
  EXPECT_THROW(ReadRobots(root.Get("robots"), def), LoadError);  // busy
  def.robots.clear();
  ReadRobots(root.Get("robots"), def, {"busy"});
  EXPECT_EQ(def.arena.width, 6);
  try {
    CheckWorld(*doc, def);
    FAIL() << "overlapping robots were accepted";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.mark().line, 10);
    EXPECT_EQ(e.path(), "robots[1].pose");
    EXPECT_EQ(e.expected(), "a start pose clear of robot r1");
  }
}

TEST(WorldLoaderTest, IssuesPointIntoTheFileTheyCameFrom) {
  auto world = Document::Parse("objects:\n  - {id: crate, shape: box, size: [1, 1], pose: [5, 5]}\n", "w.yaml");
  auto scenario = Document::Parse(
      "robot_types:\n  pusher: {}\nrobots:\n  - {id: r1, type: pusher, pose: [4.6, 5]}\n", "s.yaml");
  sim::WorldDef def;
  ReadWorldKeys(world->Root(), def);
  ReadRobotTypes(scenario->Root().Get("robot_types"), def, {});
  ReadRobots(scenario->Root().Get("robots"), def);
  try {
    CheckWorld(*world, *scenario, def);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_STREQ(e.what(),
                 "s.yaml:4:34: robots[0].pose: expected a start pose clear of object crate, got an overlap of 0.325 m");
  }
  def.robots[0].pose = {2, 2, 0};
  def.objects[0].pose = {9.8, 5, 0};
  try {
    CheckWorld(*world, *scenario, def);
    FAIL();
  } catch (const LoadError& e) {
    EXPECT_EQ(e.mark().file, "w.yaml");
    EXPECT_EQ(e.path(), "objects[0].pose");
  }
}

}  // namespace
}  // namespace coalesce::cli
