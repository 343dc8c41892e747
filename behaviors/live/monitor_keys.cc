#include "behaviors/live/monitor_keys.h"

namespace coalesce::live {

void ReadMonitorKeys(const Node& root, behaviors::FaultMonitorOptions* faults,
                     behaviors::JamOptions* jams) {
  if (auto f = root.Find("fault_monitor")) {
    f->CheckKeys({"stall_window", "average", "probe_time", "probe_speed", "silent_periods"});
    if (auto v = f->Find("stall_window")) faults->stall_window = v->PositiveNumber();
    if (auto v = f->Find("average")) faults->average = v->PositiveNumber();
    if (auto v = f->Find("probe_time")) faults->probe_time = v->PositiveNumber();
    if (auto v = f->Find("probe_speed")) faults->probe_speed = v->PositiveNumber();
    if (auto v = f->Find("silent_periods")) faults->silent_periods = v->PositiveNumber();
    // Each end's average must fit twice in the window it summarises.
    if (faults->average * 2 > faults->stall_window) {
      f->Get("average").Fail("at most half of stall_window");
    }
  }
  if (auto j = root.Find("jams")) {
    j->CheckKeys({"enabled", "window", "progress", "proximity", "backoff", "clear", "timeout", "dead_backoff", "aside"});
    if (auto v = j->Find("enabled")) jams->enabled = v->Bool();
    if (auto v = j->Find("window")) jams->window = v->PositiveNumber();
    if (auto v = j->Find("progress")) jams->progress = v->PositiveNumber();
    if (auto v = j->Find("proximity")) jams->proximity = v->NonNegativeNumber();
    if (auto v = j->Find("backoff")) jams->backoff = v->PositiveNumber();
    if (auto v = j->Find("clear")) jams->clear = v->PositiveNumber();
    if (auto v = j->Find("timeout")) jams->timeout = v->PositiveNumber();
    if (auto v = j->Find("dead_backoff")) jams->dead_backoff = v->PositiveNumber();
    if (auto v = j->Find("aside")) jams->aside = v->PositiveNumber();
  }
}

}  // namespace coalesce::live
