#include "sim/mujoco_render.h"

#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/mujoco_world.h"
#include "sim/render.h"

namespace coalesce::sim {
namespace {

using Eigen::Vector3d;

constexpr double kDeg = M_PI / 180.0;

Vector3d V(const Point3& p) { return {p.x, p.y, p.z}; }
Point3 P(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A camera looking along `forward` with the world's z as the picture's up.
CameraFrame FrameLookingAlong(const Vector3d& position, const Vector3d& forward) {
  const Vector3d f = forward.normalized();
  Vector3d right = f.cross(Vector3d::UnitZ());
  // Straight down: north is up in the picture.
  right = right.norm() < 1e-9 ? Vector3d::UnitX() : right.normalized();
  return {P(position), P(f), P(right.cross(f))};
}

// Where body `b`'s origin was when the model was written: MuJoCo's planar
// joints displace bodies from there.
Pose2 StartPose(const WorldDef& def, const BodyState& b) {
  if (b.kind == BodyKind::kObject) return def.objects[b.index].pose;
  if (b.kind == BodyKind::kRobot) return def.robots[b.index].pose;
  return b.pose;
}

void Set(float* dst, float r, float g, float b) { dst[0] = r, dst[1] = g, dst[2] = b; }

// A failed robot's fill, under its marking (the 2-D renderer's).
constexpr Color kFailedFill{200, 200, 200};

void SetRgba(mjvGeom& g, Color c, float alpha = 1) {
  g.rgba[0] = c.r / 255.0f, g.rgba[1] = c.g / 255.0f, g.rgba[2] = c.b / 255.0f, g.rgba[3] = alpha;
}

}  // namespace

// ---------------------------------------------------------------- cameras

namespace {

// The nearest distance from which the arena's corners, walls included, lie
// inside the image with 4 % of its size to spare: bisection, since a
// corner's place in the image moves monotonically as the camera backs off.
double FitDistance(const ArenaDef& arena, const PerspectiveCamera& c, const Vector3d& look,
                   const Vector3d& forward, double aspect) {
  const double wall = arena.walls ? arena.wall_thickness : 0;
  const double top = arena.walls ? 2 * MujocoWorld::kHalfHeight : 0;
  const int height = 1000, width = static_cast<int>(std::lround(1000 * aspect));
  const auto fits = [&](double d) {
    const CameraFrame frame = FrameLookingAlong(look - d * forward, forward);
    for (double x : {-wall, arena.width + wall}) {
      for (double y : {-wall, arena.height + wall}) {
        for (double z : {0.0, top}) {
          const Point3 p = ProjectToImage(frame, c.fovy, width, height, {x, y, z});
          if (p.z <= 0 || p.x < 0.04 * width || p.x > 0.96 * width || p.y < 0.04 * height ||
              p.y > 0.96 * height) {
            return false;
          }
        }
      }
    }
    return true;
  };
  double lo = 0.1, hi = 10 * (arena.width + arena.height) + 10;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

CameraFrame PerspectiveFrame(const ArenaDef& arena, const PerspectiveCamera& c, double aspect) {
  const Vector3d look = c.look_at_given ? V(c.look_at) : Vector3d(arena.width / 2, arena.height / 2, 0);
  if (c.has_position) return FrameLookingAlong(V(c.position), look - V(c.position));
  const double el = std::clamp(c.elevation, -89.0, 89.0) * kDeg, az = c.azimuth * kDeg;
  const Vector3d forward(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const double distance = c.distance > 0 ? c.distance : FitDistance(arena, c, look, forward, aspect);
  return FrameLookingAlong(look - distance * forward, forward);
}

CameraFrame OnboardFrame(const Pose2& robot_pose, const DeviceDef& camera) {
  const Eigen::Isometry3d body = Eigen::Translation3d(robot_pose.x, robot_pose.y, 0) *
                                 Eigen::AngleAxisd(robot_pose.theta, Vector3d::UnitZ());
  const Eigen::Isometry3d mount =
      Eigen::Translation3d(camera.mount.x, camera.mount.y, MujocoRenderer::kMountHeight) *
      Eigen::AngleAxisd(camera.mount.theta, Vector3d::UnitZ());
  const Eigen::Isometry3d world = body * mount;
  return {P(world.translation()), P(world.linear() * Vector3d::UnitX()),
          P(world.linear() * Vector3d::UnitZ())};
}

Point3 ProjectToImage(const CameraFrame& frame, double fovy_deg, int width, int height, Point3 p) {
  const Vector3d f = V(frame.forward), up = V(frame.up), right = f.cross(up);
  const Vector3d d = V(p) - V(frame.position);
  const double depth = d.dot(f);
  const double focal = (height / 2.0) / std::tan(fovy_deg * kDeg / 2);  // px
  return {width / 2.0 + focal * d.dot(right) / depth, height / 2.0 - focal * d.dot(up) / depth, depth};
}

int OnboardWidth(const DeviceDef& camera) {
  return std::clamp(static_cast<int>(std::lround(camera.Attr("resolution_x"))), 16, 4096);
}
int OnboardHeight(const DeviceDef& camera) { return std::max(12, OnboardWidth(camera) * 3 / 4); }

double OnboardFovy(const DeviceDef& camera) {
  const double half_x = std::min(camera.Attr("fov"), 170.0) * kDeg / 2;
  const double aspect = static_cast<double>(OnboardWidth(camera)) / OnboardHeight(camera);
  return 2 * std::atan(std::tan(half_x) / aspect) / kDeg;
}

// ---------------------------------------------------------------- renderer

struct MujocoRenderer::Gl {
  OSMesaContext osmesa = nullptr;
  std::vector<std::uint8_t> window;  // OSMesa's own buffer (MuJoCo draws offscreen)
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjvPerturb perturb;
  mjrContext context;
  bool scene_made = false;
  bool context_made = false;

  void MakeCurrent(int w, int h) {
    if (!OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, w, h)) {
      throw std::runtime_error("mujoco renderer: OSMesaMakeCurrent failed");
    }
  }
  ~Gl() {
    if (osmesa != nullptr) OSMesaMakeCurrent(osmesa, window.data(), GL_UNSIGNED_BYTE, 1, 1);
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
    if (osmesa != nullptr) {
      if (OSMesaGetCurrentContext() == osmesa) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
      OSMesaDestroyContext(osmesa);
    }
  }
};

MujocoRenderer::MujocoRenderer(const WorldDef& def, int width, int height, int samples, int shadow_size)
    : def_(def), width_(width), height_(height), shadows_(shadow_size > 0), gl_(std::make_unique<Gl>()) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096) {
    throw std::runtime_error("mujoco renderer: image size must be within 1..4096, got " +
                             std::to_string(width) + "x" + std::to_string(height));
  }
  InstallMujocoHandlers();
  const MujocoLayout layout = MakeMujocoLayout(def_);
  // MakeMujocoLayout's body order: walls, obstacles, objects, robots.
  model_bodies_.push_back({BodyKind::kWall, -1});
  for (int i = 0; i < (def_.arena.walls ? 4 : 0); ++i) model_bodies_.push_back({BodyKind::kWall, i});
  for (size_t i = 0; i < def_.obstacles.size(); ++i) model_bodies_.push_back({BodyKind::kObstacle, int(i)});
  for (size_t i = 0; i < def_.objects.size(); ++i) model_bodies_.push_back({BodyKind::kObject, int(i)});
  for (size_t i = 0; i < def_.robots.size(); ++i) model_bodies_.push_back({BodyKind::kRobot, int(i)});
  object_dof_ = layout.object_dof;
  robot_dof_ = layout.robot_dof;
  Gl& g = *gl_;
  g.model = LoadMujocoXml(layout.xml);
  g.data = mj_makeData(g.model);
  g.model->vis.global.offwidth = width;
  g.model->vis.global.offheight = height;
  g.model->vis.quality.offsamples = std::clamp(samples, 0, 16);
  g.model->vis.quality.shadowsize = std::clamp(shadow_size, 64, 8192);
  // The context must be current before mjr_makeContext: MuJoCo then finds
  // OSMesa's GL without any MUJOCO_GL / PYOPENGL variable.
  g.osmesa = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (g.osmesa == nullptr) throw std::runtime_error("mujoco renderer: OSMesaCreateContextExt failed");
  g.window.assign(static_cast<std::size_t>(width) * height * 4, 0);
  g.MakeCurrent(width, height);
  // Room for the decor: a heading bar and a failure marking per robot, and
  // the overlay's task areas (up to ~100 bars each).
  const int max_geoms = g.model->ngeom + 8 * static_cast<int>(def_.robots.size()) + 4096;
  mjv_defaultScene(&g.scene);
  mjv_makeScene(g.model, &g.scene, max_geoms);
  g.scene_made = true;
  mjv_defaultOption(&g.option);
  mjv_defaultCamera(&g.camera);
  mjv_defaultPerturb(&g.perturb);
  mjr_defaultContext(&g.context);
  mjr_makeContext(g.model, &g.context, mjFONTSCALE_100);
  g.context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &g.context);
  if (g.context.currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("mujoco renderer: no offscreen framebuffer");
  }
  if (g.model->nbody != static_cast<int>(model_bodies_.size())) {
    throw std::logic_error("mujoco renderer: the model's bodies do not follow the definition");
  }
}

void MujocoRenderer::IndexFrame(const std::vector<BodyState>& bodies) {
  frame_index_.assign(static_cast<int>(BodyKind::kRobot) + 1, {});
  for (size_t i = 0; i < bodies.size(); ++i) {
    std::vector<int>& of_kind = frame_index_[static_cast<int>(bodies[i].kind)];
    const int index = bodies[i].index;
    if (index < 0) continue;
    if (static_cast<int>(of_kind.size()) <= index) of_kind.resize(index + 1, -1);
    of_kind[index] = static_cast<int>(i);
  }
}

int MujocoRenderer::FrameBody(int mj_body) const {
  if (mj_body <= 0 || mj_body >= static_cast<int>(model_bodies_.size())) return -1;
  const auto [kind, index] = model_bodies_[mj_body];
  const std::vector<int>& of_kind = frame_index_[static_cast<int>(kind)];
  return index < static_cast<int>(of_kind.size()) ? of_kind[index] : -1;
}

MujocoRenderer::~MujocoRenderer() = default;

double MujocoRenderer::BodyHeight() { return 2 * MujocoWorld::kHalfHeight; }

// Planar bodies: qpos is the displacement from the pose the model was
// written with, then the heading (sim/mujoco_world.h); kinematics only.
void MujocoRenderer::Pose(const std::vector<BodyState>& bodies) {
  IndexFrame(bodies);
  mjData* d = gl_->data;
  for (const BodyState& b : bodies) {
    int dof = -1;
    const auto within = [&b](const std::vector<int>& v) { return b.index < static_cast<int>(v.size()); };
    if (b.kind == BodyKind::kObject && within(object_dof_)) dof = object_dof_[b.index];
    if (b.kind == BodyKind::kRobot && within(robot_dof_)) dof = robot_dof_[b.index];
    if (dof < 0) continue;
    const Pose2 start = StartPose(def_, b);
    d->qpos[dof] = b.pose.x - start.x;
    d->qpos[dof + 1] = b.pose.y - start.y;
    d->qpos[dof + 2] = b.pose.theta;
  }
  mj_kinematics(gl_->model, d);
}

// Scene geoms take the bodies' colours (MuJoCo body i + 1 is Bodies()[i]).
void MujocoRenderer::Colour(const std::vector<BodyState>& bodies,
                            const std::map<int, Color>& robot_colors,
                            const std::vector<int>& failed_robots) {
  mjvScene& s = gl_->scene;
  for (int i = 0; i < s.ngeom; ++i) {
    mjvGeom& g = s.geoms[i];
    if (g.objtype != mjOBJ_GEOM) continue;
    const int body = FrameBody(gl_->model->geom_bodyid[g.objid]);
    if (body < 0) continue;  // not given: MuJoCo's default colour
    const BodyState& b = bodies[body];
    Color c = b.color;
    if (b.kind == BodyKind::kRobot) {
      if (auto it = robot_colors.find(b.index); it != robot_colors.end()) c = it->second;
      // Light grey under the failure marking (AddFailedMarks), as the 2-D
      // renderer fills them: the failure colour is also a coalition's.
      if (std::find(failed_robots.begin(), failed_robots.end(), b.index) != failed_robots.end()) {
        c = kFailedFill;
      }
    }
    SetRgba(g, c);
  }
}

namespace {

// One decor geom (drawn, not simulated) of MuJoCo `type` with `size`
// (MuJoCo's half sizes) at `pos`, turned `yaw` about z; `alpha` < 1 is
// drawn translucent after the opaque geoms. Dropped when the scene is full.
void AddGeom(mjvScene& s, int type, Vector3d size, Vector3d pos, double yaw, Color c, float alpha = 1) {
  if (s.ngeom >= s.maxgeom) return;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  mjtNum mat[9];
  for (int i = 0; i < 9; ++i) mat[i] = r(i / 3, i % 3);  // row-major
  const float rgba[4] = {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, alpha};
  mjvGeom& g = s.geoms[s.ngeom];
  mjv_initGeom(&g, type, size.data(), pos.data(), mat, rgba);
  g.category = mjCAT_DECOR;
  g.objtype = mjOBJ_UNKNOWN;
  g.objid = -1;
  g.segid = s.ngeom++;
}

// A flat bar `width` m wide from a to b at height z (a segment of a line
// drawn on the floor or a roof).
void AddBar(mjvScene& s, Vec2 a, Vec2 b, double z, double width, Color c) {
  const Vec2 d = b - a;
  const double length = std::hypot(d.x, d.y);
  if (length < 1e-9) return;
  AddGeom(s, mjGEOM_BOX, {length / 2, width / 2, 0.002}, {(a.x + b.x) / 2, (a.y + b.y) / 2, z},
          std::atan2(d.y, d.x), c);
}

// A circle of `n` bars on the floor, each `on` (0..1) of its arc: 1 is a
// solid rim, less a dashed circle.
void AddRing(mjvScene& s, Vec2 centre, double r, int n, double on, double width, Color c) {
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = a0 + 2 * M_PI * on / n;
    AddBar(s, {centre.x + r * std::cos(a0), centre.y + r * std::sin(a0)},
           {centre.x + r * std::cos(a1), centre.y + r * std::sin(a1)}, 0.004, width, c);
  }
}

// Each task's area on the floor, as the 2-D renderer draws it from above
// (Renderer::DrawTaskAreas): a goal area a translucent disc in a solid rim,
// a watched circle dashed with the floor left clear.
void AddTaskAreas(mjvScene& s, const std::vector<TaskMark>& tasks) {
  for (const TaskMark& t : tasks) {
    if (!t.has_place || t.radius <= 0 || t.area == TaskArea::kNone) continue;
    const Color c{t.color.r, t.color.g, t.color.b};
    const int n = std::clamp(static_cast<int>(2 * M_PI * t.radius / 0.12), 24, 96);
    if (t.area == TaskArea::kGoal) {
      AddGeom(s, mjGEOM_CYLINDER, {t.radius, 0.001, 0}, {t.place.x, t.place.y, 0.002}, 0, c, 0.2f);
      AddRing(s, t.place, t.radius, n, 1.0, 0.04, c);
    } else {
      AddRing(s, t.place, t.radius, std::max(12, n / 2), 0.55, 0.04, c);
    }
  }
}

// A failed robot: an outline and a cross corner to corner on its roof, in
// the failure colour, as the 2-D renderer marks it from above.
void AddFailedMarks(mjvScene& s, const std::vector<BodyState>& bodies, const std::vector<int>& failed) {
  const double roof = 2 * MujocoWorld::kHalfHeight + 0.002;
  for (const BodyState& b : bodies) {
    if (b.kind != BodyKind::kRobot || std::find(failed.begin(), failed.end(), b.index) == failed.end()) continue;
    const Vec2 half = HalfExtents(b.shape);
    const double width = 0.15 * std::min(half.x, half.y);
    const double hx = 0.8 * half.x, hy = 0.8 * half.y;
    const auto at = [&b](double x, double y) { return ToWorld(b.pose, {x, y}); };
    AddBar(s, at(-hx, -hy), at(hx, hy), roof, width, palette::kFailed);
    AddBar(s, at(-hx, hy), at(hx, -hy), roof, width, palette::kFailed);
    const double ex = half.x - width / 2, ey = half.y - width / 2;
    const Vec2 corners[] = {at(-ex, -ey), at(ex, -ey), at(ex, ey), at(-ex, ey)};
    for (int i = 0; i < 4; ++i) AddBar(s, corners[i], corners[(i + 1) % 4], roof, width, palette::kFailed);
  }
}

// Decor: the floor (a thin slab under the arena) and a dark bar on each
// robot's front, so headings read in the picture.
void AddDecor(mjvScene& s, const WorldDef& def, const std::vector<BodyState>& bodies) {
  const auto add = [&s](int type, Vector3d size, Vector3d pos, double yaw, Color c) {
    AddGeom(s, type, size, pos, yaw, c);
  };
  const ArenaDef& a = def.arena;
  const double wall = a.walls ? a.wall_thickness : 0;
  add(mjGEOM_BOX, {a.width / 2 + wall, a.height / 2 + wall, 0.005}, {a.width / 2, a.height / 2, -0.005},
      0, RenderOptions{}.floor);
  // Around it, far out, the ground in the 2-D renderer's background colour.
  const double far = 50 * (a.width + a.height);
  add(mjGEOM_BOX, {far, far, 0.005}, {a.width / 2, a.height / 2, -0.02}, 0, RenderOptions{}.background);
  for (const BodyState& b : bodies) {
    if (b.kind != BodyKind::kRobot) continue;
    const double reach = b.shape.kind == ShapeKind::kCircle ? b.shape.radius : b.shape.half_extents.x;
    const Vector3d front(b.pose.x + 0.7 * reach * std::cos(b.pose.theta),
                         b.pose.y + 0.7 * reach * std::sin(b.pose.theta), 2 * MujocoWorld::kHalfHeight);
    add(mjGEOM_BOX, {0.2 * reach, 0.5 * reach, 0.01}, front, b.pose.theta, {40, 40, 40});
  }
}

}  // namespace

