// The sensor system's hook for camera devices with `model: rendered`
// (worlds/README.md, Rendering): their readings come from the pixels of the
// onboard image (sim/rendered_camera.h) instead of the geometric model in
// sensors.cc. Kept in its own file so that sensors.cc knows nothing of the
// renderer: a SensorSystem without a rendered camera never builds one, so no
// OSMesa or MuJoCo GL context is ever made for it.
#include <algorithm>
#include <memory>

#include "sim/rendered_camera.h"
#include "sim/sensors.h"

namespace coalesce::sim {

void SensorSystem::RenderedCamerasDeleter::operator()(RenderedCameras* cameras) const {
  delete cameras;
}

void SensorSystem::SetUpRenderedCameras(const WorldDef& def) {
  for (const RobotState& rs : robots_) {
    for (const DeviceState& dev : rs.devices) {
      if (!dev.rendered) continue;
      rendered_.reset(new RenderedCameras(def));
      return;
    }
  }
}

// Renders at the device's rate (Update calls it when the device is due),
// then adds the noise the geometric model adds, from the device's stream, in
// the same order (per blob: bearing, then distance).
void SensorSystem::RunRenderedCamera(int robot, DeviceState& dev, DeviceReading& out,
                                     const std::vector<BodyState>& bodies) {
  out.camera = rendered_->Read(robot, dev.def, bodies);
  for (CameraBlob& blob : out.camera.blobs) {
    blob.bearing = WrapAngle(dev.rng.Normal(blob.bearing, dev.noise_bearing));
    blob.distance = std::max(0.0, dev.rng.Normal(blob.distance, dev.noise_range));
  }
}

}  // namespace coalesce::sim
