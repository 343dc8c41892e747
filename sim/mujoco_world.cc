#include "sim/mujoco_world.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include "sim/overlap.h"

namespace coalesce::sim {
namespace {

// ---------------------------------------------------------------- handlers

std::mutex warnings_mutex;
std::deque<std::string> warnings;  // guarded by warnings_mutex
constexpr size_t kMaxWarnings = 100;

// MuJoCo is C: the handler throws through its frames, which carry unwind
// tables on this platform (gcc's default on x86-64). MuJoCo's data may hold
// a half-finished step afterwards, which is why a throwing world is dead.
void ThrowMujocoError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }

void RecordMujocoWarning(const char* msg) {
  std::lock_guard<std::mutex> lock(warnings_mutex);
  if (warnings.size() == kMaxWarnings) warnings.pop_front();
  warnings.emplace_back(msg);
}

// ---------------------------------------------------------------- MJCF text

// Numbers round-trip exactly through the text (17 significant digits).
std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The substep: MuJoCo's soft contacts are only stable with a time constant
// of at least two steps (it enforces that), so the substep sets how stiff
// contacts can be; 1/240 s lets a 1 cm contact settle within about 10 ms.
constexpr double kMaxSubstep = 1.0 / 240.0;

// Centroid and yaw inertia per unit mass about the centroid of a shape.
struct PlanarMass {
  Vec2 centroid;
  double inertia_per_kg = 0;
};

PlanarMass MassOf(const Shape& s) {
  if (s.kind == ShapeKind::kCircle) return {{0, 0}, 0.5 * s.radius * s.radius};
  if (s.kind == ShapeKind::kBox) {
    const Vec2 h = s.half_extents;
    return {{0, 0}, (h.x * h.x + h.y * h.y) / 3.0};  // (w^2 + l^2) / 12 with w = 2 hx
  }
  // A polygon as a fan of triangles from the origin: area, first and second
  // moments, then the parallel axis theorem to the centroid.
  double area = 0, cx = 0, cy = 0, j = 0;
  const std::vector<Vec2>& v = s.vertices;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % v.size()];
    const double c = Cross(a, b);
    area += c / 2;
    cx += (a.x + b.x) * c / 6;
    cy += (a.y + b.y) * c / 6;
    j += c * (Dot(a, a) + Dot(a, b) + Dot(b, b)) / 12;
  }
  const Vec2 centroid{cx / area, cy / area};
  return {centroid, j / area - Dot(centroid, centroid)};
}

// Writes the MJCF of a WorldDef: one MuJoCo body per Bodies() entry, in the
// same order (MuJoCo body id = Bodies() index + 1), one geom each.
class MjcfWriter {
 public:
  explicit MjcfWriter(const WorldDef& def) : def_(def) {}
  MujocoLayout Write();

 private:
  std::string Header(double dt) const;
  void Geom(const Shape& shape, int body_index, bool movable);
  void StaticBody(const Shape& shape, const Pose2& pose, int body_index);
  void PlanarBody(const Shape& shape, const Pose2& pose, double mass, double friction,
                  int body_index);

  const WorldDef& def_;
  std::ostringstream bodies_;
  std::ostringstream assets_;
  int dofs_ = 0;
};

std::string MjcfWriter::Header(double dt) const {
  std::ostringstream h;
  // Elliptic cones and the Newton solver: isotropic Coulomb friction between
  // bodies; sparse Jacobians since every body touches a few others only.
  h << "<mujoco model=\"coalesce\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "<option timestep=\"" << Num(dt) << "\" gravity=\"0 0 0\" integrator=\"Euler\""
    << " cone=\"elliptic\" jacobian=\"sparse\" solver=\"Newton\">\n"
    << "<flag multiccd=\"enable\"/></option>\n";
  // Contact and constraint capacity: a small first guess (a contact point
  // is three rows, a body's ground friction three), doubled on demand.
  // MuJoCo 2.2.2 allocates njmax x nv Jacobians and an njmax x njmax matrix
  // densely, so room for every body touching something would cost
  // gigabytes at 1000 robots.
  const int movable = static_cast<int>(def_.objects.size() + def_.robots.size());
  const int contacts = movable / 4 + 32;
  h << "<size nconmax=\"" << contacts << "\" njmax=\""
    << 3 * contacts + 3 * def_.objects.size() + 48 << "\"/>\n";
  // Critically damped contacts as stiff as the substep allows (solref's time
  // constant two steps); ground friction nearly hard, so a held box does
  // not creep.
  h << "<default>\n<geom contype=\"1\" conaffinity=\"1\" condim=\"3\" friction=\""
    << Num(MujocoWorld::kContactFriction) << " 0 0\" solref=\"" << Num(2 * dt)
    << " 1\" solimp=\"0.95 0.99 0.001\" margin=\"" << Num(MujocoWorld::kTouchDistance)
    << "\" gap=\"" << Num(MujocoWorld::kTouchDistance) << "\"/>\n"
    << "<joint solreffriction=\"" << Num(2 * dt) << " 1\" solimpfriction=\"0.99 0.999 0.001\"/>\n"
    << "</default>\n";
  return h.str();
}