void MujocoRenderer::Draw(const CameraFrame& frame, double fovy, double znear, double zfar, bool lit,
                          int hidden_body) {
  mjvScene& s = gl_->scene;
  // The scene's own camera is replaced below; the free camera only feeds
  // mjv_updateScene's bookkeeping.
  for (int eye = 0; eye < 2; ++eye) {
    mjvGLCamera& c = s.camera[eye];
    c.pos[0] = frame.position.x, c.pos[1] = frame.position.y, c.pos[2] = frame.position.z;
    c.forward[0] = frame.forward.x, c.forward[1] = frame.forward.y, c.forward[2] = frame.forward.z;
    c.up[0] = frame.up.x, c.up[1] = frame.up.y, c.up[2] = frame.up.z;
    c.frustum_center = 0;
    c.frustum_near = static_cast<float>(znear);
    c.frustum_far = static_cast<float>(zfar);
    c.frustum_top = static_cast<float>(znear * std::tan(fovy * kDeg / 2));
    c.frustum_bottom = -c.frustum_top;
  }
  s.enabletransform = 0;
  if (hidden_body >= 0) {  // the observer's own body: out of the scene
    int kept = 0;
    for (int i = 0; i < s.ngeom; ++i) {
      const mjvGeom& g = s.geoms[i];
      if (g.objtype == mjOBJ_GEOM && FrameBody(gl_->model->geom_bodyid[g.objid]) == hidden_body) continue;
      s.geoms[kept] = g;
      s.geoms[kept].segid = kept;
      ++kept;
    }
    s.ngeom = kept;
  }
  for (int i = 0; i < s.ngeom; ++i) {
    s.geoms[i].specular = lit ? 0.2f : 0.0f;
    s.geoms[i].shininess = 0.3f;
    s.geoms[i].reflectance = 0;
  }
  s.flags[mjRND_SHADOW] = lit && shadows_;
  s.flags[mjRND_SKYBOX] = 0;
  s.flags[mjRND_REFLECTION] = 0;
  // Lights: the headlight (from the camera) and, lit, a sun from the south
  // west high above, the one that casts shadows.
  s.nlight = 0;
  mjvLight& head = s.lights[s.nlight++];
  head = mjvLight{};
  Set(head.pos, frame.position.x, frame.position.y, frame.position.z);
  Set(head.dir, frame.forward.x, frame.forward.y, frame.forward.z);
  Set(head.attenuation, 1, 0, 0);
  head.cutoff = 180;
  head.headlight = 1;
  head.directional = 1;
  Set(head.ambient, lit ? 0.35f : 0.45f, lit ? 0.35f : 0.45f, lit ? 0.35f : 0.45f);
  Set(head.diffuse, lit ? 0.25f : 0.55f, lit ? 0.25f : 0.55f, lit ? 0.25f : 0.55f);
  if (lit) {
    mjvLight& sun = s.lights[s.nlight++];
    sun = mjvLight{};
    // 20 deg from the vertical: steeper, shadows get short; shallower, a
    // 1024 map shows acne (self-shadowing dots) on the floor.
    const Vector3d dir = Vector3d(0.2, 0.3, -1).normalized();
    const Vector3d centre(def_.arena.width / 2, def_.arena.height / 2, 0);
    const Vector3d pos = centre - 20 * dir;
    Set(sun.pos, pos.x(), pos.y(), pos.z());
    Set(sun.dir, dir.x(), dir.y(), dir.z());
    Set(sun.attenuation, 1, 0, 0);
    sun.cutoff = 180;
    sun.directional = 1;
    sun.castshadow = shadows_;
    Set(sun.diffuse, 0.5f, 0.5f, 0.5f);
    Set(sun.specular, 0.2f, 0.2f, 0.2f);
  }
  gl_->MakeCurrent(width_, height_);
  mjr_setBuffer(mjFB_OFFSCREEN, &gl_->context);
  mjr_render({0, 0, width_, height_}, &s, &gl_->context);
}

