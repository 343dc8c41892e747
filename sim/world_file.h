// Strict YAML loading of worlds (arena, physics, obstacles, objects, robot
// types, robots) into sim::WorldDef. The keys are documented in
// worlds/README.md. Every problem is a LoadError
//   file:line:col: key.path: expected X, got Y
// The pieces are separate so the scenario loader can read the same keys from
// a scenario file (inline world, robot_types, robots) and check the result
// against the document they came from.
#ifndef COALESCE_SIM_WORLD_FILE_H_
#define COALESCE_SIM_WORLD_FILE_H_

#include <memory>
#include <string>
#include <vector>

#include "sim/world_def.h"
#include "sim/yaml_file.h"

namespace coalesce::sim {

// The keys ReadWorldKeys reads: name, arena, physics, sensing, obstacles, objects.
const std::vector<std::string>& WorldKeys();
// The keys a world file may hold: WorldKeys() plus robot_types and robots.
const std::vector<std::string>& WorldFileKeys();
// Device kinds every world knows: bumper, camera, fiducial, laser, sonar,
// gps, odometry, arm, container, comm.
const std::vector<std::string>& BuiltinDeviceKinds();

// Reads whichever of WorldKeys() `map` holds into `def` (absent keys keep
// their defaults). Does not check for unknown keys in `map` itself: the
// caller knows which other keys its file allows (CheckKeys).
void ReadWorldKeys(const Node& map, sim::WorldDef& def);

// Reads the `robot_types` map (name -> {body, color, devices}) into
// def.robot_types, replacing types of the same name. A device kind must be a
// built-in kind or one of `declared_kinds` (a scenario's resource_space).
// `extra_type_keys` are further keys allowed in a type's map that another
// reader (e.g. the allocation problem loader) handles; they are skipped here.
void ReadRobotTypes(const Node& robot_types, sim::WorldDef& def,
                    const std::vector<std::string>& declared_kinds,
                    const std::vector<std::string>& extra_type_keys = {});

// Appends the `robots` list to def.robots. Types are resolved later, by
// ValidateWorldDef (CheckWorld), so robot_types may come after robots.
// `extra_robot_keys` are further keys allowed in a robot's map, skipped here.
void ReadRobots(const Node& robots, sim::WorldDef& def,
                const std::vector<std::string>& extra_robot_keys = {});

// Building blocks, shared with other loaders.
// A pose [x, y] or [x, y, theta]: metres, radians.
sim::Pose2 ReadPose(const Node& node);
// A color [r, g, b] (whole numbers 0-255) or a palette name (red, green,
// blue, yellow, orange, purple, cyan, magenta, white, black, gray). Sets
// `*name` to the palette name when given by name (when name is not null).
sim::Color ReadColor(const Node& node, std::string* name);
// The palette color of `name`; false when it is not a palette name.
bool PaletteColor(const std::string& name, sim::Color* color);
// The shape keys of `map`: shape (box|circle|polygon) with size [w, h],
// radius, or vertices [[x, y], ...] (clockwise lists are reversed). The
// caller checks the map's other keys.
sim::Shape ReadShape(const Node& map);

// Runs sim::ValidateWorldDef and throws the first issue as a LoadError at the
// position of its key path in `doc`.
void CheckWorld(const Document& doc, const sim::WorldDef& def);
// The same when the world keys came from `world_doc` (a world file named by a
// scenario) and robot_types/robots from `robots_doc` (the scenario): issues
// under robots or robot_types point into robots_doc, the others into world_doc.
void CheckWorld(const Document& world_doc, const Document& robots_doc, const sim::WorldDef& def);

// A loaded world file; the document is kept so later errors keep positions.
struct WorldFile {
  std::unique_ptr<Document> doc;
  sim::WorldDef def;
};
// Loads, reads and checks a world file (built-in device kinds only).
WorldFile LoadWorld(const std::string& path);
// The same from text, as if read from `file` (tests).
WorldFile ParseWorld(const std::string& text, const std::string& file);
// LoadWorld(path).def.
sim::WorldDef LoadWorldFile(const std::string& path);

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_WORLD_FILE_H_
