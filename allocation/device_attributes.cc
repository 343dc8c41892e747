#include "allocation/device_attributes.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace coalesce::allocation {
namespace {

// Bounds shared with sim/validate.cc's reasons: Box2D keeps millimetre
// precision up to a kilometre, and a sensor scheduled above 1 kHz would be
// read more often than any time step allows.
constexpr double kMaxLength = 1000;    // m
constexpr double kMaxRate = 1000;      // Hz
constexpr double kMaxAmount = 1e9;     // resource amounts, exponents, pixels

DeviceAttribute Fov(double deg, std::string why = "") {
  return {"fov", "deg", deg, 0, 360, true, false, std::move(why)};
}
DeviceAttribute Range(double m, std::string why = "") {
  return {"range", "m", m, 0, kMaxLength, true, false, std::move(why)};
}
DeviceAttribute Noise(const std::string& name, const std::string& unit, double sd) {
  return {name, unit, sd, 0, kMaxLength, false, false, ""};
}
DeviceAttribute Count(const std::string& name, double n, double max) {
  return {name, "", n, 1, max, false, true, ""};
}
DeviceAttribute Amount(const std::string& name, const std::string& unit) {
  return {name, unit, 0, 0, kMaxAmount, false, false,
          "a resource for allocation only; a device offers none unless stated"};
}
DeviceAttribute Exponent(const std::string& name) {
  return {name, "", 2, 0, kMaxAmount, true, false, ""};
}

// The defaults are what sim/sensors.cc simulates: where a planner or a
// picture assumed another value, the sensor model won, since that is what the
// robot perceives. The `why` of each disputed default says what lost.
std::vector<DeviceKindSpec> BuildTable() {
  return {
      {"bumper", "contact switches on the body's sides; push and force are resources",
       {Amount("push", "N"), Amount("force", "N")}},
      {"camera", "colour blob camera: objects and robots within fov and range",
       {Fov(60),
        Range(6, "the sensor model's; the forage behavior assumed 5"),
        {"resolution_x", "px", 640, 0, kMaxAmount, true, false, ""},
        Noise("noise_range", "m", 0.05), Noise("noise_bearing", "rad", 0.005),
        // Allocation scores a camera's sightings with the fiducial's quality model.
        Exponent("quality_a"), Exponent("quality_b")}},
      {"fiducial", "laser fiducial sensor: ids, range, bearing, heading of fiducials",
       {Fov(180), Range(4), Noise("noise_range", "m", 0.02), Noise("noise_bearing", "rad", 0.01),
        Noise("noise_heading", "rad", 0.02), Exponent("quality_a"), Exponent("quality_b")}},
      {"laser", "laser range finder: beams spread edge to edge over fov",
       {Fov(180, "the sensor model's; the overlay drew 270"), Range(8), Count("beams", 16, 4096),
        Noise("noise_range", "m", 0.01)}},
      {"sonar", "ring of count transducers, each a cone fov wide cast with rays rays",
       {Count("count", 8, 64),
        Fov(30, "one transducer's cone; the overlay read it as the ring (360), now drawn as a ring"),
        Range(5), Count("rays", 3, 64), Noise("noise_range", "m", 0.02)}},
      {"gps", "localization: the body's pose with noise",
       {Noise("noise_xy", "m", 0.05), Noise("noise_theta", "rad", 0.02)}},
      {"odometry", "wheel odometry: integrated speeds with noise",
       {Noise("noise_v", "m/s", 0.05), Noise("noise_w", "rad/s", 0.05)}},
      {"arm", "manipulator; lift is a resource", {Amount("lift", "kg")}},
      {"container", "load carrier; carry is a resource", {Amount("carry", "")}},
      {"comm", "radio: robots talk within range of both",
       {Range(10, "the simulated link's (sensors, comm channel); IQ-ASyMTRe assumed no limit")}},
  };
}

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

const std::vector<DeviceKindSpec>& DeviceTable() {
  static const std::vector<DeviceKindSpec> table = BuildTable();
  return table;
}

const std::vector<DeviceAttribute>& CommonDeviceAttributes() {
  static const std::vector<DeviceAttribute> common = {
      {"rate", "Hz", 10, 0, kMaxRate, true, false, ""}};
  return common;
}

const DeviceKindSpec* FindDeviceKind(const std::string& kind) {
  // The sensor system reads "localization" as gps (sim::ParseDeviceKind).
  const std::string& name = kind == "localization" ? "gps" : kind;
  for (const DeviceKindSpec& k : DeviceTable()) {
    if (k.kind == name) return &k;
  }
  return nullptr;
}

const DeviceAttribute* FindDeviceAttribute(const std::string& kind, const std::string& name) {
  for (const DeviceAttribute& a : CommonDeviceAttributes()) {
    if (a.name == name) return &a;
  }
  const DeviceKindSpec* k = FindDeviceKind(kind);
  if (k == nullptr) return nullptr;
  for (const DeviceAttribute& a : k->attributes) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

bool InRange(const DeviceAttribute& a, double value) {
  if (!std::isfinite(value) || value < a.min || value > a.max) return false;
  if (a.min_open && value == a.min) return false;
  return !a.whole || value == std::floor(value);
}

std::string ExpectedRange(const DeviceAttribute& a) {
  return std::string(a.whole ? "a whole number in " : "a number in ") + (a.min_open ? "(" : "[") +
         Num(a.min) + ", " + Num(a.max) + "]";
}

std::optional<AttributeIssue> CheckDeviceAttribute(const std::string& kind, const std::string& key,
                                                   double value) {
  if (const DeviceAttribute* a = FindDeviceAttribute(kind, key)) {
    if (InRange(*a, value)) return std::nullopt;
    return AttributeIssue{ExpectedRange(*a), "the number " + Num(value)};
  }
  if (FindDeviceKind(kind) == nullptr) return std::nullopt;
  return AttributeIssue{"an attribute of " + kind + " (" + AttributeNames(kind) + ")",
                        "\"" + key + "\""};
}

std::string AttributeNames(const std::string& kind) {
  std::string out;
  for (const DeviceAttribute& a : CommonDeviceAttributes()) out += (out.empty() ? "" : "|") + a.name;
  if (const DeviceKindSpec* k = FindDeviceKind(kind)) {
    for (const DeviceAttribute& a : k->attributes) out += "|" + a.name;
  }
  return out;
}

void ResolveDeviceDefaults(const std::string& kind, std::map<std::string, double>& attributes) {
  for (const DeviceAttribute& a : CommonDeviceAttributes()) attributes.emplace(a.name, a.default_value);
  if (const DeviceKindSpec* k = FindDeviceKind(kind)) {
    for (const DeviceAttribute& a : k->attributes) attributes.emplace(a.name, a.default_value);
  }
}

double RequireAttribute(const std::map<std::string, double>& attributes, const std::string& kind,
                        const std::string& name, const std::string& key) {
  auto it = attributes.find(key);
  if (it != attributes.end()) return it->second;
  throw std::logic_error("device " + (name.empty() ? kind : name) + " (" + kind +
                         ") has no attribute " + key +
                         ": its defaults were not resolved (allocation::ResolveDeviceDefaults)");
}

}  // namespace coalesce::allocation
