// Cooperative localization as a filter: an extended Kalman filter over a
// follower's pose (x, y, theta) [m, m, rad, world frame], predicted from its
// wheel odometry and updated from its fiducial observations of a teammate
// whose pose and covariance arrive by message (Zhang and Parker's
// localization through a teammate, section IV; the filter is ours: the
// paper leaves the estimator open).
//
// Prediction (odometry increment d = (dx, dy, dtheta) in the body frame of
// the previous pose, eq. P1-P3):
//   P1  x' = x + R(theta) (dx, dy),  theta' = theta + dtheta
//   P2  F = d x' / d x = [1 0 -s dx - c dy; 0 1 c dx - s dy; 0 0 1],
//       G = d x' / d d = [c -s 0; s c 0; 0 0 1]      (c, s of theta)
//   P3  P' = F P F^T + G Q(d) G^T
// with the process noise Q(d) of OdometryCovariance below.
//
// Update (a fiducial detection z = (range, bearing, heading) of a teammate
// at pose xl with covariance Pl, sensor mount m on the follower, eq. U1-U5):
//   U1  sensor pose: ps = p + R(theta) (mx, my), theta_s = theta + mtheta;
//       delta = pl - ps, q = |delta|^2, r = sqrt(q)
//   U2  h(x, xl) = (r, atan2(delta_y, delta_x) - theta_s, theta_l - theta_s)
//   U3  H = d h / d x (PredictObservation), Hl = d h / d xl
//   U4  S = H P H^T + Rz + Hl Pl Hl^T     (the teammate's uncertainty enters
//       as measurement noise; the cross-correlation between the two
//       estimates is not tracked, so a chain's errors are treated as
//       independent link by link)
//   U5  K = P H^T S^-1, x += K (z - h) (angles wrapped),
//       P = (I - K H) P (I - K H)^T + K (S - H P H^T) K^T  (Joseph form)
//   U6  P = P + [Cl - P]+, Cl = H^-1 Hl Pl Hl^T H^-T: the teammate's error
//       is its estimate's, the same from one detection to the next, so
//       repeated detections cannot average it away (U4 alone would, as if it
//       were fresh noise each time); the posterior never falls below what the
//       teammate's covariance alone implies ([.]+: the positive part of a
//       symmetric matrix, its negative eigenvalues set to 0).
// Rz = diag(noise_range^2, noise_bearing^2, noise_heading^2): the fiducial's
// additive Gaussian noise model (sim/sensors.cc, worlds/README.md).
#ifndef COALESCE_BEHAVIORS_LOCALIZATION_FILTER_H_
#define COALESCE_BEHAVIORS_LOCALIZATION_FILTER_H_

#include <Eigen/Core>

#include "sim/geometry.h"
#include "sim/sensor_readings.h"