// Every prism gets its own height, within 2 % of 2 kHalfHeight, all centred
// at kHalfHeight, so no two caps are coplanar (a degenerate case for convex
// collision). Nothing moves in z, so heights change no contact in the plane.
double PrismHalfHeight(int body_index) {
  const double golden = 0.6180339887498949;
  const double f = body_index * golden - std::floor(body_index * golden);  // distinct in [0, 1)
  return MujocoWorld::kHalfHeight * (0.98 + 0.04 * f);
}

void MjcfWriter::Geom(const Shape& shape, int body_index, bool movable) {
  const double hz = PrismHalfHeight(body_index);
  if (shape.kind == ShapeKind::kCircle) {
    // A sphere, not a cylinder: every body's centre is at the same height
    // and nothing moves in z, so a sphere touches the other bodies exactly
    // where the circle would, through MuJoCo's analytic sphere colliders
    // (cheaper and exact, where cylinders go through the convex collider).
    bodies_ << "<geom type=\"sphere\" size=\"" << Num(shape.radius) << "\"/>";
  } else if (shape.kind == ShapeKind::kBox && !movable) {
    // Static boxes (walls, obstacles) use MuJoCo's box colliders. Movable
    // boxes are meshes (below), colliding through the general convex
    // collider with multi-point contacts (multiccd): MuJoCo 2.2.2's box-box
    // collider reported false penetrations of 15-64 cm between two robots,
    // which spun them at 16-30 rad/s and shot pucks away at up to 45 m/s.
    bodies_ << "<geom type=\"box\" size=\"" << Num(shape.half_extents.x) << " "
            << Num(shape.half_extents.y) << " " << Num(hz) << "\"/>";
  } else {
    // A prism of the outline; MuJoCo takes the convex hull (qhull).
    assets_ << "<mesh name=\"m" << body_index << "\" vertex=\"";
    for (const Vec2& v : WorldVertices(shape, Pose2{})) {
      assets_ << Num(v.x) << " " << Num(v.y) << " " << Num(-hz) << " " << Num(v.x) << " "
              << Num(v.y) << " " << Num(hz) << " ";
    }
    assets_ << "\"/>\n";
    bodies_ << "<geom type=\"mesh\" mesh=\"m" << body_index << "\"/>";
  }
}

void MjcfWriter::StaticBody(const Shape& shape, const Pose2& pose, int body_index) {
  bodies_ << "<body pos=\"" << Num(pose.x) << " " << Num(pose.y) << " "
          << Num(MujocoWorld::kHalfHeight) << "\" euler=\"0 0 " << Num(pose.theta) << "\">";
  Geom(shape, body_index, false);
  bodies_ << "</body>\n";
}

