#include "sim/sensor_readings.h"

#include <algorithm>
#include <cmath>

namespace coalesce::sim {

DeviceKind ParseDeviceKind(const std::string& kind) {
  if (kind == "bumper") return DeviceKind::kBumper;
  if (kind == "fiducial") return DeviceKind::kFiducial;
  if (kind == "camera") return DeviceKind::kCamera;
  if (kind == "laser") return DeviceKind::kLaser;
  if (kind == "sonar") return DeviceKind::kSonar;
  if (kind == "gps" || kind == "localization") return DeviceKind::kGps;
  if (kind == "odometry") return DeviceKind::kOdometry;
  if (kind == "arm") return DeviceKind::kArm;
  if (kind == "container") return DeviceKind::kContainer;
  if (kind == "comm") return DeviceKind::kComm;
  return DeviceKind::kOther;
}

const char* DeviceKindName(DeviceKind kind) {
  switch (kind) {
    case DeviceKind::kBumper: return "bumper";
    case DeviceKind::kFiducial: return "fiducial";
    case DeviceKind::kCamera: return "camera";
    case DeviceKind::kLaser: return "laser";
    case DeviceKind::kSonar: return "sonar";
    case DeviceKind::kGps: return "gps";
    case DeviceKind::kOdometry: return "odometry";
    case DeviceKind::kArm: return "arm";
    case DeviceKind::kContainer: return "container";
    case DeviceKind::kComm: return "comm";
    case DeviceKind::kOther: return "other";
  }
  return "other";
}

const char* BumpSideName(BumpSide side) {
  switch (side) {
    case BumpSide::kFront: return "front";
    case BumpSide::kBack: return "back";
    case BumpSide::kLeft: return "left";
    case BumpSide::kRight: return "right";
  }
  return "front";
}

const DeviceReading* RobotReadings::Find(const std::string& name) const {
  for (const DeviceReading& d : devices)
    if (d.name == name) return &d;
  return nullptr;
}

const DeviceReading* RobotReadings::FirstOf(DeviceKind kind) const {
  for (const DeviceReading& d : devices)
    if (d.kind == kind) return &d;
  return nullptr;
}

std::vector<const DeviceReading*> RobotReadings::AllOf(DeviceKind kind) const {
  std::vector<const DeviceReading*> out;
  for (const DeviceReading& d : devices)
    if (d.kind == kind) out.push_back(&d);
  return out;
}

std::vector<MotionBeam> DetectMotion(const RangeScan& previous_scan, const RangeScan& current_scan,
                                     double threshold) {
  std::vector<MotionBeam> out;
  const std::size_t n = std::min(previous_scan.ranges.size(), current_scan.ranges.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double before = previous_scan.ranges[i], now = current_scan.ranges[i];
    if (std::fabs(now - before) > threshold) {
      MotionBeam beam;
      beam.beam = static_cast<int>(i);
      beam.bearing = i < current_scan.bearings.size() ? current_scan.bearings[i] : 0.0;
      beam.previous = before;
      beam.current = now;
      out.push_back(beam);
    }
  }
  return out;
}

double FiducialQuality(double distance, double bearing, double range, double fov, double a,
                       double b) {
  if (!(range > 0) || !(fov > 0)) return 0;
  const double dr = std::clamp(distance / range, 0.0, 1.0);
  const double br = std::clamp(std::fabs(bearing) / (0.5 * fov), 0.0, 1.0);
  const double q = (1.0 - std::pow(dr, a)) * (1.0 - std::pow(br, b));
  return std::clamp(q, 0.0, 1.0);
}

}  // namespace coalesce::sim
