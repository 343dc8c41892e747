// Coalition channels of the live loop and the comm device model that decides
// who hears whom.
//
// The rule (CommModel): a message posted by robot s reaches robot r (r != s)
// when both carry an enabled `comm` device and the distance between their
// body centres at the instant of posting is within the smaller of the two
// devices' `range` attributes [m, default 10, as sim::SensorSystem's comm
// model and allocation::CanCommunicate]. A robot without a comm device (or
// whose comm device is dead) hears nothing and is heard by nobody; it always
// keeps what it posted itself. A scenario whose robots carry no comm devices
// but whose behaviors need to talk may say `allocation: {messages: everyone}`
// to connect every member of a coalition with every other (the rule of the
// first live loop, MessageReach::kEveryone).
//
// Messages are kept once in a log; each receiver has an inbox of indices into
// it and a map (topic, sender) -> newest, so Latest is a lookup and
// ReceivedSince copies only what is new.
#ifndef COALESCE_BEHAVIORS_COMM_CHANNEL_H_
#define COALESCE_BEHAVIORS_COMM_CHANNEL_H_

#include <cstddef>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "behaviors/task_behavior.h"
#include "sim/sensors.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::behaviors {

enum class MessageReach { kCommRange, kEveryone };

// Per robot: its body position and comm range at the last Update (the rule
// above). Robots are indices into WorldDef::robots.
class CommModel {
 public:
  explicit CommModel(const sim::WorldDef& def);
  // Reads the bodies' positions and, from `sensors` (may be null: every
  // comm device counts as working), which comm devices are enabled.
  void Update(const std::vector<sim::BodyState>& bodies, const std::vector<int>& robot_body,
              const sim::RobotSensors* sensors);
  // Whether a message of `from` reaches `to` now; false for an unknown robot.
  bool Reaches(int from, int to) const;

 private:
  std::vector<std::vector<std::pair<int, double>>> comm_devices_;  // (device index, range)
  std::vector<sim::Vec2> position_;
  std::vector<double> range_;
};

// A coalition's channel. With a model, only members the sender reaches (at
// the instant of Post) receive a message; without one (nullptr), every
// member and anybody else who asks receives everything.
class CoalitionChannel final : public Channel {
 public:
  CoalitionChannel(std::vector<int> members, std::shared_ptr<const CommModel> model);
  void Post(const Message& message) override;
  const Message* Latest(int robot, const std::string& topic, int from = -1) const override;
  std::vector<Message> ReceivedSince(int robot, std::size_t* cursor) const override;
  // Messages posted on this channel so far (summary.json tasks[].messages).
  std::size_t Posted() const { return log_.size(); }

 private:
  int Key(int robot) const { return model_ ? robot : -1; }
  void Deliver(int key, std::size_t index);

  std::vector<int> members_;
  std::shared_ptr<const CommModel> model_;
  std::deque<Message> log_;  // a deque: Latest's pointers survive later posts
  std::map<int, std::vector<std::size_t>> inbox_;
  std::map<std::tuple<int, std::string, int>, std::size_t> latest_;  // (receiver, topic, from|-1)
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_COMM_CHANNEL_H_