Image MujocoRenderer::RenderPerspective(const std::vector<BodyState>& bodies,
                                        const PerspectiveCamera& camera, const RenderOverlay& overlay) {
  Pose(bodies);
  Gl& g = *gl_;
  mjv_updateScene(g.model, g.data, &g.option, &g.perturb, &g.camera, mjCAT_ALL, &g.scene);
  Colour(bodies, overlay.robot_colors, overlay.failed_robots);
  AddDecor(g.scene, def_, bodies);
  AddTaskAreas(g.scene, overlay.tasks);
  AddFailedMarks(g.scene, bodies, overlay.failed_robots);
  const CameraFrame frame = PerspectiveFrame(def_.arena, camera, static_cast<double>(width_) / height_);
  // Far enough for the ground around the arena (AddDecor) up to near the
  // horizon; 24 depth bits keep centimetres apart at tens of metres.
  const double zfar = 200 * (def_.arena.width + def_.arena.height);
  Draw(frame, camera.fovy, 0.05, zfar, true, -1);
  return ReadBack(false, 0, 0);
}

Image MujocoRenderer::RenderOnboard(const std::vector<BodyState>& bodies, int robot,
                                    const DeviceDef& camera) {
  Pose(bodies);
  Gl& g = *gl_;
  mjv_updateScene(g.model, g.data, &g.option, &g.perturb, &g.camera, mjCAT_ALL, &g.scene);
  Colour(bodies, {}, {});
  AddDecor(g.scene, def_, bodies);
  int body = -1;
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].kind == BodyKind::kRobot && bodies[i].index == robot) body = static_cast<int>(i);
  }
  if (body < 0) throw std::out_of_range("mujoco renderer: no robot " + std::to_string(robot));
  const CameraFrame frame = OnboardFrame(bodies[body].pose, camera);
  const double znear = 0.01, zfar = std::max(camera.Attr("range"), 0.05);
  const double fovy = OnboardFovy(camera);
  // First the segmentation pass (each scene geom in the colour of its
  // index + 1), then the picture.
  g.scene.flags[mjRND_SEGMENT] = 1;
  g.scene.flags[mjRND_IDCOLOR] = 1;
  Draw(frame, fovy, znear, zfar, false, body);
  const Image ids = ReadBack(false, 0, 0);
  body_ids_.assign(static_cast<std::size_t>(width_) * height_, -1);
  for (std::size_t i = 0; i < body_ids_.size(); ++i) {
    const int seg = ids.rgb[3 * i] | (ids.rgb[3 * i + 1] << 8) | (ids.rgb[3 * i + 2] << 16);
    if (seg <= 0 || seg > g.scene.ngeom) continue;
    const mjvGeom& geom = g.scene.geoms[seg - 1];
    if (geom.objtype == mjOBJ_GEOM) body_ids_[i] = FrameBody(g.model->geom_bodyid[geom.objid]);
  }
  g.scene.flags[mjRND_SEGMENT] = 0;
  g.scene.flags[mjRND_IDCOLOR] = 0;
  Draw(frame, fovy, znear, zfar, false, -1);  // the observer is already out of the scene
  Image image = ReadBack(true, znear, zfar);
  // Beyond the range: the background colour, not MuJoCo's black.
  const Color sky = RenderOptions{}.background;
  for (std::size_t i = 0; i < depth_.size(); ++i) {
    if (body_ids_[i] >= 0 || depth_[i] < 0.999 * zfar) continue;
    image.rgb[3 * i] = sky.r, image.rgb[3 * i + 1] = sky.g, image.rgb[3 * i + 2] = sky.b;
  }
  return image;
}

