#include "eva/log/trajectory_differentiator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eva/common/error.h"

namespace eva {
namespace {

Trajectory Sampled(const std::vector<double>& times,
                   const std::function<Eigen::Vector3d(double)>& p) {
  Trajectory t;
  for (double s : times) {
    TrajectorySample sample;
    sample.t_s = s;
    sample.position_m = p(s);
    t.samples.push_back(sample);
  }
  return t;
}

TEST(TrajectoryDifferentiator, ExactOnQuadraticMotionWithIrregularStamps) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.002, 0.02);
  std::vector<double> times = {10.0};
  for (int i = 0; i < 300; ++i) times.push_back(times.back() + gap(rng));
  const auto p = [](double t) {
    return Eigen::Vector3d(1.0 + 2.0 * t - 0.5 * t * t, -3.0 * t, 0.25 * t * t);
  };
  Trajectory t = Sampled(times, p);
  DifferentiateTrajectory(&t);
  EXPECT_EQ(t.velocity_source, "derived");
  for (const auto& s : t.samples) {
    const Eigen::Vector3d v(2.0 - s.t_s, -3.0, 0.5 * s.t_s);
    EXPECT_LT((s.velocity_mps - v).norm(), 1e-6);
    EXPECT_LT((s.acceleration_mps2 - Eigen::Vector3d(-1.0, 0.0, 0.5)).norm(), 1e-4);
  }
}

TEST(TrajectoryDifferentiator, SmoothsNoiseOnACircle) {
  std::vector<double> times;
  for (int i = 0; i < 1000; ++i) times.push_back(0.005 * i);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.001);
  Trajectory t = Sampled(times, [&](double s) {
    return Eigen::Vector3d(std::cos(s) + noise(rng), std::sin(s) + noise(rng), 0.0);
  });
  DifferentiateTrajectory(&t);
  double worst = 0.0;
  for (size_t i = 20; i + 20 < t.size(); ++i) {
    const double s = t.samples[i].t_s;
    worst = std::max(
        worst, (t.samples[i].velocity_mps - Eigen::Vector3d(-std::sin(s), std::cos(s), 0)).norm());
  }
  // Raw central differences would have errors of about 0.001 * sqrt(2) / 0.01 = 0.14 m/s.
  EXPECT_LT(worst, 0.05);
}

TEST(TrajectoryDifferentiator, KeepsLoggedFieldsAndRejectsTooFewSamples) {
  Trajectory t = Sampled({0, 1, 2, 3, 4, 5}, [](double s) { return Eigen::Vector3d(s, 0, 0); });
  t.has_velocity = true;
  t.velocity_source = "logged";
  t.samples[2].velocity_mps = {7, 7, 7};
  DifferentiateTrajectory(&t);
  EXPECT_EQ(t.samples[2].velocity_mps, Eigen::Vector3d(7, 7, 7));
  EXPECT_EQ(t.acceleration_source, "derived");
  Trajectory short_one = Sampled({0, 1}, [](double s) { return Eigen::Vector3d(s, 0, 0); });
  EXPECT_THROW(DifferentiateTrajectory(&short_one), Error);
  DifferentiatorOptions bad;
  bad.min_samples = 2;
  EXPECT_THROW(DifferentiateTrajectory(&t, bad), Error);
}

// Quadratic motion whose positions jump at two breaks (an estimator's
// resets, at the first sample after each jump): with the breaks, the fit
// stays on either side and is exact everywhere; without them, the
// derivatives spike there.
TEST(TrajectoryDifferentiator, NoWindowReachesAcrossABreak) {
  std::vector<double> times;
  for (int i = 0; i < 200; ++i) times.push_back(0.01 * i);
  const double first_jump_s = 0.5, second_jump_s = 1.2, third_s = 1.22;
  const auto p = [&](double t) {
    Eigen::Vector3d q(1.0 + 2.0 * t - 0.5 * t * t, -3.0 * t, 0.25 * t * t);
    if (t >= first_jump_s) q += Eigen::Vector3d(0.3, -0.2, 0.0);
    if (t >= second_jump_s) q += Eigen::Vector3d(0.0, 0.0, -0.1);
    return q;
  };
  const auto exact = [](const TrajectorySample& s) {
    return Eigen::Vector3d(2.0 - s.t_s, -3.0, 0.5 * s.t_s);
  };
  Trajectory broken = Sampled(times, p), plain = broken;
  DifferentiateTrajectory(&broken, {}, {second_jump_s, first_jump_s});
  DifferentiateTrajectory(&plain);
  double plain_worst_mps = 0.0;
  for (size_t i = 0; i < times.size(); ++i) {
    const TrajectorySample& s = broken.samples[i];
    EXPECT_LT((s.velocity_mps - exact(s)).norm(), 1e-6) << s.t_s;
    EXPECT_LT((s.acceleration_mps2 - Eigen::Vector3d(-1.0, 0.0, 0.5)).norm(), 1e-4) << s.t_s;
    plain_worst_mps = std::max(plain_worst_mps, (plain.samples[i].velocity_mps - exact(s)).norm());
  }
  EXPECT_GT(plain_worst_mps, 1.0);
  // A piece of two samples (breaks at 1.20 and 1.22 s): fitted across, as
  // without breaks (the jump at 1.2 s is then in its window).
  Trajectory short_piece = Sampled(times, p);
  DifferentiateTrajectory(&short_piece, {}, {first_jump_s, second_jump_s, third_s});
  for (size_t i = 0; i < times.size(); ++i) {
    const bool in_short_piece = times[i] >= second_jump_s - 1e-9 && times[i] < third_s - 1e-9;
    if (in_short_piece) {
      EXPECT_EQ(short_piece.samples[i].velocity_mps, plain.samples[i].velocity_mps) << times[i];
    } else {
      EXPECT_LT((short_piece.samples[i].velocity_mps - exact(short_piece.samples[i])).norm(), 1e-6)
          << times[i];
    }
  }
}

}  // namespace
}  // namespace eva