// The heading is not in the body's frame but in the hinge's position (set
// at reset), so the slide axes stay the world's x and y.
void MjcfWriter::PlanarBody(const Shape& shape, const Pose2& pose, double mass, double friction,
                            int body_index) {
  const PlanarMass pm = MassOf(shape);
  const double inertia = mass * pm.inertia_per_kg;
  bodies_ << "<body pos=\"" << Num(pose.x) << " " << Num(pose.y) << " "
          << Num(MujocoWorld::kHalfHeight) << "\">\n"
          << "<inertial pos=\"" << Num(pm.centroid.x) << " " << Num(pm.centroid.y) << " 0\" mass=\""
          << Num(mass) << "\" diaginertia=\"" << Num(inertia) << " " << Num(inertia) << " "
          << Num(inertia) << "\"/>\n";
  const char* axes[] = {"slide\" axis=\"1 0 0", "slide\" axis=\"0 1 0", "hinge\" axis=\"0 0 1"};
  for (const char* axis : axes) {
    bodies_ << "<joint type=\"" << axis << "\" frictionloss=\"" << Num(friction) << "\"/>\n";
  }
  Geom(shape, body_index, true);
  bodies_ << "\n";
  dofs_ += 3;
}

}  // namespace

// Gains: the largest that do not overshoot within a substep, for the
// forward mode (two wheels move m: kv <= m / (2 dt)), the turning mode
// (kv <= 2 I / (b^2 dt), I about the axle) and the lateral one (kv <= m / dt).
MujocoDrive MakeMujocoDrive(const RobotTypeDef& type, double dt, int dof) {
  const PlanarMass pm = MassOf(type.shape);
  const double m = type.mass, b = type.wheel_base;
  const double inertia = m * (pm.inertia_per_kg + Dot(pm.centroid, pm.centroid));
  MujocoDrive d;
  d.dof = dof;
  d.wheel_gain = std::min(m / (2 * dt), 2 * inertia / (b * b * dt));
  d.lateral_gain = m / dt;
  d.max_wheel_force = type.max_force / 2;
  d.wheel_base = b;
  return d;
}

// Two wheel servos at the wheels' contact points, (0, +-b/2), pushing along
// the heading, each limited to half the traction, and the no-slip servo at
// the axle across it, as generalized forces on x, y and yaw. (MuJoCo's own
// velocity actuators with site transmissions would say the same, but 2.2.2
// keeps their moment arms as a dense actuators x dofs matrix, so their cost
// grows with the square of the number of robots: 70 % of a step at 100.)
void ApplyMujocoDrive(const MujocoDrive& d, double left, double right, mjData* data) {
  const double th = data->qpos[d.dof + 2];
  const double c = std::cos(th), s = std::sin(th);
  const double vx = data->qvel[d.dof], vy = data->qvel[d.dof + 1], w = data->qvel[d.dof + 2];
  const double v = c * vx + s * vy, lateral = -s * vx + c * vy;
  const double half = d.wheel_base / 2, fmax = d.max_wheel_force;
  const double fl = std::clamp(d.wheel_gain * (left - (v - w * half)), -fmax, fmax);
  const double fr = std::clamp(d.wheel_gain * (right - (v + w * half)), -fmax, fmax);
  const double f = fl + fr, side = -d.lateral_gain * lateral;
  data->qfrc_applied[d.dof] = c * f - s * side;
  data->qfrc_applied[d.dof + 1] = s * f + c * side;
  data->qfrc_applied[d.dof + 2] = (fr - fl) * half;
}

namespace {

Shape BoxShape(double width, double height) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {width / 2, height / 2};
  return s;
}

// The four walls outside the arena rectangle, as the Box2D backend lays them.
struct WallDef {
  const char* id;
  Pose2 pose;
  Shape shape;
};
std::vector<WallDef> Walls(const ArenaDef& a) {
  if (!a.walls) return {};
  const double t = a.wall_thickness;
  return {{"wall_south", {a.width / 2, -t / 2, 0}, BoxShape(a.width + 2 * t, t)},
          {"wall_east", {a.width + t / 2, a.height / 2, 0}, BoxShape(t, a.height)},
          {"wall_north", {a.width / 2, a.height + t / 2, 0}, BoxShape(a.width + 2 * t, t)},
          {"wall_west", {-t / 2, a.height / 2, 0}, BoxShape(t, a.height)}};
}

