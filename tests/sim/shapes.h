// Shape and device builders shared by the sim tests (test-only header).
#ifndef COALESCE_TESTS_SIM_SHAPES_H_
#define COALESCE_TESTS_SIM_SHAPES_H_

#include <map>
#include <string>
#include <utility>

#include "sim/geometry.h"
#include "sim/world_def.h"

namespace coalesce::sim::test {

// A circle of radius `r` [m] centred on the body origin.
inline Shape Circle(double r) {
  Shape s;
  s.kind = ShapeKind::kCircle;
  s.radius = r;
  return s;
}

// A box of half extents `hx`, `hy` [m] centred on the body origin.
inline Shape Box(double hx, double hy) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {hx, hy};
  return s;
}

// A device of `kind` with `attrs`, named `name` ("" lets the robot name it
// after its kind), at `mount` in the robot body frame [m, rad].
inline DeviceDef Dev(const std::string& kind, std::map<std::string, double> attrs = {},
                     const std::string& name = "", Pose2 mount = {}) {
  DeviceDef d;
  d.kind = kind;
  d.name = name;
  d.attributes = std::move(attrs);
  allocation::ResolveDeviceDefaults(kind, d.attributes);  // as the loader does
  d.mount = mount;
  return d;
}

}  // namespace coalesce::sim::test

#endif  // COALESCE_TESTS_SIM_SHAPES_H_
