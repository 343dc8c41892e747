#include "sim/box2d_world.h"

#include <box2d/box2d.h>

#include <sys/time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "sim/overlap.h"

namespace coalesce::sim {
namespace {

b2Vec2 B2(Vec2 v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

static_assert(static_cast<float>(kPolygonSkin) == b2_polygonRadius,
              "the validator's polygon skin must match Box2D's");

// Sets `polygon` to the outline of a box or polygon inset by Box2D's polygon
// skin, so the skin's outer edge is the defined outline (with corners rounded
// by 1 cm) and bodies rest against each other where the definition says.
void SetInsetPolygon(const Shape& shape, b2PolygonShape& polygon) {
  const std::vector<Vec2> inset = InsetOutline(shape, kPolygonSkin, kMinInsetEdge);
  b2Vec2 points[b2_maxPolygonVertices];
  const int n = static_cast<int>(std::min<size_t>(inset.size(), b2_maxPolygonVertices));
  for (int i = 0; i < n; ++i) points[i] = B2(inset[static_cast<size_t>(i)]);
  polygon.Set(points, n);
}

// The full (not inset) outline, for mass properties.
void SetFullPolygon(const Shape& shape, b2PolygonShape& polygon) {
  const std::vector<Vec2> outline = WorldVertices(shape, Pose2{});
  b2Vec2 points[b2_maxPolygonVertices];
  const int n = static_cast<int>(std::min<size_t>(outline.size(), b2_maxPolygonVertices));
  for (int i = 0; i < n; ++i) points[i] = B2(outline[static_cast<size_t>(i)]);
  polygon.Set(points, n);
}

// FNV-1a, 64 bit, over raw bytes.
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

Shape BoxShape(double width, double height) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {width / 2, height / 2};
  return s;
}

// Box2D 2.4.1 has no setter for a wheel joint's line (anchor and axis on
// body A). Replacing the joint every step costs about 400 instructions per
// robot and drops its warm-started impulse; instead the line is moved in
// place through pointers to the protected members, which a derived class may
// form (well-defined C++, no object of this type is ever made). The names are
// Box2D 2.4.1's (b2_wheel_joint.h); a Box2D without them fails to compile
// here rather than misbehave. InitVelocityConstraints reads the line afresh
// at each step, so the new line takes effect at the next b2World::Step.
struct WheelJointLine : b2WheelJoint {
  static void Set(b2WheelJoint* joint, const b2Vec2& anchor, const b2Vec2& axis) {
    joint->*&WheelJointLine::m_localAnchorA = anchor;
    joint->*&WheelJointLine::m_localXAxisA = axis;
    joint->*&WheelJointLine::m_localYAxisA = b2Cross(1.0f, axis);
  }
};

// WrapAngle, with the common case (already in range) spared the remainder;
// the result is the same bit for bit.
double WrapBodyAngle(double a) { return a > -M_PI && a <= M_PI ? a : WrapAngle(a); }

}  // namespace

Box2dWorld::Box2dWorld(const WorldDef& def) : def_(def) {
  const std::vector<DefIssue> issues = ValidateWorldDef(def_);
  if (!issues.empty()) {
    std::string text;
    for (const DefIssue& i : issues) {
      text += (text.empty() ? "" : "\n") + i.path + ": expected " + i.expected + ", got " + i.got;
    }
    throw std::invalid_argument(text);
  }
  Build();
}

Box2dWorld::~Box2dWorld() = default;

b2Body* Box2dWorld::AddBody(bool dynamic, const Shape& shape, const Pose2& pose, double mass,
                            int body_index) {
  b2BodyDef bd;
  bd.type = dynamic ? b2_dynamicBody : b2_staticBody;
  bd.position.Set(static_cast<float>(pose.x), static_cast<float>(pose.y));
  bd.angle = static_cast<float>(pose.theta);
  bd.userData.pointer = static_cast<uintptr_t>(body_index);
  b2Body* body = world_->CreateBody(&bd);

  b2CircleShape circle;
  b2PolygonShape polygon;
  b2FixtureDef fd;
  if (shape.kind == ShapeKind::kCircle) {
    circle.m_radius = static_cast<float>(shape.radius);
    fd.shape = &circle;
  } else {
    SetInsetPolygon(shape, polygon);
    fd.shape = &polygon;
  }
  fd.friction = static_cast<float>(kContactFriction);
  fd.restitution = 0;
  fd.density = 0;
  body->CreateFixture(&fd);
  if (dynamic) {
    // Mass properties of the defined outline (not the inset one), with the
    // defined mass exactly.
    b2MassData md;
    const float density = static_cast<float>(mass / ShapeArea(shape));
    if (shape.kind == ShapeKind::kCircle) {
      circle.ComputeMass(&md, density);
    } else {
      b2PolygonShape full;
      SetFullPolygon(shape, full);
      full.ComputeMass(&md, density);
    }
    md.I *= static_cast<float>(mass) / md.mass;
    md.mass = static_cast<float>(mass);
    body->SetMassData(&md);
  }
  return body;
}

void Box2dWorld::Build() {
  world_ = std::make_unique<b2World>(b2Vec2(0, 0));
  world_->SetAllowSleeping(false);
  body_ptrs_.clear();
  robots_.clear();
  bodies_.clear();
  steps_ = 0;

  b2BodyDef ground_def;
  ground_def.userData.pointer = static_cast<uintptr_t>(-1);
  ground_ = world_->CreateBody(&ground_def);

  auto push_state = [&](BodyKind kind, int index, const std::string& id, const Shape& shape,
                        const Pose2& pose, Color color, int fiducial) {
    BodyState s;
    s.kind = kind;
    s.index = index;
    s.id = id;
    s.shape = shape;
    s.pose = pose;
    s.color = color;
    s.fiducial_id = fiducial;
    bodies_.push_back(s);
  };

  const ArenaDef& a = def_.arena;
  if (a.walls) {
    const double t = a.wall_thickness;
    struct Wall {
      const char* id;
      Pose2 pose;
      Shape shape;
    };
    const Wall walls[] = {
        {"wall_south", {a.width / 2, -t / 2, 0}, BoxShape(a.width + 2 * t, t)},
        {"wall_east", {a.width + t / 2, a.height / 2, 0}, BoxShape(t, a.height)},
        {"wall_north", {a.width / 2, a.height + t / 2, 0}, BoxShape(a.width + 2 * t, t)},
        {"wall_west", {-t / 2, a.height / 2, 0}, BoxShape(t, a.height)},
    };
    int index = 0;
    for (const Wall& w : walls) {
      const int body_index = static_cast<int>(bodies_.size());
      body_ptrs_.push_back(AddBody(false, w.shape, w.pose, 0, body_index));
      push_state(BodyKind::kWall, index++, w.id, w.shape, w.pose, Color{70, 70, 70}, -1);
    }
  }
  for (size_t i = 0; i < def_.obstacles.size(); ++i) {
    const ObstacleDef& o = def_.obstacles[i];
    const int body_index = static_cast<int>(bodies_.size());
    body_ptrs_.push_back(AddBody(false, o.shape, o.pose, 0, body_index));
    push_state(BodyKind::kObstacle, static_cast<int>(i), o.id, o.shape, o.pose, o.color, -1);
  }

  const float g = static_cast<float>(def_.physics.gravity);
  first_object_ = static_cast<int>(bodies_.size());
  for (size_t i = 0; i < def_.objects.size(); ++i) {
    const ObjectDef& o = def_.objects[i];
    const int body_index = static_cast<int>(bodies_.size());
    b2Body* body = AddBody(true, o.shape, o.pose, o.mass, body_index);
    body_ptrs_.push_back(body);
    push_state(BodyKind::kObject, static_cast<int>(i), o.id, o.shape, o.pose, o.color, o.fiducial_id);

    const b2Vec2 c = body->GetLocalCenter();
    const double force = o.ground_friction * o.mass * g;
    AttachGroundFriction(body, force, force * MeanDistanceFrom(o.shape, Vec2{c.x, c.y}));
  }

  first_robot_ = static_cast<int>(bodies_.size());
  for (size_t i = 0; i < def_.robots.size(); ++i) {
    const RobotDef& r = def_.robots[i];
    const RobotTypeDef& type = def_.robot_types.at(r.type);
    const int body_index = static_cast<int>(bodies_.size());
    RobotRuntime rt;
    rt.type = &type;
    rt.body = AddBody(true, type.shape, r.pose, type.mass, body_index);
    body_ptrs_.push_back(rt.body);
    const int fiducial = r.fiducial_id >= 0 ? r.fiducial_id : static_cast<int>(i) + 1;
    push_state(BodyKind::kRobot, static_cast<int>(i), r.id, type.shape, r.pose, type.color, fiducial);

    const b2Vec2 c = rt.body->GetLocalCenter();
    rt.max_friction_force = type.ground_friction * type.mass * g;
    rt.max_friction_torque = rt.max_friction_force * MeanDistanceFrom(type.shape, Vec2{c.x, c.y});
    AttachNoSlip(rt);
    robots_.push_back(rt);
  }
  RefreshStates(true);
}

void Box2dWorld::AttachNoSlip(RobotRuntime& r) {
  b2WheelJointDef wj;
  // The line through the axle midpoint (body origin) along the heading, on
  // the ground; ApplyDrive moves it to the robot before every step.
  wj.Initialize(ground_, r.body, r.body->GetPosition(), r.body->GetWorldVector(b2Vec2(1, 0)));
  wj.stiffness = 0;
  wj.damping = 0;
  wj.enableMotor = false;
  wj.enableLimit = false;
  // The ground has no fixtures: nothing to filter, and saying so spares
  // Box2D a walk over the robot's contacts on every create and destroy.
  wj.collideConnected = true;
  r.no_slip = static_cast<b2WheelJoint*>(world_->CreateJoint(&wj));
}

b2FrictionJoint* Box2dWorld::AttachGroundFriction(b2Body* body, double max_force, double max_torque) {
  b2FrictionJointDef fj;
  fj.Initialize(ground_, body, body->GetWorldCenter());
  fj.maxForce = static_cast<float>(max_force);
  fj.maxTorque = static_cast<float>(max_torque);
  return static_cast<b2FrictionJoint*>(world_->CreateJoint(&fj));
}

void Box2dWorld::Reset() { Build(); }

double Box2dWorld::Time() const { return static_cast<double>(steps_) * def_.physics.time_step; }

void Box2dWorld::SetWheelSpeeds(int robot, double left, double right) {
  RobotRuntime& r = robots_.at(static_cast<size_t>(robot));
  if (!r.enabled) return;
  const double vmax = r.type->max_wheel_speed;
  // NaN commands count as stop rather than poisoning the state.
  r.left = std::isfinite(left) ? std::clamp(left, -vmax, vmax) : 0;
  r.right = std::isfinite(right) ? std::clamp(right, -vmax, vmax) : 0;
}

void Box2dWorld::SetRobotEnabled(int robot, bool enabled) {
  RobotRuntime& r = robots_.at(static_cast<size_t>(robot));
  if (r.enabled == enabled) return;
  r.enabled = enabled;
  r.left = r.right = 0;
  // A driving robot is held by its no-slip joint and its wheels, a passive
  // one by Coulomb friction only.
  if (enabled) {
    world_->DestroyJoint(r.friction);
    r.friction = nullptr;
    AttachNoSlip(r);
  } else {
    world_->DestroyJoint(r.no_slip);  // an enabled robot always has one
    r.no_slip = nullptr;
    r.friction = AttachGroundFriction(r.body, r.max_friction_force, r.max_friction_torque);
  }
}

bool Box2dWorld::RobotEnabled(int robot) const { return robots_.at(static_cast<size_t>(robot)).enabled; }

void Box2dWorld::ApplyDrive(RobotRuntime& r) {
  const RobotTypeDef& type = *r.type;
  b2Body* body = r.body;
  const b2Vec2 heading = body->GetWorldVector(b2Vec2(1, 0));
  // The no-slip line follows the robot: it passes through the axle midpoint
  // (the body origin, in the ground frame) along the heading at the start of
  // the step, as the track body of old did.
  WheelJointLine::Set(r.no_slip, body->GetPosition(), heading);

  const double dt = def_.physics.time_step;
  const b2Vec2 v_origin = body->GetLinearVelocityFromWorldPoint(body->GetPosition());
  const double v = b2Dot(v_origin, heading);
  const double w = body->GetAngularVelocity();
  const double m = body->GetMass();
  const b2Vec2 lc = body->GetLocalCenter();
  const double inertia = body->GetInertia() - m * b2Dot(lc, lc);  // about the centre of mass
  const double b = type.wheel_base;

  // Wheel forces that reach the commanded forward speed and yaw rate within
  // one step when nothing else acts: F = m dv / dt, T = I dw / dt, and
  // f_r = F/2 + T/b, f_l = F/2 - T/b. Each wheel saturates on its own at
  // max_force / 2, as a force-limited velocity servo does.
  const double v_cmd = 0.5 * (r.left + r.right);
  const double w_cmd = (r.right - r.left) / b;
  const double force_needed = m * (v_cmd - v) / dt;
  const double torque_needed = inertia * (w_cmd - w) / dt;
  const double wheel_max = 0.5 * type.max_force;
  const double f_right = std::clamp(0.5 * force_needed + torque_needed / b, -wheel_max, wheel_max);
  const double f_left = std::clamp(0.5 * force_needed - torque_needed / b, -wheel_max, wheel_max);
  const double force = f_left + f_right;
  const double torque = (f_right - f_left) * 0.5 * b;
  body->ApplyForceToCenter(static_cast<float>(force) * heading, true);
  body->ApplyTorque(static_cast<float>(torque), true);
}

void Box2dWorld::Step() {
  for (RobotRuntime& r : robots_) {
    if (r.enabled) ApplyDrive(r);
  }
  world_->Step(static_cast<float>(def_.physics.time_step), def_.physics.velocity_iterations,
               def_.physics.position_iterations);
  ++steps_;
  RefreshStates(false);
}

void Box2dWorld::RefreshStates(bool all) {
  // Walls and obstacles are static: their states never change after Build.
  for (size_t i = all ? 0 : static_cast<size_t>(first_object_); i < bodies_.size(); ++i) {
    const b2Body* body = body_ptrs_[i];
    BodyState& s = bodies_[i];
    const b2Vec2 p = body->GetPosition();
    const b2Vec2 v = body->GetLinearVelocityFromWorldPoint(p);
    s.pose = {p.x, p.y, WrapBodyAngle(body->GetAngle())};
    s.velocity = {v.x, v.y};
    s.angular_velocity = body->GetAngularVelocity();
  }
}

int Box2dWorld::RobotBody(int robot) const {
  if (robot < 0 || robot >= static_cast<int>(robots_.size())) throw std::out_of_range("robot index");
  return first_robot_ + robot;
}

int Box2dWorld::ObjectBody(int object) const {
  if (object < 0 || object >= static_cast<int>(def_.objects.size())) throw std::out_of_range("object index");
  return first_object_ + object;
}

std::vector<Contact> Box2dWorld::Contacts() const {
  std::vector<Contact> out;
  for (b2Contact* c = world_->GetContactList(); c != nullptr; c = c->GetNext()) {
    if (!c->IsTouching()) continue;
    const b2Manifold* manifold = c->GetManifold();
    if (manifold->pointCount == 0) continue;
    b2WorldManifold wm;
    c->GetWorldManifold(&wm);
    Contact k;
    k.body_a = static_cast<int>(c->GetFixtureA()->GetBody()->GetUserData().pointer);
    k.body_b = static_cast<int>(c->GetFixtureB()->GetBody()->GetUserData().pointer);
    Vec2 point;
    for (int i = 0; i < manifold->pointCount; ++i) point = point + Vec2{wm.points[i].x, wm.points[i].y};
    k.point = (1.0 / manifold->pointCount) * point;
    k.normal = {wm.normal.x, wm.normal.y};
    if (k.body_a > k.body_b) {
      std::swap(k.body_a, k.body_b);
      k.normal = -1.0 * k.normal;
    }
    out.push_back(k);
  }
  // The contact list's order depends on the broad phase's history; sorting
  // makes the answer a function of the state alone.
  std::sort(out.begin(), out.end(), [](const Contact& x, const Contact& y) {
    if (x.body_a != y.body_a) return x.body_a < y.body_a;
    if (x.body_b != y.body_b) return x.body_b < y.body_b;
    if (x.point.x != y.point.x) return x.point.x < y.point.x;
    return x.point.y < y.point.y;
  });
  return out;
}

std::uint64_t Box2dWorld::StateHash() const {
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

std::unique_ptr<World> MakeBox2dWorld(const WorldDef& def) { return std::make_unique<Box2dWorld>(def); }

namespace {
std::atomic<bool> box2d_profiling{false};
}  // namespace

void SetBox2dProfiling(bool on) { box2d_profiling.store(on, std::memory_order_relaxed); }
bool Box2dProfiling() { return box2d_profiling.load(std::memory_order_relaxed); }

}  // namespace coalesce::sim

// b2Timer, as declared in <box2d/b2_timer.h> (its Linux members: seconds and
// microseconds of gettimeofday at the last reset). A start of zero marks a
// timer reset while profiling was off, so switching profiling on never
// reports a duration measured from the epoch.
#if defined(__linux__)
b2Timer::b2Timer() { Reset(); }

void b2Timer::Reset() {
  m_start_sec = 0;
  m_start_usec = 0;
  if (!coalesce::sim::Box2dProfiling()) return;
  timeval t;
  gettimeofday(&t, nullptr);
  m_start_sec = static_cast<unsigned long long>(t.tv_sec);
  m_start_usec = static_cast<unsigned long long>(t.tv_usec);
}

float b2Timer::GetMilliseconds() const {
  if (m_start_sec == 0 || !coalesce::sim::Box2dProfiling()) return 0.0f;
  timeval t;
  gettimeofday(&t, nullptr);
  const long long us = (static_cast<long long>(t.tv_sec) - static_cast<long long>(m_start_sec)) *
                           1000000 +
                       (static_cast<long long>(t.tv_usec) - static_cast<long long>(m_start_usec));
  return 0.001f * static_cast<float>(us);
}
#endif
