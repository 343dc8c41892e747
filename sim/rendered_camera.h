// Camera devices with `model: rendered` (worlds/README.md): the reading
// comes from the pixels of the onboard image MuJoCo's renderer draws
// (sim/mujoco_render.h), segmented by colour, instead of from the geometric
// model of sim/sensors.h. SensorSystem owns one when any camera asks for it.
#ifndef COALESCE_SIM_RENDERED_CAMERA_H_
#define COALESCE_SIM_RENDERED_CAMERA_H_

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "sim/image.h"
#include "sim/sensor_readings.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

class MujocoRenderer;

class RenderedCameras {
 public:
  explicit RenderedCameras(const WorldDef& def);
  ~RenderedCameras();
  RenderedCameras(const RenderedCameras&) = delete;
  RenderedCameras& operator=(const RenderedCameras&) = delete;

  // Renders camera `camera` of robot `robot` (index into WorldDef::robots)
  // at `bodies` (World::Bodies()) and returns its blobs, without noise
  // (BlobsFromImage). One renderer per image size, reused.
  CameraReading Read(int robot, const DeviceDef& camera, const std::vector<BodyState>& bodies);
  // The image of the last Read.
  const Image& last_image() const { return last_image_; }
  // The onboard image alone (RenderOnboard, top row first), without
  // segmentation: what the run's output saves (render.onboard). Any camera
  // device, whatever its model; the same renderers as Read.
  Image Render(int robot, const DeviceDef& camera, const std::vector<BodyState>& bodies);

 private:
  WorldDef def_;
  MujocoRenderer& RendererFor(const DeviceDef& camera);

  std::map<std::pair<int, int>, std::unique_ptr<MujocoRenderer>> renderers_;
  Image last_image_;
};

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_RENDERED_CAMERA_H_