MujocoLayout MjcfWriter::Write() {
  MujocoLayout layout;
  layout.substeps =
      std::max(1, static_cast<int>(std::ceil(def_.physics.time_step / kMaxSubstep - 1e-9)));
  const double dt = def_.physics.time_step / layout.substeps;
  int index = 0;
  for (const WallDef& w : Walls(def_.arena)) StaticBody(w.shape, w.pose, index++);
  for (const ObstacleDef& o : def_.obstacles) StaticBody(o.shape, o.pose, index++);
  const double g = def_.physics.gravity;
  for (const ObjectDef& o : def_.objects) {
    layout.object_dof.push_back(dofs_);
    PlanarBody(o.shape, o.pose, o.mass, o.ground_friction * o.mass * g, index++);
    bodies_ << "</body>\n";
  }
  for (size_t i = 0; i < def_.robots.size(); ++i) {
    const RobotTypeDef& type = def_.robot_types.at(def_.robots[i].type);
    layout.robot_dof.push_back(dofs_);
    layout.drives.push_back(MakeMujocoDrive(type, dt, dofs_));
    PlanarBody(type.shape, def_.robots[i].pose, type.mass, 0, index++);
    bodies_ << "</body>\n";
  }
  layout.xml = Header(dt) + "<asset>\n" + assets_.str() + "</asset>\n<worldbody>\n" +
               bodies_.str() + "</worldbody>\n</mujoco>\n";
  return layout;
}

// FNV-1a, 64 bit, over raw bytes (as the Box2D backend hashes).
class Fnv1a {
 public:
  void Add(double v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) {
      hash_ ^= b;
      hash_ *= 1099511628211ull;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

double WrapBodyAngle(double a) { return a > -M_PI && a <= M_PI ? a : WrapAngle(a); }

}  // namespace

// ---------------------------------------------------------------- free functions

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowMujocoError;
    mju_user_warning = RecordMujocoWarning;
  });
}

std::vector<std::string> MujocoWarnings() {
  std::lock_guard<std::mutex> lock(warnings_mutex);
  return {warnings.begin(), warnings.end()};
}

void ClearMujocoWarnings() {
  std::lock_guard<std::mutex> lock(warnings_mutex);
  warnings.clear();
}

MujocoLayout MakeMujocoLayout(const WorldDef& def) { return MjcfWriter(def).Write(); }

mjModel* LoadMujocoXml(const std::string& xml) {
  InstallMujocoHandlers();
  // MuJoCo 2.2.2's XML parser and compiler keep global state.
  static std::mutex load_mutex;
  std::lock_guard<std::mutex> lock(load_mutex);
  auto vfs = std::make_unique<mjVFS>();  // 2 MB of file names: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "coalesce_world.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw MujocoError("MuJoCo: cannot make the in-memory model file");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model == nullptr) throw MujocoError(std::string("MuJoCo rejected the model: ") + error);
  return model;
}

// ---------------------------------------------------------------- MujocoWorld

MujocoWorld::MujocoWorld(const WorldDef& def) : def_(def) {
  const std::vector<DefIssue> issues = ValidateWorldDef(def_);
  if (!issues.empty()) {
    std::string text;
    for (const DefIssue& i : issues) {
      text += (text.empty() ? "" : "\n") + i.path + ": expected " + i.expected + ", got " + i.got;
    }
    throw std::invalid_argument(text);
  }
  layout_ = MakeMujocoLayout(def_);
  model_ = LoadMujocoXml(layout_.xml);
  data_ = mj_makeData(model_);
  Build();
}

MujocoWorld::~MujocoWorld() {
  if (data_ != nullptr) mj_deleteData(data_);
  if (model_ != nullptr) mj_deleteModel(model_);
}

