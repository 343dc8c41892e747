// The cooperative localization EKF (behaviors/localization_filter.h): its
// Jacobians against finite differences, convergence on a static
// observation, covariance growth on prediction and shrinkage on update, and
// the direction an update moves the estimate.
#include "behaviors/localization_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "sim/rng.h"

namespace coalesce::behaviors {
namespace {

const sim::Pose2 kMount{0.1, 0.05, 0.0};
const sim::Pose2 kLeader{3.0, 2.0, 0.3};

// The exact observation of `seen` from `self` (U2 without noise).
sim::FiducialDetection Observe(const sim::Pose2& self, const sim::Pose2& mount, const sim::Pose2& seen) {
  const Vector3 z = PredictObservation(self, mount, seen).z;
  sim::FiducialDetection d;
  d.range = z(0);
  d.bearing = z(1);
  d.heading = z(2);
  return d;
}

// The smallest eigenvalue of a symmetric matrix: > 0 means positive definite.
double MinEigen(const Matrix3& m) { return Eigen::SelfAdjointEigenSolver<Matrix3>(m).eigenvalues().minCoeff(); }

Matrix3 Diag(double xy, double theta) { return Vector3(xy * xy, xy * xy, theta * theta).asDiagonal(); }

TEST(LocalizationFilterTest, JacobiansMatchFiniteDifferences) {
  const sim::Pose2 self{1.0, 1.5, 0.4};
  const ObservationModel m = PredictObservation(self, kMount, kLeader);
  const double eps = 1e-6;
  for (int k = 0; k < 3; ++k) {
    sim::Pose2 a = self, b = kLeader;
    (k == 0 ? a.x : k == 1 ? a.y : a.theta) += eps;
    (k == 0 ? b.x : k == 1 ? b.y : b.theta) += eps;
    const Vector3 da = (PredictObservation(a, kMount, kLeader).z - m.z) / eps;
    const Vector3 db = (PredictObservation(self, kMount, b).z - m.z) / eps;
    for (int row = 0; row < 3; ++row) {
      EXPECT_NEAR(m.h_self(row, k), da(row), 1e-5) << "self row " << row << " col " << k;
      EXPECT_NEAR(m.h_seen(row, k), db(row), 1e-5) << "seen row " << row << " col " << k;
    }
  }
}

TEST(LocalizationFilterTest, InitializeInvertsTheObservation) {
  const sim::Pose2 truth{1.0, 1.5, 0.4};
  LocalizationFilter f;
  f.Initialize(Observe(truth, kMount, kLeader), kMount, kLeader, Diag(0.02, 0.01));
  EXPECT_NEAR(f.Pose().x, truth.x, 1e-9);
  EXPECT_NEAR(f.Pose().y, truth.y, 1e-9);
  EXPECT_NEAR(f.Pose().theta, truth.theta, 1e-9);
  // The leader's heading uncertainty times the range shows in position.
  EXPECT_GT(f.PositionTrace(), 0.0);
  EXPECT_LT(f.PositionTrace(), 0.05);
}

TEST(LocalizationFilterTest, AStaticObservationConverges) {
  const sim::Pose2 truth{1.0, 1.5, 0.4};
  const FiducialNoise noise;
  LocalizationFilter f(OdometryNoise{}, noise);
  f.Reset({1.6, 1.1, 0.1}, Diag(1.0, 0.5));
  sim::Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    sim::FiducialDetection z = Observe(truth, kMount, kLeader);
    z.range += rng.Normal(0, noise.range);
    z.bearing += rng.Normal(0, noise.bearing);
    z.heading += rng.Normal(0, noise.heading);
    ASSERT_TRUE(f.Update(z, kMount, kLeader, Matrix3::Zero()));
  }
  EXPECT_NEAR(f.Pose().x, truth.x, 0.01);
  EXPECT_NEAR(f.Pose().y, truth.y, 0.01);
  EXPECT_NEAR(f.Pose().theta, truth.theta, 0.005);
  EXPECT_LT(f.PositionTrace(), 1e-4);
}

TEST(LocalizationFilterTest, PredictionGrowsAndUpdateShrinksTheCovariance) {
  const sim::Pose2 truth{1.0, 1.5, 0.0};
  LocalizationFilter f;
  f.Reset(truth, Diag(0.05, 0.02));
  const Matrix3 before = f.Covariance();
  f.Predict({0.05, 0.0, 0.01}, 0.1);
  const Matrix3 predicted = f.Covariance();
  // Every variance grows (the shear of P2 alone may tilt the ellipse, so
  // the difference need not be definite; the added noise G Q G^T is).
  for (int k = 0; k < 3; ++k) EXPECT_GT(predicted(k, k), before(k, k)) << k;
  // Heading uncertainty turns into lateral uncertainty along the way.
  EXPECT_GT(predicted(1, 1) - before(1, 1), 0.05 * 0.05 * 0.02 * 0.02);
  ASSERT_TRUE(f.Update(Observe(f.Pose(), kMount, kLeader), kMount, kLeader, Diag(0.02, 0.01)));
  const Matrix3 updated = f.Covariance();
  EXPECT_GT(MinEigen(predicted - updated), 0.0);
  EXPECT_LT(updated.trace(), predicted.trace());
  // Standing still adds only the slow drift: odometry noise scales with
  // the motion, the unseen pushes with time.
  const Matrix3 still = f.Covariance();
  f.Predict({0, 0, 0}, 1.0);
  EXPECT_NEAR(f.PositionTrace() - (still(0, 0) + still(1, 1)),
              2 * kPositionDriftPerRootSecond * kPositionDriftPerRootSecond, 1e-12);
}

TEST(LocalizationFilterTest, AWrongBearingMovesTheEstimateTheRightWay) {
  // The follower believes it stands at the origin facing +x, the leader 3 m
  // ahead on its axis. The leader appears 0.1 rad to its left with the
  // heading it expects: the follower must stand to the right of where it
  // believes (truth (0.015, -0.30, 0)), so the estimate's y falls.
  const sim::Pose2 believed{0, 0, 0};
  const sim::Pose2 leader{3, 0, 0};
  LocalizationFilter f;
  f.Reset(believed, Diag(0.3, 0.02));
  sim::FiducialDetection z = Observe(believed, {}, leader);
  z.bearing += 0.1;
  ASSERT_TRUE(f.Update(z, {}, leader, Matrix3::Zero()));
  EXPECT_LT(f.Pose().y, -0.15);
  EXPECT_NEAR(f.Pose().theta, 0.0, 0.03);
  // Bearing and relative heading both off by +0.1: the follower is turned
  // 0.1 rad right where it stands (truth (0, 0, -0.1)), so theta falls.
  LocalizationFilter g;
  g.Reset(believed, Diag(0.3, 0.2));
  z.heading += 0.1;
  ASSERT_TRUE(g.Update(z, {}, leader, Matrix3::Zero()));
  EXPECT_LT(g.Pose().theta, -0.07);
  EXPECT_NEAR(g.Pose().y, 0.0, 0.05);
}

TEST(LocalizationFilterTest, AnUncertainLeaderWeighsLess) {
  const sim::Pose2 believed{0, 0, 0};
  const sim::Pose2 leader{3, 0, 0};
  sim::FiducialDetection z = Observe({0, 0.2, 0}, {}, leader);  // truth 0.2 m to the left
  LocalizationFilter sure, unsure;
  sure.Reset(believed, Diag(0.2, 0.05));
  unsure.Reset(believed, Diag(0.2, 0.05));
  ASSERT_TRUE(sure.Update(z, {}, leader, Diag(0.01, 0.005)));
  ASSERT_TRUE(unsure.Update(z, {}, leader, Diag(0.5, 0.2)));
  EXPECT_GT(sure.Pose().y, 0.1);
  EXPECT_LT(unsure.Pose().y, sure.Pose().y);
  EXPECT_GT(unsure.PositionTrace(), sure.PositionTrace());
}

TEST(LocalizationFilterTest, RepeatedDetectionsDoNotAverageTheTeammatesErrorAway) {
  // A hundred detections of a leader known to 0.1 m: the follower's
  // position is no better known than the leader's (U6); without the floor
  // the trace would fall toward the fiducial's own noise.
  const sim::Pose2 truth{1.0, 1.5, 0.4};
  LocalizationFilter f;
  f.Reset(truth, Diag(0.5, 0.2));
  const Matrix3 leader = Diag(0.1, 0.001);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(f.Update(Observe(truth, kMount, kLeader), kMount, kLeader, leader));
  EXPECT_GT(f.Covariance()(0, 0), 0.9 * 0.1 * 0.1);
  EXPECT_GT(f.Covariance()(1, 1), 0.9 * 0.1 * 0.1);
  EXPECT_LT(f.PositionTrace(), 2.0 * 2 * 0.1 * 0.1);
}

TEST(LocalizationFilterTest, OdometryCovarianceFollowsTheDeviceNoise) {
  const OdometryNoise noise{0.1, 0.2};
  const Matrix3 q = OdometryCovariance({0.5, 0, 0.25}, 0.0, noise);
  EXPECT_NEAR(q(0, 0), std::pow(0.1 * 0.5, 2), 1e-12);
  EXPECT_NEAR(q(1, 1), std::pow(kLateralSlipPerMetre * 0.5, 2), 1e-12);
  EXPECT_NEAR(q(2, 2), std::pow(0.2 * 0.25 + kHeadingSlipPerMetre * 0.5, 2), 1e-12);
  // Reversing: the along-track axis is the increment's, still body x.
  const Matrix3 back = OdometryCovariance({-0.5, 0, 0}, 0.0, noise);
  EXPECT_NEAR(back(0, 0), q(0, 0), 1e-12);
  EXPECT_NEAR(back(0, 1), 0.0, 1e-12);
}

}  // namespace
}  // namespace coalesce::behaviors