namespace coalesce::behaviors {

using Vector3 = Eigen::Matrix<double, 3, 1>;
using Matrix3 = Eigen::Matrix<double, 3, 3>;

// The odometry device's noise (attributes noise_v, noise_w): the measured
// forward and turn rates are v (1 + e_v), w (1 + e_w) with e ~ N(0, noise)
// drawn every physics step (sim/sensors.cc IntegrateOdometry).
struct OdometryNoise {
  double v = 0.05;
  double w = 0.05;
};

// The fiducial device's noise (noise_range, noise_bearing, noise_heading),
// standard deviations [m, rad, rad] of additive Gaussian noise.
struct FiducialNoise {
  double range = 0.02;
  double bearing = 0.01;
  double heading = 0.02;
};

// Unmodelled odometry error, per metre travelled: the sensor measures the
// body's forward and turn rates and misses lateral slip (a push, a scrape
// along a wall), and the follower reads increments at the odometry's rate,
// not the physics step's.
inline constexpr double kLateralSlipPerMetre = 0.05;    // m of lateral error per m
inline constexpr double kHeadingSlipPerMetre = 0.02;    // rad of heading error per m
// And per second, moving or not: a push across the wheels (a teammate, a
// scrape) that the odometry cannot see, a random walk of these standard
// deviations per square root of a second. It keeps a follower standing in
// view of its localizer from growing certain without bound.
inline constexpr double kPositionDriftPerRootSecond = 0.01;  // m / sqrt(s)
inline constexpr double kHeadingDriftPerRootSecond = 0.005;  // rad / sqrt(s)

// The process noise of one odometry increment `delta` (body frame), diagonal
// in (along, lateral, heading). Odometry draws its noise every physics step,
// so over an increment of N steps the rate errors partly average out (their
// variance falls as 1/N); the follower does not know N, so the bound N = 1 is
// taken: sigma_along = noise.v |d|, sigma_heading = noise.w |dtheta|, with
// d the increment's length. The slip terms above add sigma_lateral =
// kLateralSlipPerMetre |d| and kHeadingSlipPerMetre |d| to the heading;
// the drift terms add their variance times `dt` [s], the increment's span.
Matrix3 OdometryCovariance(const sim::Pose2& delta, double dt, const OdometryNoise& noise);

// The global pose of the observer's body from a fiducial detection of a body
// whose global pose is `seen_pose` (U2 solved for x): the detection gives
// range, bearing and relative heading in the sensor frame, and `mount` is the
// sensor's pose in the observer's body frame. theta_s = theta_seen -
// heading, sensor origin = seen position - range * (cos, sin)(theta_s +
// bearing), then the mount is undone.
sim::Pose2 PoseFromFiducial(const sim::Pose2& seen_pose, const sim::FiducialDetection& detection,
                            const sim::Pose2& mount);

// The observation model U1-U3 at the follower pose `self`: the expected
// (range, bearing, heading) and its Jacobians with respect to the follower's
// and the seen teammate's pose.
struct ObservationModel {
  Vector3 z;
  Matrix3 h_self;
  Matrix3 h_seen;
};
ObservationModel PredictObservation(const sim::Pose2& self, const sim::Pose2& mount,
                                    const sim::Pose2& seen);

class LocalizationFilter {
 public:
  LocalizationFilter() = default;
  LocalizationFilter(const OdometryNoise& odometry, const FiducialNoise& fiducial)
      : odometry_(odometry), fiducial_(fiducial) {}

  const OdometryNoise& Odometry() const { return odometry_; }
  bool Initialized() const { return initialized_; }
  // Forgets the estimate (a gps leads again), keeping the noise.
  void Clear() { initialized_ = false; }
  const sim::Pose2& Pose() const { return pose_; }
  const Matrix3& Covariance() const { return covariance_; }
  // sigma_x^2 + sigma_y^2 [m^2]: what the navigate behavior's lost rule reads.
  double PositionTrace() const { return covariance_(0, 0) + covariance_(1, 1); }

  void Reset(const sim::Pose2& pose, const Matrix3& covariance);
  // The first fix: the pose from the detection (PoseFromFiducial) with the
  // covariance the observation implies, H^-1 S0 H^-T (S0 = Rz + Hl Pl Hl^T):
  // three measurements fix the three states.
  void Initialize(const sim::FiducialDetection& z, const sim::Pose2& mount, const sim::Pose2& seen,
                  const Matrix3& seen_covariance);
  // P1-P3 with the odometry increment `delta` (body frame) over `dt` [s].
  void Predict(const sim::Pose2& delta, double dt);
  // U1-U6; a degenerate observation (range ~ 0, singular S) is skipped and
  // false returned.
  bool Update(const sim::FiducialDetection& z, const sim::Pose2& mount, const sim::Pose2& seen,
              const Matrix3& seen_covariance);

 private:
  Matrix3 MeasurementNoise() const;

  OdometryNoise odometry_;
  FiducialNoise fiducial_;
  bool initialized_ = false;
  sim::Pose2 pose_;
  Matrix3 covariance_ = Matrix3::Zero();
};

}  // namespace coalesce::behaviors

#endif  // COALESCE_BEHAVIORS_LOCALIZATION_FILTER_H_