// mjr_readPixels' rows are bottom-up; images are top row first. Depth
// comes as the window z in [0, 1]; it is turned back into the distance
// along the view axis.
Image MujocoRenderer::ReadBack(bool keep_depth, double znear, double zfar) {
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width_) * height_ * 3);
  std::vector<float> depth(keep_depth ? static_cast<std::size_t>(width_) * height_ : 0);
  mjr_readPixels(rgb.data(), keep_depth ? depth.data() : nullptr, {0, 0, width_, height_},
                 &gl_->context);
  Image image(width_, height_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(rgb.data() + (height_ - 1 - y) * row, row, image.rgb.data() + y * row);
  }
  if (keep_depth) {
    depth_.resize(depth.size());
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        const double ndc = 2.0 * depth[static_cast<std::size_t>(height_ - 1 - y) * width_ + x] - 1;
        depth_[static_cast<std::size_t>(y) * width_ + x] =
            static_cast<float>(2 * znear * zfar / (zfar + znear - ndc * (zfar - znear)));
      }
    }
  }
  return image;
}

// ---------------------------------------------------------------- blobs

namespace {

struct ColourClass {
  double cr = 0, cg = 0;  // chromaticity r / sum, g / sum
  Color color;
  std::string name;
};

void Chroma(Color c, double* cr, double* cg, double* brightness) {
  const double sum = c.r + c.g + c.b;
  *brightness = sum / (3 * 255.0);
  *cr = sum > 0 ? c.r / sum : 1 / 3.0;
  *cg = sum > 0 ? c.g / sum : 1 / 3.0;
}

// The colour classes: each distinct colour of an object or robot, unless it
// cannot be told from a background body's (walls, obstacles, the floor).
std::vector<ColourClass> ColourClasses(const WorldDef& def, const std::vector<BodyState>& bodies,
                                       double max_distance) {
  std::vector<ColourClass> background, classes;
  const auto of = [](Color c) {
    ColourClass k;
    double brightness;
    Chroma(c, &k.cr, &k.cg, &brightness);
    k.color = c;
    return k;
  };
  const auto near = [max_distance](const ColourClass& a, const ColourClass& b) {
    return std::hypot(a.cr - b.cr, a.cg - b.cg) <= max_distance;
  };
  background.push_back(of(RenderOptions{}.floor));
  for (const BodyState& b : bodies) {
    if (b.kind == BodyKind::kWall || b.kind == BodyKind::kObstacle) background.push_back(of(b.color));
  }
  for (const BodyState& b : bodies) {
    if (b.kind != BodyKind::kObject && b.kind != BodyKind::kRobot) continue;
    ColourClass k = of(b.color);
    if (b.kind == BodyKind::kObject) k.name = def.objects[b.index].color_name;
    const auto same = [&](const ColourClass& o) { return near(o, k); };
    if (std::any_of(background.begin(), background.end(), same)) continue;
    if (std::any_of(classes.begin(), classes.end(), same)) continue;
    classes.push_back(k);
  }
  return classes;
}

// Per pixel the index of its colour class, -1 none.
std::vector<int> Classify(const Image& image, const std::vector<ColourClass>& classes,
                          const BlobOptions& o) {
  std::vector<int> label(static_cast<std::size_t>(image.width) * image.height, -1);
  for (std::size_t i = 0; i < label.size(); ++i) {
    double cr, cg, brightness;
    Chroma({image.rgb[3 * i], image.rgb[3 * i + 1], image.rgb[3 * i + 2]}, &cr, &cg, &brightness);
    if (brightness < o.min_brightness) continue;
    double best = o.max_chroma_distance;
    for (size_t k = 0; k < classes.size(); ++k) {
      const double d = std::hypot(cr - classes[k].cr, cg - classes[k].cg);
      if (d <= best) best = d, label[i] = static_cast<int>(k);
    }
  }
  return label;
}

// One 4-connected component of equal labels, flood-filled from `seed`.
struct Component {
  int label = -1;
  int min_x = 0, max_x = 0, pixels = 0;
  std::vector<int> members;
};
Component Flood(const std::vector<int>& label, int w, int h, int seed, std::vector<char>& seen) {
  Component c;
  c.label = label[seed];
  c.min_x = c.max_x = seed % w;
  std::vector<int> stack{seed};
  seen[seed] = 1;
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    c.members.push_back(i);
    const int x = i % w, y = i / w;
    c.min_x = std::min(c.min_x, x), c.max_x = std::max(c.max_x, x);
    const int next[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& n : next) {
      if (n[0] < 0 || n[0] >= w || n[1] < 0 || n[1] >= h) continue;
      const int j = n[1] * w + n[0];
      if (!seen[j] && label[j] == c.label) seen[j] = 1, stack.push_back(j);
    }
  }
  c.pixels = static_cast<int>(c.members.size());
  return c;
}

}  // namespace

