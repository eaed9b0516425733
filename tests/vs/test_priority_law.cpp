#include <vistask/vs/priority_law.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "random_matrices.hpp"

using namespace vistask::vs;
using vistask::vs::test::random_matrix;
using vistask::vs::test::random_vector;

namespace {

vpMatrix stacked(const vpMatrix& a, const vpMatrix& b) {
  vpMatrix out(a.getRows() + b.getRows(), a.getCols());
  for (unsigned i = 0; i < out.getRows(); ++i)
    for (unsigned j = 0; j < a.getCols(); ++j)
      out[i][j] = i < a.getRows() ? a[i][j] : b[i - a.getRows()][j];
  return out;
}

vpColVector segment(const vpColVector& v, unsigned first, unsigned count) {
  vpColVector out(count);
  for (unsigned i = 0; i < count; ++i) out[i] = v[first + i];
  return out;
}

// The law's identities are checked without its speed bound (tested on its own below).
UvsParams unbounded() {
  UvsParams p;
  p.max_speed = std::numeric_limits<double>::infinity();
  return p;
}

UvsParams undamped(double lambda) {
  UvsParams p = unbounded();
  p.lambda = lambda;
  p.singular_threshold = p.singular_floor;
  return p;
}

}  // namespace

TEST(PriorityLaw, OneLevelIsThePseudoInverseLaw) {
  std::mt19937 rng(3);
  const vpMatrix J = random_matrix(10, 7, rng, 50.0);
  const vpColVector e = random_vector(10, rng, 5.0);
  UvsResult r;
  PriorityLaw(undamped(0.8)).compute(J, e, vpColVector(), {{0, 10, 0}}, r);
  ASSERT_TRUE(r.ok());
  const vpColVector expected = -0.8 * (J.pseudoInverse(1e-12) * e);
  EXPECT_LT((r.qdot - expected).frobeniusNorm(), 1e-10 * expected.frobeniusNorm());
}

TEST(PriorityLaw, TheSecondLevelActsOnlyInTheFirstsNullSpace) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const vpMatrix J1 = random_matrix(4, 7, rng, 100.0), J2 = random_matrix(7, 7, rng, 1.0);
    const vpMatrix J = stacked(J1, J2);
    const vpColVector e = random_vector(11, rng, 3.0);
    UvsResult both, first;
    const PriorityLaw law(unbounded());  // default damping schedule
    law.compute(J, e, vpColVector(), {{0, 4, 4}, {4, 7, 7}}, both);
    law.compute(J1, segment(e, 0, 4), vpColVector(), {{0, 4, 4}}, first);
    ASSERT_TRUE(both.ok() && first.ok());
    // The primary rows see exactly what they see alone.
    EXPECT_LT(vpColVector(J1 * (both.qdot - first.qdot)).infinityNorm(),
              1e-9 * vpColVector(J1 * first.qdot).infinityNorm());
    // The secondary gets the least-squares best within that null-space (damped: the
    // default schedule is off for these well-conditioned levels), so the remaining error
    // rate of level 2 is orthogonal to what its free directions can do.
    vpMatrix I;
    I.eye(7);
    const vpMatrix N = I - J1.pseudoInverse(1e-12) * J1;
    const vpColVector residual = J2 * both.qdot - (-law.params().lambda * segment(e, 4, 7));
    EXPECT_LT(vpColVector((J2 * N).transpose() * residual).infinityNorm(),
              1e-8 * (1.0 + residual.infinityNorm()));
  }
}

TEST(PriorityLaw, ThreeLevelsAndTheFeedForward) {
  std::mt19937 rng(9);
  const vpMatrix J1 = random_matrix(2, 6, rng, 10.0), J2 = random_matrix(2, 6, rng, 10.0),
                 J3 = random_matrix(6, 6, rng);
  const vpMatrix J = stacked(stacked(J1, J2), J3);
  const vpColVector e = random_vector(10, rng), de_dt = random_vector(10, rng, 4.0);
  UvsResult r;
  PriorityLaw(undamped(1.5)).compute(J, e, de_dt, {{0, 2, 2}, {2, 2, 2}, {4, 6, 6}}, r);
  ASSERT_TRUE(r.ok());
  // Levels 1 and 2 are fully achievable (2 + 2 <= 6): each gets its rate −λ e − ∂e/∂t.
  for (unsigned i = 0; i < 4; ++i) {
    double rate = 0.0;
    for (unsigned j = 0; j < 6; ++j) rate += J[i][j] * r.qdot[j];
    EXPECT_NEAR(rate, -1.5 * e[i] - de_dt[i], 1e-9) << "row " << i;
  }
}

TEST(PriorityLaw, SingularPrimaryAndBadInputGiveZero) {
  std::mt19937 rng(2);
  UvsResult r;
  const PriorityLaw law;
  law.compute(vpMatrix(4, 6), random_vector(4, rng), vpColVector(), {{0, 4, 0}}, r);
  EXPECT_TRUE(r.singular());
  EXPECT_EQ(r.qdot.frobeniusNorm(), 0.0);
  const vpMatrix J = random_matrix(6, 6, rng);
  law.compute(J, random_vector(6, rng), vpColVector(), {{0, 4, 0}}, r);  // levels miss rows 4, 5
  EXPECT_EQ(r.status, UvsStatus::InvalidInput);
  law.compute(J, random_vector(6, rng), vpColVector(), {{0, 4, 0}, {4, 0, 0}, {4, 2, 0}},
              r);  // an empty level
  EXPECT_EQ(r.status, UvsStatus::InvalidInput);
  vpColVector bad = random_vector(6, rng);
  bad[3] = NAN;
  law.compute(J, bad, vpColVector(), {{0, 6, 0}}, r);
  EXPECT_EQ(r.status, UvsStatus::InvalidInput);
  EXPECT_EQ(r.qdot.frobeniusNorm(), 0.0);
  // A lower level left nothing to act on is skipped, not an error.
  const vpMatrix J9 = stacked(J, random_matrix(3, 6, rng));
  const vpColVector e9 = random_vector(9, rng);
  UvsResult alone;
  law.compute(J9, e9, vpColVector(), {{0, 6, 6}, {6, 3, 3}}, r);
  law.compute(J, segment(e9, 0, 6), vpColVector(), {{0, 6, 6}}, alone);
  ASSERT_TRUE(r.ok());
  EXPECT_LT((r.qdot - alone.qdot).frobeniusNorm(), 1e-12 * alone.qdot.frobeniusNorm());
}

TEST(PriorityLaw, TheDefaultSpeedBoundHoldsOnTheWholePrioritisedCommand) {
  std::mt19937 rng(9);
  const vpMatrix J = random_matrix(5, 7, rng, 0.5);
  const vpColVector e = random_vector(5, rng, 2000.0);
  UvsResult r, raw;
  PriorityLaw().compute(J, e, vpColVector(), {{0, 3, 0}, {3, 2, 0}}, r);
  PriorityLaw(unbounded()).compute(J, e, vpColVector(), {{0, 3, 0}, {3, 2, 0}}, raw);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(raw.ok());
  EXPECT_GT(raw.qdot.infinityNorm(), 10.0);
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.qdot.infinityNorm(), 1.0, 1e-12);
  const double s = raw.qdot.infinityNorm();
  EXPECT_LT((raw.qdot - s * r.qdot).frobeniusNorm(), 1e-9 * raw.qdot.frobeniusNorm());
}
