// MuJoCo's renderer (mjr_*) through OSMesa: a perspective view of the whole
// arena, for snapshots and video, and the onboard image of a robot's camera,
// with a blob camera reading segmented from its pixels.
//
// Works on either engine: the renderer builds the world's MuJoCo model from
// the WorldDef (MakeMujocoLayout, the same MJCF the MuJoCo backend steps)
// for drawing only, and poses its bodies from World::Bodies(). A Box2D run
// thus gets the same pictures as a MuJoCo run of the same states, and the
// renderer never touches a world's physics data.
//
// GL: one OSMesa RGBA context with a 24-bit depth and an 8-bit stencil
// buffer per MujocoRenderer, made current before mjr_makeContext (no
// environment variable is needed on Mesa 22.3); MuJoCo draws into its
// offscreen framebuffer, which mjr_readPixels reads bottom row first.
// libEGL must never be linked into the same process (it breaks OSMesa).
// MuJoCo's error handler is installed first (InstallMujocoHandlers): an
// mju_error throws MujocoError instead of calling exit.
#ifndef COALESCE_SIM_MUJOCO_RENDER_H_
#define COALESCE_SIM_MUJOCO_RENDER_H_

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "sim/image.h"
#include "sim/render.h"
#include "sim/render_view.h"
#include "sim/sensor_readings.h"
#include "sim/world.h"
#include "sim/world_def.h"

namespace coalesce::sim {

// The camera frame the renderer draws with (world frame).
struct CameraFrame {
  Point3 position;
  Point3 forward;  // unit
  Point3 up;       // unit, orthogonal to forward
};

// The frame of PerspectiveCamera `c` for arena `arena` at aspect ratio
// width / height (resolves the defaults).
CameraFrame PerspectiveFrame(const ArenaDef& arena, const PerspectiveCamera& c, double aspect);

// The frame of camera device `camera` on a robot at `robot_pose`: at its
// mount, kMountHeight above the floor, looking level along the mount's
// heading.
CameraFrame OnboardFrame(const Pose2& robot_pose, const DeviceDef& camera);

// Where `p` lands in a width x height image drawn from `frame` with vertical
// field of view `fovy_deg`: column from the left, row from the top (pixel
// (i, j) covers [i, i+1) x [j, j+1)); z is the depth along forward [m]
// (negative: behind the camera).
Point3 ProjectToImage(const CameraFrame& frame, double fovy_deg, int width, int height, Point3 p);

// The onboard image's size for camera device `camera`: resolution_x wide,
// 3/4 of that high.
int OnboardWidth(const DeviceDef& camera);
int OnboardHeight(const DeviceDef& camera);
// The vertical field of view [deg] of a camera device's image (its fov is
// the horizontal one).
double OnboardFovy(const DeviceDef& camera);

class MujocoRenderer {
 public:
  // Height of an onboard camera above the floor [m]: half the bodies'
  // height, so boxes and robots fill the middle rows.
  static constexpr double kMountHeight = 0.1;
  // The height of every body's top [m] (the prisms of sim/mujoco_world.h).
  static double BodyHeight();

  // Builds `def`'s model for drawing (copied), `width` x `height` pixels,
  // `samples` multisamples per pixel (0: none), a `shadow_size` square
  // shadow map (0: no shadows). Throws MujocoError when
  // MuJoCo rejects the model, std::runtime_error when OSMesa or MuJoCo's GL
  // context cannot be made.
  MujocoRenderer(const WorldDef& def, int width, int height, int samples = 0, int shadow_size = 0);
  ~MujocoRenderer();
  MujocoRenderer(const MujocoRenderer&) = delete;
  MujocoRenderer& operator=(const MujocoRenderer&) = delete;

