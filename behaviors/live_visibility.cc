#include "behaviors/live_visibility.h"

#include <map>
#include <string>

#include "sim/line_of_sight.h"

namespace coalesce::behaviors {

LiveVisibility::LiveVisibility(const sim::WorldDef& def, const std::vector<allocation::Robot>& robots,
                               std::vector<sim::BodyState> bodies, const std::vector<int>& robot_body,
                               const sim::RobotSensors* sensors)
    : bodies_(std::move(bodies)), robot_body_(robot_body) {
  index_.Build(bodies_);
  devices_.resize(robots.size());
  for (size_t r = 0; r < robots.size() && r < def.robots.size(); ++r) {
    auto type = def.robot_types.find(def.robots[r].type);
    if (type == def.robot_types.end()) continue;
    const std::vector<sim::DeviceDef>& sim_devices = type->second.devices;
    std::map<std::string, int> seen_of_kind;
    for (const allocation::Device& d : robots[r].devices) {
      DeviceRef ref;
      const int k = seen_of_kind[d.kind]++;
      int of_kind = 0;
      // By name first: a round's robots may lack devices a fault took away,
      // so the k-th of a kind is only the fallback for unnamed devices.
      int named = -1;
      for (size_t i = 0; i < sim_devices.size(); ++i) {
        if (!d.name.empty() && sim_devices[i].kind == d.kind && sim_devices[i].name == d.name) {
          named = static_cast<int>(i);
        }
      }
      for (size_t i = 0; i < sim_devices.size(); ++i) {
        if (named >= 0 ? static_cast<int>(i) != named
                       : (sim_devices[i].kind != d.kind || of_kind++ != k)) {
          continue;
        }
        const sim::DeviceKind kind = sim::ParseDeviceKind(d.kind);
        bool enabled = true;
        if (sensors != nullptr && static_cast<int>(r) < sensors->RobotCount()) {
          const sim::RobotReadings& readings = sensors->Readings(static_cast<int>(r));
          if (i < readings.devices.size()) enabled = readings.devices[i].enabled;
        }
        ref.copy = sim_devices[i];
        ref.usable = enabled && (kind == sim::DeviceKind::kFiducial || kind == sim::DeviceKind::kCamera);
        break;
      }
      devices_[r].push_back(std::move(ref));
    }
  }
}

std::optional<allocation::Sighting> LiveVisibility::Sees(int observer, int device, int target) const {
  const int n = static_cast<int>(devices_.size());
  if (observer < 0 || observer >= n || target < 0 || target >= n || observer == target) {
    return std::nullopt;
  }
  if (device < 0 || device >= static_cast<int>(devices_[observer].size())) return std::nullopt;
  const DeviceRef& ref = devices_[observer][device];
  if (!ref.usable || observer >= static_cast<int>(robot_body_.size()) ||
      target >= static_cast<int>(robot_body_.size())) {
    return std::nullopt;
  }
  const std::optional<sim::DeviceSight> s =
      sim::DeviceSees(index_, bodies_, robot_body_[observer], ref.copy, robot_body_[target]);
  if (!s) return std::nullopt;
  allocation::Sighting out;
  out.range = s->range;
  out.bearing = s->bearing;
  out.relative_heading = s->relative_heading;
  out.quality = s->quality;
  return out;
}

bool LiveVisibility::SeesAfterTurning(int observer, int device, int target) const {
  const int n = static_cast<int>(devices_.size());
  if (observer < 0 || observer >= n || target < 0 || target >= n || observer == target)
    return false;
  if (device < 0 || device >= static_cast<int>(devices_[observer].size())) return false;
  const DeviceRef& ref = devices_[observer][device];
  if (!ref.usable || observer >= static_cast<int>(robot_body_.size()) ||
      target >= static_cast<int>(robot_body_.size())) {
    return false;
  }
  sim::DeviceDef all_round = ref.copy;
  all_round.attributes["fov"] = 360;
  return sim::DeviceSees(index_, bodies_, robot_body_[observer], all_round, robot_body_[target])
      .has_value();
}

bool LiveVisibility::FiducialSees(int observer, int target) const {
  if (observer < 0 || observer >= static_cast<int>(devices_.size())) return false;
  for (size_t d = 0; d < devices_[observer].size(); ++d) {
    const DeviceRef& ref = devices_[observer][d];
    if (ref.usable && ref.copy.kind == "fiducial" && Sees(observer, static_cast<int>(d), target)) return true;
  }
  return false;
}

}  // namespace coalesce::behaviors