void MujocoWorld::BuildStates() {
  auto push = [&](BodyKind kind, int index, const std::string& id, const Shape& shape,
                  const Pose2& pose, Color color, int fiducial, int dof) {
    BodyState s;
    s.kind = kind;
    s.index = index;
    s.id = id;
    s.shape = shape;
    s.pose = pose;
    s.color = color;
    s.fiducial_id = fiducial;
    bodies_.push_back(s);
    start_.push_back(pose);
    dof_of_body_.push_back(dof);
  };
  int wall = 0;
  for (const WallDef& w : Walls(def_.arena)) {
    push(BodyKind::kWall, wall++, w.id, w.shape, w.pose, Color{70, 70, 70}, -1, -1);
  }
  for (size_t i = 0; i < def_.obstacles.size(); ++i) {
    const ObstacleDef& o = def_.obstacles[i];
    push(BodyKind::kObstacle, static_cast<int>(i), o.id, o.shape, o.pose, o.color, -1, -1);
  }
  first_object_ = static_cast<int>(bodies_.size());
  for (size_t i = 0; i < def_.objects.size(); ++i) {
    const ObjectDef& o = def_.objects[i];
    push(BodyKind::kObject, static_cast<int>(i), o.id, o.shape, o.pose, o.color, o.fiducial_id,
         layout_.object_dof[i]);
  }
  first_robot_ = static_cast<int>(bodies_.size());
  for (size_t i = 0; i < def_.robots.size(); ++i) {
    const RobotDef& r = def_.robots[i];
    const RobotTypeDef& type = def_.robot_types.at(r.type);
    const int fiducial = r.fiducial_id >= 0 ? r.fiducial_id : static_cast<int>(i) + 1;
    push(BodyKind::kRobot, static_cast<int>(i), r.id, type.shape, r.pose, type.color, fiducial,
         layout_.robot_dof[i]);
  }
}

void MujocoWorld::Build() {
  BuildStates();
  body_of_geom_.assign(static_cast<size_t>(model_->ngeom), -1);
  for (int g = 0; g < model_->ngeom; ++g)
    body_of_geom_[static_cast<size_t>(g)] = model_->geom_bodyid[g] - 1;
  const double g = def_.physics.gravity;
  for (size_t i = 0; i < def_.objects.size(); ++i) {
    const ObjectDef& o = def_.objects[i];
    const double force = o.ground_friction * o.mass * g;
    const Vec2 c = MassOf(o.shape).centroid;
    grounds_.push_back({layout_.object_dof[i], force, force * MeanDistanceFrom(o.shape, c), true});
  }
  for (size_t i = 0; i < def_.robots.size(); ++i) {
    RobotRuntime r;
    r.type = &def_.robot_types.at(def_.robots[i].type);
    r.dof = layout_.robot_dof[i];
    const double force = r.type->ground_friction * r.type->mass * g;
    const Vec2 c = MassOf(r.type->shape).centroid;
    r.ground = static_cast<int>(grounds_.size());
    grounds_.push_back({r.dof, force, force * MeanDistanceFrom(r.type->shape, c), false});
    robots_.push_back(r);
  }
  ResetData();
}

void MujocoWorld::ResetData() {
  mj_resetData(model_, data_);
  friction_.assign(static_cast<size_t>(model_->nv), 0.0);
  for (size_t i = static_cast<size_t>(first_object_); i < bodies_.size(); ++i) {
    data_->qpos[dof_of_body_[i] + 2] = start_[i].theta;
  }
  for (Ground& gr : grounds_) {
    gr.dir_x = gr.dir_y = std::sqrt(0.5);
    gr.active = false;
  }
  for (size_t i = 0; i < def_.objects.size(); ++i) grounds_[i].active = true;
  for (size_t i = 0; i < robots_.size(); ++i) {
    RobotRuntime& r = robots_[i];
    r.left = r.right = 0;
    r.enabled = true;
    SetServos(static_cast<int>(i), true);
  }
  AlignGroundFriction();
  mj_forward(model_, data_);
  steps_ = 0;
  RefreshStates();
}

void MujocoWorld::Reset() { ResetData(); }

double MujocoWorld::Time() const { return static_cast<double>(steps_) * def_.physics.time_step; }

// A stopped robot's drive gives no force and its joints get ground
// friction; a driving one the reverse.
void MujocoWorld::SetServos(int robot, bool on) {
  RobotRuntime& r = robots_[static_cast<size_t>(robot)];
  for (int k = 0; k < 3; ++k) data_->qfrc_applied[r.dof + k] = 0;
  Ground& gr = grounds_[static_cast<size_t>(r.ground)];
  gr.active = !on;
  if (on) {
    for (int k = 0; k < 3; ++k) model_->dof_frictionloss[r.dof + k] = 0;
  }
}

void MujocoWorld::SetWheelSpeeds(int robot, double left, double right) {
  RobotRuntime& r = robots_.at(static_cast<size_t>(robot));
  if (!r.enabled) return;
  const double vmax = r.type->max_wheel_speed;
  // NaN commands count as stop rather than poisoning the state.
  r.left = std::isfinite(left) ? std::clamp(left, -vmax, vmax) : 0;
  r.right = std::isfinite(right) ? std::clamp(right, -vmax, vmax) : 0;
}

