// Controllers by name: what drives a robot while it serves no task. Each
// entry has one line of help and its numeric parameters with ranges, which a
// scenario's `controllers:` entry sets (`{behavior: NAME, PARAM: value}`).
// The built-ins (idle, wander, script) register themselves on first use; a
// user's own controller joins with ControllerRegistry::Global().Register
// before a scenario naming it is loaded, without editing the library.
#ifndef COALESCE_BEHAVIORS_CONTROLLER_REGISTRY_H_
#define COALESCE_BEHAVIORS_CONTROLLER_REGISTRY_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "behaviors/controller.h"
#include "behaviors/named_registry.h"
#include "behaviors/wander.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

// What a controller is built from: one robot of a run.
struct ControllerContext {
  int robot = -1;                         // index into WorldDef::robots
  std::string robot_id;
  std::uint64_t seed = 0;                 // the run's seed; derive the robot's own stream
                                          // with sim::DeriveStream(seed, robot_id + "/NAME")
  std::map<std::string, double> params;   // every declared parameter: the file's value or its default
  std::vector<ScriptController::Step> script;  // the robot's `script:` commands, by time
  const sim::RobotTypeDef* type = nullptr;      // body limits and devices (read-only)
};

struct ControllerInfo {
  std::string name;  // as written in controllers.ROBOT.behavior
  std::string help;  // one line
  std::vector<NumberParam> params;
  std::function<std::unique_ptr<Controller>(const ControllerContext& context)> make;
};

class ControllerRegistry : public NamedRegistry<ControllerInfo> {
 public:
  // The process-wide registry, built-in controllers registered on first use.
  static ControllerRegistry& Global();
  // As NamedRegistry::Register; also throws when `make` is empty or a
  // parameter's default lies outside its range.
  void Register(ControllerInfo info);
};

// `info`'s parameters: the defaults with `given` set over them.
std::map<std::string, double> ControllerParams(const ControllerInfo& info,
                                               const std::map<std::string, double>& given);

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_CONTROLLER_REGISTRY_H_
