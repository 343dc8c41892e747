#include "sim/rendered_camera.h"

#include "sim/mujoco_render.h"

namespace coalesce::sim {

RenderedCameras::RenderedCameras(const WorldDef& def) : def_(def) {}
RenderedCameras::~RenderedCameras() = default;

MujocoRenderer& RenderedCameras::RendererFor(const DeviceDef& camera) {
  const std::pair<int, int> size{OnboardWidth(camera), OnboardHeight(camera)};
  std::unique_ptr<MujocoRenderer>& renderer = renderers_[size];
  // No multisampling: edge pixels blended with the background would be
  // neither class and only blur the blob's extent.
  if (!renderer) renderer = std::make_unique<MujocoRenderer>(def_, size.first, size.second, 0);
  return *renderer;
}

CameraReading RenderedCameras::Read(int robot, const DeviceDef& camera,
                                    const std::vector<BodyState>& bodies) {
  MujocoRenderer& renderer = RendererFor(camera);
  last_image_ = renderer.RenderOnboard(bodies, robot, camera);
  return BlobsFromImage(last_image_, renderer, bodies, camera);
}

Image RenderedCameras::Render(int robot, const DeviceDef& camera,
                              const std::vector<BodyState>& bodies) {
  return RendererFor(camera).RenderOnboard(bodies, robot, camera);
}

}  // namespace coalesce::sim