void MujocoWorld::SetRobotEnabled(int robot, bool enabled) {
  RobotRuntime& r = robots_.at(static_cast<size_t>(robot));
  if (r.enabled == enabled) return;
  r.enabled = enabled;
  r.left = r.right = 0;
  SetServos(robot, enabled);
  if (!enabled) AlignGroundFriction();
}

bool MujocoWorld::RobotEnabled(int robot) const {
  return robots_.at(static_cast<size_t>(robot)).enabled;
}

// Lays each active ground friction limit along the direction the body
// slides in or, nearly at rest, the direction of the other forces on it in
// the last substep (what static friction must oppose), so that the per-axis
// frictionloss limits F |u_x|, F |u_y| give a friction of at most F along u.
void MujocoWorld::AlignGroundFriction() {
  constexpr double kRestSpeed = 1e-3;  // m/s
  for (Ground& gr : grounds_) {
    if (!gr.active) continue;
    const double vx = data_->qvel[gr.dof], vy = data_->qvel[gr.dof + 1];
    double ux = vx, uy = vy;
    if (std::hypot(vx, vy) < kRestSpeed) {
      // qfrc_constraint includes the friction rows' own force; removing it
      // leaves the contacts' push (see FrictionForces below).
      ux = data_->qfrc_constraint[gr.dof] - friction_[static_cast<size_t>(gr.dof)];
      uy = data_->qfrc_constraint[gr.dof + 1] - friction_[static_cast<size_t>(gr.dof + 1)];
    }
    const double n = std::hypot(ux, uy);
    if (n > 1e-12) {
      gr.dir_x = ux / n;
      gr.dir_y = uy / n;
    }
    model_->dof_frictionloss[gr.dof] = gr.force * std::fabs(gr.dir_x);
    model_->dof_frictionloss[gr.dof + 1] = gr.force * std::fabs(gr.dir_y);
    model_->dof_frictionloss[gr.dof + 2] = gr.torque;
  }
}

// The force of each dof's friction row in the last substep (zero without one).
void MujocoWorld::CollectFrictionForces() {
  std::fill(friction_.begin(), friction_.end(), 0.0);
  for (int i = 0; i < data_->nefc; ++i) {
    if (data_->efc_type[i] == mjCNSTR_FRICTION_DOF) {
      friction_[static_cast<size_t>(data_->efc_id[i])] = data_->efc_force[i];
    }
  }
}

void MujocoWorld::Step() {
  for (int s = 0; s < layout_.substeps; ++s) SubStep();
  ++steps_;
  RefreshStates();
}

// One MuJoCo step. When MuJoCo ran out of contact or constraint rows it
// dropped some: the step is redone from the saved state with twice the room.
void MujocoWorld::SubStep() {
  AlignGroundFriction();
  for (size_t i = 0; i < robots_.size(); ++i) {
    const RobotRuntime& r = robots_[i];
    if (r.enabled) ApplyMujocoDrive(layout_.drives[i], r.left, r.right, data_);
  }
  const size_t nv = static_cast<size_t>(model_->nv);
  saved_.resize(3 * nv);
  std::copy(data_->qpos, data_->qpos + nv, saved_.begin());
  std::copy(data_->qvel, data_->qvel + nv, saved_.begin() + nv);
  std::copy(data_->qacc_warmstart, data_->qacc_warmstart + nv, saved_.begin() + 2 * nv);
  const double time = data_->time;
  for (;;) {
    mj_step(model_, data_);
    if (data_->warning[mjWARN_CONTACTFULL].number == 0 &&
        data_->warning[mjWARN_CNSTRFULL].number == 0)
      break;
    GrowCapacity();
    std::copy(saved_.begin(), saved_.begin() + nv, data_->qpos);
    std::copy(saved_.begin() + nv, saved_.begin() + 2 * nv, data_->qvel);
    std::copy(saved_.begin() + 2 * nv, saved_.end(), data_->qacc_warmstart);
    data_->time = time;
  }
  CheckFinite();
  CollectFrictionForces();
}

