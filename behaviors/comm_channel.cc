#include "behaviors/comm_channel.h"

#include <algorithm>
#include <cmath>

namespace coalesce::behaviors {

CommModel::CommModel(const sim::WorldDef& def)
    : comm_devices_(def.robots.size()), position_(def.robots.size()), range_(def.robots.size(), -1) {
  for (size_t r = 0; r < def.robots.size(); ++r) {
    position_[r] = {def.robots[r].pose.x, def.robots[r].pose.y};
    auto type = def.robot_types.find(def.robots[r].type);
    if (type == def.robot_types.end()) continue;
    for (size_t i = 0; i < type->second.devices.size(); ++i) {
      const sim::DeviceDef& d = type->second.devices[i];
      if (sim::ParseDeviceKind(d.kind) != sim::DeviceKind::kComm) continue;
      comm_devices_[r].push_back({static_cast<int>(i), d.Attr("range")});
    }
    if (!comm_devices_[r].empty()) range_[r] = comm_devices_[r].front().second;
  }
}

void CommModel::Update(const std::vector<sim::BodyState>& bodies, const std::vector<int>& robot_body,
                       const sim::RobotSensors* sensors) {
  for (size_t r = 0; r < position_.size() && r < robot_body.size(); ++r) {
    const sim::Pose2& p = bodies[robot_body[r]].pose;
    position_[r] = {p.x, p.y};
    // The first working comm device counts, as in SensorSystem::InCommRange.
    range_[r] = -1;
    for (const auto& [index, range] : comm_devices_[r]) {
      bool enabled = true;
      if (sensors != nullptr && static_cast<int>(r) < sensors->RobotCount()) {
        const sim::RobotReadings& readings = sensors->Readings(static_cast<int>(r));
        if (static_cast<size_t>(index) < readings.devices.size()) {
          enabled = readings.devices[index].enabled;
        }
      }
      if (enabled) {
        range_[r] = range;
        break;
      }
    }
  }
}

bool CommModel::Reaches(int from, int to) const {
  const int n = static_cast<int>(range_.size());
  if (from < 0 || from >= n || to < 0 || to >= n) return false;
  if (range_[from] < 0 || range_[to] < 0) return false;
  return sim::Norm(position_[from] - position_[to]) <= std::min(range_[from], range_[to]);
}

CoalitionChannel::CoalitionChannel(std::vector<int> members, std::shared_ptr<const CommModel> model)
    : members_(std::move(members)), model_(std::move(model)) {}

void CoalitionChannel::Deliver(int key, std::size_t index) {
  const Message& m = log_[index];
  inbox_[key].push_back(index);
  latest_[{key, m.topic, m.from}] = index;
  latest_[{key, m.topic, -1}] = index;
}

void CoalitionChannel::Post(const Message& message) {
  log_.push_back(message);
  const std::size_t index = log_.size() - 1;
  if (!model_) {
    Deliver(-1, index);
    return;
  }
  // The sender keeps its own message whatever its comm device says.
  bool sender_is_member = false;
  for (int r : members_) {
    sender_is_member |= r == message.from;
    if (r == message.from || model_->Reaches(message.from, r)) Deliver(r, index);
  }
  if (!sender_is_member) Deliver(message.from, index);
}

const Message* CoalitionChannel::Latest(int robot, const std::string& topic, int from) const {
  auto it = latest_.find({Key(robot), topic, from});
  return it == latest_.end() ? nullptr : &log_[it->second];
}

std::vector<Message> CoalitionChannel::ReceivedSince(int robot, std::size_t* cursor) const {
  std::vector<Message> out;
  auto it = inbox_.find(Key(robot));
  if (it == inbox_.end()) return out;
  const std::vector<std::size_t>& inbox = it->second;
  for (std::size_t k = std::min(*cursor, inbox.size()); k < inbox.size(); ++k) {
    out.push_back(log_[inbox[k]]);
  }
  *cursor = inbox.size();
  return out;
}

}  // namespace coalesce::behaviors
