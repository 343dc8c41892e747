// The scenario keys that tune the live loop's monitors (scenarios/README.md):
//   fault_monitor: {stall_window, average, probe_time, probe_speed, silent_periods}
//     the fault monitor's thresholds (behaviors/fault_monitor.h); whether it
//     runs is still the `faults:` key's presence;
//   jams: {enabled, window, progress, proximity, backoff, clear, timeout, dead_backoff}
//     the jam watch and its yield rule (behaviors/jam_monitor.h).
// A key left out keeps its documented default (the structs' initializers).
#ifndef COALESCE_BEHAVIORS_LIVE_MONITOR_KEYS_H_
#define COALESCE_BEHAVIORS_LIVE_MONITOR_KEYS_H_

#include "behaviors/fault_monitor.h"
#include "behaviors/jam_monitor.h"
#include "sim/yaml_file.h"

namespace coalesce::live {

using sim::Node;

// Reads `root`'s fault_monitor and jams keys, when present, into the options;
// bad input throws LoadError naming the key.
void ReadMonitorKeys(const Node& root, behaviors::FaultMonitorOptions* faults,
                     behaviors::JamOptions* jams);

}  // namespace coalesce::live

#endif  // COALESCE_BEHAVIORS_LIVE_MONITOR_KEYS_H_