void MujocoWorld::GrowCapacity() {
  mjData* grown = nullptr;
  model_->nconmax *= 2;
  model_->njmax *= 2;
  model_->nstack *= 2;
  grown = mj_makeData(model_);
  std::copy(data_->qfrc_applied, data_->qfrc_applied + model_->nv, grown->qfrc_applied);
  mj_deleteData(data_);
  data_ = grown;
  ++growths_;
}

// MuJoCo answers a non-finite or huge qpos, qvel or qacc with a warning and
// a silent reset of the state; a run must not go on from there.
void MujocoWorld::CheckFinite() {
  const int bad[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  const char* names[] = {"position", "velocity", "acceleration"};
  for (int k = 0; k < 3; ++k) {
    if (data_->warning[bad[k]].number > 0) {
      throw MujocoError("MuJoCo: non-finite " + std::string(names[k]) + " at step " +
                        std::to_string(steps_) + " (dof " +
                        std::to_string(data_->warning[bad[k]].lastinfo) +
                        "); the state was reset by MuJoCo, the run cannot go on");
    }
  }
}

void MujocoWorld::RefreshStates() {
  // Walls and obstacles are static: their states never change.
  for (size_t i = static_cast<size_t>(first_object_); i < bodies_.size(); ++i) {
    const int dof = dof_of_body_[i];
    BodyState& s = bodies_[i];
    s.pose = {start_[i].x + data_->qpos[dof], start_[i].y + data_->qpos[dof + 1],
              WrapBodyAngle(data_->qpos[dof + 2])};
    s.velocity = {data_->qvel[dof], data_->qvel[dof + 1]};
    s.angular_velocity = data_->qvel[dof + 2];
  }
}

int MujocoWorld::RobotBody(int robot) const {
  if (robot < 0 || robot >= static_cast<int>(robots_.size()))
    throw std::out_of_range("robot index");
  return first_robot_ + robot;
}

int MujocoWorld::ObjectBody(int object) const {
  if (object < 0 || object >= static_cast<int>(def_.objects.size()))
    throw std::out_of_range("object index");
  return first_object_ + object;
}

// Touching: penetrating or closer than kTouchDistance (see the header).
// MuJoCo reports several points per touching pair (a face on a face gives
// points along the overlap, not always symmetric ones); the interface
// reports one contact per pair, at the centre of the points' extent (the
// middle of the overlap, where Box2D's two-point manifold has its mean)
// with the mean normal.
std::vector<Contact> MujocoWorld::Contacts() const {
  struct Pair {
    Contact contact;
    Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  };
  std::map<std::pair<int, int>, Pair> pairs;  // ordered: deterministic
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    // Active contacts (exclude 0) and those in the touch band (1: "in gap").
    if (c.exclude > 1) continue;
    int a = body_of_geom_[static_cast<size_t>(c.geom1)],
        b = body_of_geom_[static_cast<size_t>(c.geom2)];
    double sign = 1;
    if (a > b) {
      std::swap(a, b);
      sign = -1;
    }
    Pair& p = pairs[{a, b}];
    p.contact.body_a = a;
    p.contact.body_b = b;
    p.contact.normal = p.contact.normal + sign * Vec2{c.frame[0], c.frame[1]};
    p.lo = {std::min(p.lo.x, c.pos[0]), std::min(p.lo.y, c.pos[1])};
    p.hi = {std::max(p.hi.x, c.pos[0]), std::max(p.hi.y, c.pos[1])};
  }
  std::vector<Contact> out;
  for (auto& [key, p] : pairs) {
    Contact k = p.contact;
    k.point = 0.5 * (p.lo + p.hi);
    const double len = Norm(k.normal);
    if (len > 0) k.normal = (1.0 / len) * k.normal;
    out.push_back(k);
  }
  return out;
}

std::uint64_t MujocoWorld::StateHash() const {
  Fnv1a h;
  for (const BodyState& s : bodies_) {
    h.Add(s.pose.x);
    h.Add(s.pose.y);
    h.Add(s.pose.theta);
    h.Add(s.velocity.x);
    h.Add(s.velocity.y);
    h.Add(s.angular_velocity);
  }
  return h.value();
}

}  // namespace coalesce::sim
