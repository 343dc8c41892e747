// The overlay a run's snapshots and video frames are drawn with: device
// fields, sight lines, coalition colours and task lines.
#ifndef COALESCE_TOOLS_CLI_OVERLAY_H_
#define COALESCE_TOOLS_CLI_OVERLAY_H_

#include "behaviors/task_manager.h"
#include "sim/render.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "tools/cli/scenario_loader.h"

namespace coalesce::cli {

// `tasks` may be null (a run without tasks).
sim::RenderOverlay MakeOverlay(const Scenario& s, const sim::SensorSystem& sensors,
                               const sim::World& world, double time,
                               const behaviors::TaskManager* tasks);

}  // namespace coalesce::cli

#endif  // COALESCE_TOOLS_CLI_OVERLAY_H_
