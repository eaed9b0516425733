// Simulation speed of the dynamic arms (robots/dynamics), in simulated seconds per second of
// CPU time: the WAM with the pen pressing a plane, and a cylinder, under torque control at
// 1 kHz, the wrist sensor read every step; the same arm behind its vpRobot joint-velocity drive (25
// Hz commands, 1 kHz inner loop); and, beside them, the kinematic WAM stepped at 1 kHz and at 25
// Hz. One iteration is one simulated second; sim_s_per_cpu_s is simulated seconds per second of CPU
// time (one thread).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include <vistask/robots/arms/arm_models.hpp>
#include <vistask/robots/arms/simulated_arm.hpp>
#include <vistask/robots/dynamics/dynamic_arm.hpp>
#include <vistask/robots/dynamics/dynamic_joint_drive.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/dynamics/joint_control.hpp>
#include <vistask/robots/dynamics/tool_model.hpp>

using namespace vistask::robots;

namespace {

vpColVector wam_pose() {
  vpColVector q(7, 0.0);
  q[1] = 0.5, q[3] = 1.8, q[5] = 0.8;  // the tool pointing down at 0.56 m
  return q;
}

// One step of the press: 4 N into the plane along its normal -z_f, joint damping (light on
// the wrist: an explicit damping b needs b dt / I < 2 on each joint's inertia I).
void press_step(DynamicArm& arm, benchmark::State* state) {
  static const vpColVector damping = [] {
    vpColVector d(7);
    const double b[] = {2.0, 2.0, 1.0, 1.0, 0.2, 0.2, 0.05};
    for (unsigned j = 0; j < 7; ++j) d[j] = b[j];
    return d;
  }();
  vpColVector F(6, 0.0);
  F[2] = -4.0;
  vpColVector tau = gravity_compensation(arm) + arm.fJt().t() * F;
  const vpColVector qd = arm.qdot();
  for (unsigned j = 0; j < 7; ++j) tau[j] -= damping[j] * qd[j];
  arm.set_torque(tau);
  arm.step();
  const vpColVector w = arm.sensor_wrench_e();
  if (state) benchmark::DoNotOptimize(w.data);
}

// The timed press on a surface whose top is at height `top_z` under the pen, after 0.3 s to
// land.
void time_press(benchmark::State& state, DynamicWorld& world, DynamicArm& arm, double top_z) {
  for (int k = 0; k < 300; ++k) press_step(arm, nullptr);
  double steps = 0, touching = 0;
  for (auto _ : state)
    for (int k = 0; k < 1000; ++k) {
      press_step(arm, &state);
      steps += 1;
      touching += world.contacts().empty() ? 0 : 1;
    }
  // The share of steps with the pen on the surface (a pressed rigid contact chatters).
  state.counters["in_contact"] = touching / steps;
  state.counters["sensor_fz_N"] = arm.sensor_wrench_e()[2];
  state.counters["tip_above_mm"] = 1e3 * (arm.fMt()[2][3] - top_z);
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_DynamicWamPressingPlane(benchmark::State& state) {
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), wam_pose());
  arm.attach_tool(pen_tool());
  // The plane 2 mm below the pen's tip, level.
  const vpTranslationVector tip = arm.fMt().getTranslationVector();
  world.add_plane("table", vpHomogeneousMatrix(tip[0], tip[1], tip[2] - 0.002, 0, 0, 0), 1, 1);
  time_press(state, world, arm, tip[2] - 0.002);
}
BENCHMARK(BM_DynamicWamPressingPlane)->Unit(benchmark::kMillisecond);

// The same press on a level cylinder (radius 6 cm, its axis along x_f), its top line 2 mm
// below the pen's tip.
void BM_DynamicWamPressingCylinder(benchmark::State& state) {
  DynamicWorld world;
  DynamicArm arm(world, barrett_wam_dynamics(), wam_pose());
  arm.attach_tool(pen_tool());
  const vpTranslationVector tip = arm.fMt().getTranslationVector();
  const double r = 0.06;
  world.add_cylinder(
      "bottle", vpHomogeneousMatrix(tip[0], tip[1], tip[2] - 0.002 - r, 0, M_PI / 2, 0), r, 0.3);
  time_press(state, world, arm, tip[2] - 0.002);
}
BENCHMARK(BM_DynamicWamPressingCylinder)->Unit(benchmark::kMillisecond);

void BM_DynamicWamInFreeSpace(benchmark::State& state) {
  DynamicArm arm(barrett_wam_dynamics(), {}, wam_pose());
  arm.attach_tool(pen_tool());
  for (auto _ : state)
    for (int k = 0; k < 1000; ++k) press_step(arm, &state);
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DynamicWamInFreeSpace)->Unit(benchmark::kMillisecond);

// The vpRobot path: 25 joint-velocity commands per second, each followed by the 1 kHz
// computed-torque loop on the dynamic arm.
void BM_DynamicWamVelocityDrive(benchmark::State& state) {
  auto drive = std::make_shared<DynamicJointDrive>(barrett_wam_dynamics());
  SimulatedArm robot(std::make_shared<const DhKinematics>(barrett_wam()), vpHomogeneousMatrix(),
                     0.04);
  robot.set_joint_drive(drive);
  robot.setPosition(vpRobot::JOINT_STATE, wam_pose());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpColVector qdot(7, 0.0);
  double sign = 1.0;
  for (auto _ : state) {
    for (int k = 0; k < 25; ++k) {
      qdot[0] = 0.05 * sign;
      robot.setVelocity(vpRobot::JOINT_STATE, qdot);
    }
    sign = -sign;
  }
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DynamicWamVelocityDrive)->Unit(benchmark::kMillisecond);

// The kinematic arm, integrating joint velocities, at 1 kHz and at the servo's 25 Hz.
void BM_KinematicWam(benchmark::State& state) {
  const int rate = static_cast<int>(state.range(0));
  SimulatedArm robot(std::make_shared<const DhKinematics>(barrett_wam()), vpHomogeneousMatrix(),
                     1.0 / rate);
  robot.setPosition(vpRobot::JOINT_STATE, wam_pose());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpColVector qdot(7, 0.0);
  double sign = 1.0;
  for (auto _ : state) {
    for (int k = 0; k < rate; ++k) {
      qdot[0] = 0.05 * sign;
      robot.setVelocity(vpRobot::JOINT_STATE, qdot);
    }
    sign = -sign;
  }
  state.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_KinematicWam)->Arg(1000)->Arg(25)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
