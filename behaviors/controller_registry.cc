#include "behaviors/controller_registry.h"

#include <stdexcept>
#include <utility>

#include "sim/rng.h"

namespace coalesce::behaviors {
namespace {

constexpr double kTiny = 1e-9;  // "greater than zero" as an inclusive bound
constexpr double kInf = std::numeric_limits<double>::infinity();

std::unique_ptr<Controller> MakeWander(const ControllerContext& c) {
  WanderParams p;
  p.speed = c.params.at("speed");
  p.avoid_distance = c.params.at("avoid_distance");
  p.turn_speed = c.params.at("turn_speed");
  return std::make_unique<WanderController>(p, sim::DeriveStream(c.seed, c.robot_id + "/wander"));
}

// The built-ins, in the order error messages list them.
void RegisterBuiltins(ControllerRegistry& r) {
  r.Register({"idle", "stand still (wheels at 0)", {},
              [](const ControllerContext&) { return std::make_unique<ScriptController>(
                                                 std::vector<ScriptController::Step>{}); }});
  const WanderParams d;
  r.Register({"wander",
              "cruise, curve at random, turn away from what the laser or sonar sees, back off on a bump",
              {{.name = "speed", .default_value = d.speed, .min = kTiny, .max = kInf,
                .help = "cruise speed of both wheels", .unit = "m/s"},
               {.name = "avoid_distance", .default_value = d.avoid_distance, .min = kTiny, .max = kInf,
                .help = "turn away from anything nearer", .unit = "m"},
               {.name = "turn_speed", .default_value = d.turn_speed, .min = kTiny, .max = kInf,
                .help = "wheel speed when turning in place", .unit = "m/s"}},
              MakeWander});
  r.Register({"script", "replay the robot's `script:` wheel commands", {},
              [](const ControllerContext& c) { return std::make_unique<ScriptController>(c.script); }});
}

}  // namespace

ControllerRegistry& ControllerRegistry::Global() {
  static ControllerRegistry* registry = [] {
    auto* r = new ControllerRegistry();
    RegisterBuiltins(*r);
    return r;
  }();
  return *registry;
}

void ControllerRegistry::Register(ControllerInfo info) {
  if (!info.make) throw std::invalid_argument("controller '" + info.name + "' needs a factory");
  CheckNumberParams("controller '" + info.name + "'", info.params);
  NamedRegistry::Register(std::move(info));
}

std::map<std::string, double> ControllerParams(const ControllerInfo& info,
                                               const std::map<std::string, double>& given) {
  std::map<std::string, double> out;
  for (const NumberParam& p : info.params) {
    const auto it = given.find(p.name);
    out[p.name] = it != given.end() ? it->second : p.default_value;
  }
  return out;
}

}  // namespace coalesce::behaviors