  // The whole arena from `camera`, bodies posed as `bodies` (World::Bodies(),
  // matched by kind and index; a body not given stays at its start), lit
  // from above, with shadows when the renderer has a shadow map. Of
  // `overlay`, what lies in the scene is drawn as MuJoCo decor geoms, so
  // bodies hide it as they stand: robot_colors replace robots' fills,
  // failed_robots are light grey with a cross and an outline in
  // palette::kFailed on their roofs, and each task's area lies on the floor
  // (a goal: a translucent disc in a solid rim; a watched circle: dashed).
  // Marks, labels and the legend are the 2-D renderer's (Renderer with
  // view kPerspective). Top row first.
  Image RenderPerspective(const std::vector<BodyState>& bodies, const PerspectiveCamera& camera,
                          const RenderOverlay& overlay = {});

  // What camera device `camera` of robot `robot` sees: level, from its
  // mount (OnboardFrame), its fov horizontally, nothing beyond its range;
  // the observing robot itself is not drawn. Flat headlight, no shadows, so
  // a body keeps its hue. The renderer's size should be OnboardWidth x
  // OnboardHeight of the device. Also fills depth() and body_ids().
  Image RenderOnboard(const std::vector<BodyState>& bodies, int robot, const DeviceDef& camera);

  // Of the last RenderOnboard, per pixel, top row first: the distance along
  // the view axis [m] (the range where nothing was hit), and the Bodies()
  // index drawn there (-1: the floor or nothing).
  const std::vector<float>& depth() const { return depth_; }
  const std::vector<int>& body_ids() const { return body_ids_; }

  int width() const { return width_; }
  int height() const { return height_; }
  const WorldDef& def() const { return def_; }

 private:
  struct Gl;  // the OSMesa and MuJoCo contexts, scene and model
  // Index into the frame's `bodies` of MuJoCo body `mj_body` (-1: not given).
  int FrameBody(int mj_body) const;
  void IndexFrame(const std::vector<BodyState>& bodies);
  void Pose(const std::vector<BodyState>& bodies);
  void Colour(const std::vector<BodyState>& bodies, const std::map<int, Color>& robot_colors,
              const std::vector<int>& failed_robots);
  void Draw(const CameraFrame& frame, double fovy, double znear, double zfar, bool lit,
            int hidden_body);
  Image ReadBack(bool keep_depth, double znear, double zfar);

  WorldDef def_;
  int width_ = 0;
  int height_ = 0;
  bool shadows_ = true;
  std::unique_ptr<Gl> gl_;
  // Per MuJoCo body (0: the world), its kind and index within the kind.
  std::vector<std::pair<BodyKind, int>> model_bodies_;
  std::vector<std::vector<int>> frame_index_;  // per kind, per index: position in the frame's bodies
  std::vector<int> object_dof_;
  std::vector<int> robot_dof_;
  std::vector<float> depth_;
  std::vector<int> body_ids_;
};

// Options of the blob camera computed from pixels.
struct BlobOptions {
  // A pixel belongs to a body's colour class when its chromaticity (r, g, b
  // over their sum) is within this of the class's and it is not darker than
  // min_brightness (sum of r, g, b over 3 * 255): shading changes
  // brightness, not chromaticity.
  double max_chroma_distance = 0.04;
  double min_brightness = 0.08;
  int min_pixels = 4;  // smaller blobs are noise
};

// The camera reading of an onboard image (RenderOnboard of `renderer`):
// colour segmentation into the colour classes of `bodies` (objects and
// robots; walls, obstacles and the floor are background), 4-connected
// components per class; each blob's bearing is the angle of the middle of
// its leftmost and rightmost columns, its angular_width their angular
// extent, width_px the columns it spans, distance the median depth of its
// pixels along their rays (to the visible surface, not the centre). The
// ground-truth body is the one drawn at most of its pixels (body_ids()).
// Blobs are sorted by body, then bearing; no noise is added.
CameraReading BlobsFromImage(const Image& image, const MujocoRenderer& renderer,
                             const std::vector<BodyState>& bodies, const DeviceDef& camera,
                             const BlobOptions& options = {});

}  // namespace coalesce::sim

#endif  // COALESCE_SIM_MUJOCO_RENDER_H_
