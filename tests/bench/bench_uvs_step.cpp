//! \file bench_uvs_step.cpp
//! One uncalibrated servo step — a Broyden update of Ĵ (thesis eq. 3.5) and the damped UVS
//! law (thesis eq. 3.4) — for 12x7 and 16x7 Jacobians, side by side with ViSP's calibrated
//! vpServo::computeControlLaw on 8 point features (16x6, EYEINHAND_CAMERA, current
//! interaction matrix). Goal: <= 2 us per UVS step. Run:
//!   ./bench_uvs_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include <vistask/vs/broyden.hpp>
#include <vistask/vs/command.hpp>
#include <vistask/vs/uvs_law.hpp>

namespace {

constexpr int kCycle = 64;  // distinct (Δq, Δe, e) samples replayed in turn

// A seeded random visual-motor map J, a perturbed starting estimate, and samples
// Δe = J Δq + noise, e, as seen along a servo run.
struct Problem {
  vpMatrix J, J0;
  std::vector<vpColVector> dq, de, e;
  Problem(unsigned m, unsigned n) : J(m, n), J0(m, n) {
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    for (unsigned i = 0; i < m; ++i)
      for (unsigned j = 0; j < n; ++j) {
        J[i][j] = 300.0 * g(rng);
        J0[i][j] = J[i][j] * (1.0 + 0.1 * g(rng));
      }
    for (int k = 0; k < kCycle; ++k) {
      vpColVector q(n), s(m);
      for (unsigned j = 0; j < n; ++j) q[j] = 0.01 * g(rng);
      vpColVector d = J * q;
      for (unsigned i = 0; i < m; ++i) {
        d[i] += 0.05 * g(rng);
        s[i] = 20.0 * g(rng);
      }
      dq.push_back(q);
      de.push_back(d);
      e.push_back(s);
    }
  }
};

void BM_UvsStep(benchmark::State& state) {
  const Problem p(static_cast<unsigned>(state.range(0)), static_cast<unsigned>(state.range(1)));
  vistask::vs::BroydenEstimator broyden;
  broyden.reset(p.J0);
  const vistask::vs::UvsLaw law;
  const vistask::vs::CommandLimits limits{vpColVector(p.J.getCols(), 1.0), {}, {}};
  const vpColVector no_joints;
  vistask::vs::UvsResult out;
  int k = 0;
  for (auto _ : state) {
    broyden.update(p.dq[k], p.de[k]);
    law.compute(broyden.jacobian(), p.e[k], 0, out);
    vistask::vs::shape_command(out.qdot, no_joints, 0.04, limits);
    benchmark::DoNotOptimize(out.qdot.data);
    k = (k + 1) % kCycle;
  }
  state.SetLabel(std::to_string(state.range(0)) + "x" + std::to_string(state.range(1)));
}
BENCHMARK(BM_UvsStep)->Args({12, 7})->Args({16, 7});

// The same step with the task's rank 6 on a rank-6 Jacobian, as a 6-DOF task gives the
// 7-joint WAM (the eigen-decomposition path of the law).
void BM_UvsStepRank6(benchmark::State& state) {
  const unsigned m = static_cast<unsigned>(state.range(0)), n = 7;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  vpMatrix A(m, 6), B(6, n);
  for (unsigned i = 0; i < m; ++i)
    for (unsigned j = 0; j < 6; ++j) A[i][j] = 20.0 * g(rng);
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < n; ++j) B[i][j] = g(rng);
  const vpMatrix J = A * B;
  std::vector<vpColVector> dq, de, e;
  for (int k = 0; k < kCycle; ++k) {
    vpColVector q(n), s(m);
    for (unsigned j = 0; j < n; ++j) q[j] = 0.01 * g(rng);
    for (unsigned i = 0; i < m; ++i) s[i] = 20.0 * g(rng);
    dq.push_back(q);
    de.push_back(J * q);
    e.push_back(s);
  }
  vistask::vs::BroydenEstimator broyden;
  broyden.reset(J, 6);
  const vistask::vs::UvsLaw law;
  const vistask::vs::CommandLimits limits{vpColVector(n, 1.0), {}, {}};
  const vpColVector no_joints;
  vistask::vs::UvsResult out;
  int k = 0;
  for (auto _ : state) {
    broyden.update(dq[k], de[k]);
    law.compute(broyden.jacobian(), e[k], 6, out);
    vistask::vs::shape_command(out.qdot, no_joints, 0.04, limits);
    benchmark::DoNotOptimize(out.qdot.data);
    k = (k + 1) % kCycle;
  }
  state.SetLabel(std::to_string(m) + "x7 rank 6");
}
BENCHMARK(BM_UvsStepRank6)->Arg(12)->Arg(16);

