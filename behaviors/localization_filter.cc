#include "behaviors/localization_filter.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace coalesce::behaviors {
namespace {

// Below this range [m] the bearing is undefined and U3 singular.
constexpr double kMinRange = 1e-3;

sim::Pose2 ToPose(const Vector3& v) { return {v(0), v(1), sim::WrapAngle(v(2))}; }

Matrix3 Symmetric(const Matrix3& m) { return 0.5 * (m + m.transpose()); }

// [m]+ of U6: the positive semi-definite part of a symmetric matrix.
Matrix3 PositivePart(const Matrix3& m) {
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(Symmetric(m));
  const Vector3 kept = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * kept.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

Matrix3 OdometryCovariance(const sim::Pose2& delta, double dt, const OdometryNoise& noise) {
  const double d = std::hypot(delta.x, delta.y);
  const double along = noise.v * d;
  const double lateral = kLateralSlipPerMetre * d;
  const double heading = noise.w * std::abs(delta.theta) + kHeadingSlipPerMetre * d;
  // (along, lateral) is the increment's own direction; rotate into the body
  // frame the increment is given in (a reversing robot's d points back).
  const double a = d > 1e-12 ? std::atan2(delta.y, delta.x) : 0.0;
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix2d rot;
  rot << c, -s, s, c;
  const Eigen::Matrix2d q = rot * Eigen::Vector2d(along * along, lateral * lateral).asDiagonal() *
                            rot.transpose();
  const double span = std::max(dt, 0.0);
  Matrix3 out = Matrix3::Zero();
  out.topLeftCorner<2, 2>() = q + kPositionDriftPerRootSecond * kPositionDriftPerRootSecond * span *
                                      Eigen::Matrix2d::Identity();
  out(2, 2) = heading * heading + kHeadingDriftPerRootSecond * kHeadingDriftPerRootSecond * span;
  return out;
}

sim::Pose2 PoseFromFiducial(const sim::Pose2& seen_pose, const sim::FiducialDetection& detection,
                            const sim::Pose2& mount) {
  const double sensor_theta = sim::WrapAngle(seen_pose.theta - detection.heading);
  const double ray = sensor_theta + detection.bearing;
  const sim::Vec2 sensor{seen_pose.x - detection.range * std::cos(ray),
                         seen_pose.y - detection.range * std::sin(ray)};
  const double theta = sim::WrapAngle(sensor_theta - mount.theta);
  const double c = std::cos(theta), s = std::sin(theta);
  return {sensor.x - (c * mount.x - s * mount.y), sensor.y - (s * mount.x + c * mount.y), theta};
}

ObservationModel PredictObservation(const sim::Pose2& self, const sim::Pose2& mount,
                                    const sim::Pose2& seen) {
  const double c = std::cos(self.theta), s = std::sin(self.theta);
  // U1: the sensor origin and d(ps)/d(theta) = R'(theta) (mx, my).
  const double px = self.x + c * mount.x - s * mount.y;
  const double py = self.y + s * mount.x + c * mount.y;
  const double ax = -s * mount.x - c * mount.y, ay = c * mount.x - s * mount.y;
  const double dx = seen.x - px, dy = seen.y - py;
  const double q = std::max(dx * dx + dy * dy, kMinRange * kMinRange), r = std::sqrt(q);
  const double theta_s = self.theta + mount.theta;
  ObservationModel m;
  // U2.
  m.z << r, sim::WrapAngle(std::atan2(dy, dx) - theta_s), sim::WrapAngle(seen.theta - theta_s);
  // U3, rows range, bearing, heading; columns x, y, theta:
  //   dr/dp = -delta / r,        dr/dtheta = -(delta . a) / r
  //   db/dp = (dy, -dx) / q,     db/dtheta = (dy ax - dx ay) / q - 1
  //   dh/dtheta = -1
  m.h_self << -dx / r, -dy / r, -(dx * ax + dy * ay) / r,  //
      dy / q, -dx / q, (dy * ax - dx * ay) / q - 1.0,     //
      0, 0, -1;
  // ... and for the seen teammate (its fiducial at its body centre):
  //   dr/dpl = delta / r, db/dpl = (-dy, dx) / q, dh/dthetal = 1.
  m.h_seen << dx / r, dy / r, 0,  //
      -dy / q, dx / q, 0,         //
      0, 0, 1;
  return m;
}

void LocalizationFilter::Reset(const sim::Pose2& pose, const Matrix3& covariance) {
  pose_ = {pose.x, pose.y, sim::WrapAngle(pose.theta)};
  covariance_ = Symmetric(covariance);
  initialized_ = true;
}

Matrix3 LocalizationFilter::MeasurementNoise() const {
  return Vector3(fiducial_.range * fiducial_.range, fiducial_.bearing * fiducial_.bearing,
                 fiducial_.heading * fiducial_.heading)
      .asDiagonal();
}

void LocalizationFilter::Initialize(const sim::FiducialDetection& z, const sim::Pose2& mount,
                                    const sim::Pose2& seen, const Matrix3& seen_covariance) {
  const sim::Pose2 pose = PoseFromFiducial(seen, z, mount);
  const ObservationModel m = PredictObservation(pose, mount, seen);
  const Matrix3 s0 = MeasurementNoise() + m.h_seen * seen_covariance * m.h_seen.transpose();
  Eigen::FullPivLU<Matrix3> lu(m.h_self);
  // H is singular only at range 0, which no sensor reports; fall back to a
  // wide prior there rather than divide by it.
  if (!lu.isInvertible()) {
    Reset(pose, Matrix3::Identity());
    return;
  }
  const Matrix3 h_inv = lu.inverse();
  Reset(pose, h_inv * s0 * h_inv.transpose());
}

void LocalizationFilter::Predict(const sim::Pose2& delta, double dt) {
  if (!initialized_) return;
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  Matrix3 f = Matrix3::Identity();  // P2
  f(0, 2) = -s * delta.x - c * delta.y;
  f(1, 2) = c * delta.x - s * delta.y;
  Matrix3 g = Matrix3::Identity();
  g.topLeftCorner<2, 2>() << c, -s, s, c;
  // P1.
  pose_ = {pose_.x + c * delta.x - s * delta.y, pose_.y + s * delta.x + c * delta.y,
           sim::WrapAngle(pose_.theta + delta.theta)};
  // P3.
  covariance_ = Symmetric(f * covariance_ * f.transpose() +
                          g * OdometryCovariance(delta, dt, odometry_) * g.transpose());
}

bool LocalizationFilter::Update(const sim::FiducialDetection& z, const sim::Pose2& mount,
                                const sim::Pose2& seen, const Matrix3& seen_covariance) {
  if (!initialized_ || !(z.range > kMinRange)) return false;
  const ObservationModel m = PredictObservation(pose_, mount, seen);
  const Matrix3& h = m.h_self;
  // U4.
  const Matrix3 noise = MeasurementNoise() + m.h_seen * seen_covariance * m.h_seen.transpose();
  const Matrix3 s = h * covariance_ * h.transpose() + noise;
  Eigen::FullPivLU<Matrix3> lu(s);
  if (!lu.isInvertible()) return false;
  // U5.
  const Matrix3 k = covariance_ * h.transpose() * lu.inverse();
  const Vector3 innovation(z.range - m.z(0), sim::WrapAngle(z.bearing - m.z(1)),
                           sim::WrapAngle(z.heading - m.z(2)));
  const Vector3 x = Vector3(pose_.x, pose_.y, pose_.theta) + k * innovation;
  const Matrix3 i_kh = Matrix3::Identity() - k * h;
  pose_ = ToPose(x);
  covariance_ = Symmetric(i_kh * covariance_ * i_kh.transpose() + k * noise * k.transpose());
  // U6.
  Eigen::FullPivLU<Matrix3> h_lu(h);
  if (h_lu.isInvertible()) {
    const Matrix3 h_inv = h_lu.inverse();
    const Matrix3 floor = h_inv * m.h_seen * seen_covariance * m.h_seen.transpose() * h_inv.transpose();
    covariance_ = Symmetric(covariance_ + PositivePart(floor - covariance_));
  }
  return true;
}

}  // namespace coalesce::behaviors