CameraReading BlobsFromImage(const Image& image, const MujocoRenderer& renderer,
                             const std::vector<BodyState>& bodies, const DeviceDef& camera,
                             const BlobOptions& options) {
  const int w = image.width, h = image.height;
  const std::vector<ColourClass> classes =
      ColourClasses(renderer.def(), bodies, options.max_chroma_distance);
  const std::vector<int> label = Classify(image, classes, options);
  const double fov = std::min(camera.Attr("fov"), 170.0) * kDeg;
  const double focal = (w / 2.0) / std::tan(fov / 2);  // px
  // The bearing of image column edge x (0: the left border): left is positive.
  const auto angle = [&](double x) { return std::atan((w / 2.0 - x) / focal); };
  CameraReading reading;
  std::vector<char> seen(label.size(), 0);
  for (int i = 0; i < w * h; ++i) {
    if (seen[i] || label[i] < 0) continue;
    const Component c = Flood(label, w, h, i, seen);
    if (c.pixels < options.min_pixels) continue;
    std::map<int, int> votes;
    std::vector<double> ranges;
    for (int p : c.members) {
      ++votes[renderer.body_ids()[p]];
      // Along the pixel's ray projected on the floor plane, as the
      // geometric camera measures distances.
      const double dx = (p % w + 0.5 - w / 2.0) / focal;
      ranges.push_back(renderer.depth()[p] * std::sqrt(1 + dx * dx));
    }
    std::nth_element(ranges.begin(), ranges.begin() + ranges.size() / 2, ranges.end());
    CameraBlob blob;
    blob.body = std::max_element(votes.begin(), votes.end(), [](auto& a, auto& b) {
                  return a.second < b.second;
                })->first;
    const ColourClass& k = classes[c.label];
    blob.color = k.color;
    blob.color_name = k.name;
    if (blob.body >= 0) blob.fiducial_id = bodies[blob.body].fiducial_id;
    const double left = angle(c.min_x), right = angle(c.max_x + 1);
    blob.bearing = (left + right) / 2;
    blob.angular_width = left - right;
    blob.width_px = c.max_x + 1 - c.min_x;
    blob.distance = ranges[ranges.size() / 2];
    reading.blobs.push_back(blob);
  }
  std::sort(reading.blobs.begin(), reading.blobs.end(), [](const CameraBlob& a, const CameraBlob& b) {
    return a.body != b.body ? a.body < b.body : a.bearing < b.bearing;
  });
  return reading;
}

}  // namespace coalesce::sim