void BM_BroydenUpdate(benchmark::State& state) {
  const Problem p(static_cast<unsigned>(state.range(0)), static_cast<unsigned>(state.range(1)));
  vistask::vs::BroydenEstimator broyden;
  broyden.reset(p.J0);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(broyden.update(p.dq[k], p.de[k]));
    k = (k + 1) % kCycle;
  }
}
BENCHMARK(BM_BroydenUpdate)->Args({12, 7})->Args({16, 7});

void BM_UvsLaw(benchmark::State& state) {
  const Problem p(static_cast<unsigned>(state.range(0)), static_cast<unsigned>(state.range(1)));
  const vistask::vs::UvsLaw law;
  vistask::vs::UvsResult out;
  int k = 0;
  for (auto _ : state) {
    law.compute(p.J0, p.e[k], 0, out);
    benchmark::DoNotOptimize(out.qdot.data);
    k = (k + 1) % kCycle;
  }
}
BENCHMARK(BM_UvsLaw)->Args({12, 7})->Args({16, 7});

// Reference: the undamped law through ViSP's SVD pseudo-inverse.
void BM_PseudoInverseLaw(benchmark::State& state) {
  const Problem p(static_cast<unsigned>(state.range(0)), static_cast<unsigned>(state.range(1)));
  int k = 0;
  for (auto _ : state) {
    vpColVector qdot = -0.5 * (p.J0.pseudoInverse() * p.e[k]);
    benchmark::DoNotOptimize(qdot.data);
    k = (k + 1) % kCycle;
  }
}
BENCHMARK(BM_PseudoInverseLaw)->Args({12, 7})->Args({16, 7});

// ViSP's calibrated IBVS on 8 points (16x6), current features nudged every iteration.
void BM_VpServoComputeControlLaw(benchmark::State& state) {
  const vpHomogeneousMatrix cMo(0.05, -0.03, 0.6, vpMath::rad(5), vpMath::rad(-3), vpMath::rad(10));
  const vpHomogeneousMatrix cdMo(0.0, 0.0, 0.5, 0.0, 0.0, 0.0);
  std::vector<vpPoint> points;
  for (int i = 0; i < 8; ++i) {
    const double a = vpMath::rad(45.0 * i);
    points.emplace_back(0.1 * std::cos(a), 0.1 * std::sin(a), (i % 2) * 0.02);
  }
  std::vector<vpFeaturePoint> s(8), sd(8);
  std::vector<double> x0(8), y0(8);
  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(0.5);
  for (int i = 0; i < 8; ++i) {
    points[i].track(cdMo);
    vpFeatureBuilder::create(sd[i], points[i]);
    points[i].track(cMo);
    vpFeatureBuilder::create(s[i], points[i]);
    x0[i] = s[i].get_x();
    y0[i] = s[i].get_y();
    task.addFeature(s[i], sd[i]);
  }
  int k = 0;
  for (auto _ : state) {
    const double d = 1e-4 * ((k & 7) - 3.5);
    for (int i = 0; i < 8; ++i) {
      s[i].set_x(x0[i] + d);
      s[i].set_y(y0[i] - d);
    }
    vpColVector v = task.computeControlLaw();
    benchmark::DoNotOptimize(v.data);
    ++k;
  }
}
BENCHMARK(BM_VpServoComputeControlLaw);

}  // namespace

BENCHMARK_MAIN();
