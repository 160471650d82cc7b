#include "eva/sim/quadrotor_vehicle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eva/common/error.h"
#include "eva/log/trajectory.h"
#include "eva/sim/ideal_vehicle.h"

namespace eva {
namespace {

VehicleCommand Hover(const Eigen::Vector3d& p) {
  VehicleCommand c;
  c.position_m = p;
  return c;
}

TEST(QuadrotorVehicle, HoversInPlace) {
  QuadrotorVehicle q({});
  VehicleState s;
  s.position_m = {1, 2, 3};
  q.Reset(s);
  for (int i = 0; i < 500; ++i) q.Step(Hover({1, 2, 3}), 0.01);
  EXPECT_LT((q.state().position_m - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
  EXPECT_NEAR(q.state().t_s, 5.0, 1e-9);
}

// At constant velocity the position loop must balance the drag k v^2 with
// K_p e: the steady-state lag is k v^2 / K_p (closed form), with no velocity
// error and the vehicle tilted by atan(k v^2 / (m g)).
TEST(QuadrotorVehicle, SteadyStateLagEqualsDragOverGain) {
  QuadrotorOptions o;
  QuadrotorVehicle q(o);
  const double v = 2.5;
  VehicleState s;
  s.velocity_mps = {v, 0, 0};
  q.Reset(s);
  VehicleCommand c;
  c.velocity_mps = {v, 0, 0};
  double t = 0.0;
  for (int i = 0; i < 1500; ++i) {
    c.position_m = {v * t, 0, 0};
    q.Step(c, 0.01);
    t += 0.01;
  }
  c.position_m = {v * t, 0, 0};
  const double drag = o.drag_coefficient_kgpm * v * v;
  EXPECT_NEAR(c.position_m.x() - q.state().position_m.x(), drag / o.position_gain.x(), 1e-4);
  EXPECT_NEAR(q.state().velocity_mps.x(), v, 1e-4);
  EXPECT_NEAR(q.state().position_m.z(), 0.0, 1e-6);
  const Eigen::Vector3d body_z = q.state().orientation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::atan2(body_z.x(), body_z.z()), std::atan(drag / (o.mass_kg * o.gravity_mps2)),
              1e-4);
}

// RK4 at 1 ms against the same model at 0.1 ms: the fixed-step integrator
// converges (fourth order: the difference is far below the tracking error).
TEST(QuadrotorVehicle, IntegratorConvergesWithTheStep) {
  QuadrotorOptions fine;
  fine.physics_dt_s = 1e-4;
  QuadrotorVehicle a({}), b(fine);
  a.Reset({});
  b.Reset({});
  for (int i = 0; i < 200; ++i) {
    VehicleCommand c;
    const double t = 0.01 * i;
    c.position_m = {std::sin(t), 1 - std::cos(2 * t), 0.3 * t};
    c.velocity_mps = {std::cos(t), 2 * std::sin(2 * t), 0.3};
    c.acceleration_mps2 = {-std::sin(t), 4 * std::cos(2 * t), 0};
    c.yaw_rad = 0.5 * t;
    a.Step(c, 0.01);
    b.Step(c, 0.01);
  }
  EXPECT_LT((a.state().position_m - b.state().position_m).norm(), 1e-7);
  EXPECT_GT(a.state().position_m.norm(), 0.5);  // It did move.
  EXPECT_NEAR(YawOf(a.state().orientation), 0.5 * 1.99, 0.05);
}

TEST(QuadrotorVehicle, NoiseIsSeeded) {
  QuadrotorOptions o;
  o.position_noise_m = 0.05;
  o.velocity_noise_mps = 0.05;
  const auto fly = [&](uint64_t seed) {
    o.seed = seed;
    QuadrotorVehicle q(o);
    q.Reset({});
    for (int i = 0; i < 300; ++i) q.Step(Hover({0, 0, 0}), 0.01);
    return q.state().position_m;
  };
  EXPECT_EQ(fly(3), fly(3));
  EXPECT_NE(fly(3), fly(4));
  EXPECT_GT(fly(3).norm(), 1e-4);  // The noise moves it.
  EXPECT_LT(fly(3).norm(), 0.2);
}

TEST(QuadrotorVehicle, RejectsInvalidOptions) {
  QuadrotorOptions o;
  o.max_thrust_to_weight = 0.9;
  EXPECT_THROW(QuadrotorVehicle{o}, Error);
}

TEST(IdealVehicle, MovesWithTheCommandsConstantJerk) {
  IdealVehicle v;
  v.Reset({});
  VehicleCommand c;
  c.position_m = {1, 0, 0};
  c.velocity_mps = {2, 0, 0};
  c.acceleration_mps2 = {0, 1, 0};
  c.jerk_mps3 = {0, 0, 6};
  v.Step(c, 0.5);
  EXPECT_LT((v.state().position_m - Eigen::Vector3d(2.0, 0.125, 0.125)).norm(), 1e-12);
  EXPECT_LT((v.state().velocity_mps - Eigen::Vector3d(2.0, 0.5, 0.75)).norm(), 1e-12);
  EXPECT_LT((v.state().acceleration_mps2 - Eigen::Vector3d(0.0, 1.0, 3.0)).norm(), 1e-12);
}

}  // namespace
}  // namespace eva
