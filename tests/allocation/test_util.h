// Small builders for hand-made allocation problems in tests.
#ifndef COALESCE_TESTS_ALLOCATION_TEST_UTIL_H_
#define COALESCE_TESTS_ALLOCATION_TEST_UTIL_H_

#include <string>
#include <vector>

#include "allocation/model.h"

namespace coalesce::allocation::testing {

inline Device Dev(const std::string& kind, std::map<std::string, double> attrs = {}) {
  Device d;
  d.kind = kind;
  d.name = kind;
  d.attributes = std::move(attrs);
  return d;
}

// The device space of the pusher-watcher examples.
inline ResourceSpace PusherSpace() {
  ResourceSpace s;
  s.kinds = {{"camera", 3, {{"fov", 180, Combine::kMax}, {"range", 6, Combine::kMax}}},
             {"bumper", 2, {{"push", 20, Combine::kSum}}},
             {"laser", 3, {{"range", 8, Combine::kMax}}},
             {"arm", 1, {{"lift", 8, Combine::kSum}}},
             {"gps", 4, {{"accuracy", 3, Combine::kMin}}}};
  FinishResourceSpace(s);
  return s;
}

inline Robot DeviceRobot(const ResourceSpace& space, const std::string& id,
                         std::vector<Device> devices) {
  Robot r;
  r.id = id;
  r.devices = std::move(devices);
  DeriveRobotResources(space, r);
  return r;
}

}  // namespace coalesce::allocation::testing

#endif  // COALESCE_TESTS_ALLOCATION_TEST_UTIL_H_
