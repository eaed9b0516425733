#include <vistask/tasks/joint.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>
#include <vistask/tasks/testing.hpp>

#include "task_test_helpers.hpp"

using namespace vistask::tasks;
using namespace vistask::tasks::test;
// gtest has its own ::testing, which `using namespace` would make ambiguous.
namespace vt = vistask::tasks::testing;

namespace {

// A WAM-like 7-joint configuration and its limits [rad].
const vpColVector kHome = vec({0.0, -0.5, 0.2, 1.6, 0.0, 0.3, -0.1});
const vpColVector kMin = vec({-2.6, -2.0, -2.8, -0.9, -4.8, -1.6, -2.2});
const vpColVector kMax = vec({2.6, 2.0, 2.8, 3.1, 1.3, 1.6, 2.2});

}  // namespace

TEST(Posture, ErrorIsTheOffsetFromTheDesiredConfiguration) {
  const Posture all(kHome);
  EXPECT_EQ(all.space(), Space::Joint);
  EXPECT_EQ(all.unit(), Unit::Radian);
  EXPECT_EQ(all.rows(), 7u);
  EXPECT_EQ(all.constrained_dof(1), 7u);
  EXPECT_TRUE(all.features().empty());
  const Views views;
  double e[7];
  ASSERT_TRUE(all.evaluate(ctx_q(views, kHome), e).ok());
  for (double x : e) EXPECT_EQ(x, 0.0);
  vpColVector q = kHome;
  q[3] += 0.25;
  q[6] -= 0.5;
  ASSERT_TRUE(all.evaluate(ctx_q(views, q), e).ok());
  for (unsigned i = 0; i < 7; ++i) EXPECT_NEAR(e[i], q[i] - kHome[i], 1e-15);

  // A selection with weights: rows in the order given.
  const Posture some(kHome, {6, 3}, {2.0, 0.5});
  EXPECT_EQ(some.rows(), 2u);
  EXPECT_EQ(some.name(), "posture((0, -0.5, 0.2, 1.6, 0, 0.3, -0.1), joints {6, 3})");
  double s[2];
  ASSERT_TRUE(some.evaluate(ctx_q(views, q), s).ok());
  EXPECT_NEAR(s[0], 2.0 * -0.5, 1e-15);
  EXPECT_NEAR(s[1], 0.5 * 0.25, 1e-15);
  double J[2 * 7];
  ASSERT_TRUE(some.joint_jacobian(ctx_q(views, q), J).ok());
  for (unsigned i = 0; i < 2; ++i)
    for (unsigned j = 0; j < 7; ++j)
      EXPECT_EQ(J[7 * i + j], (i == 0 && j == 6) ? 2.0 : (i == 1 && j == 3) ? 0.5 : 0.0);
}

TEST(Posture, JacobianPassesTheChecker) {
  const Views views(1);
  vpColVector q = kHome;
  q[1] = 0.7;
  const Posture term(kHome, {0, 1, 5}, {1.0, 3.0, 0.25});
  const Posture equal(kHome, {0, 1, 5}, {1.0, 3.0, 0.25});
  const Posture different(kHome, {0, 1, 5});
  vt::CheckOptions options;
  options.equal = &equal;
  options.different = &different;
  const vt::CheckReport r = vt::check_primitive(term, views, q, options);
  EXPECT_TRUE(r.ok) << r.message();
  EXPECT_LT(r.worst_relative_error, 1e-9);
  EXPECT_TRUE(vt::check_primitive(Posture(kHome), views, q).ok);
}

TEST(Posture, WrongReadoutsGiveStatuses) {
  const Posture term(kHome);
  const Views views;
  double e[7], J[49];
  const EvalResult short_q = term.evaluate(ctx_q(views, vec({0.0, 0.1})), e);
  EXPECT_EQ(short_q.status, EvalStatus::JointsMissing);
  EXPECT_EQ(short_q.feature, "q (size 2, expected 7)");
  EXPECT_EQ(term.joint_jacobian(ctx_q(views, vpColVector()), J).status, EvalStatus::JointsMissing);
  vpColVector q = kHome;
  q[4] = NAN;
  const EvalResult nan = term.evaluate(ctx_q(views, q), e);
  EXPECT_EQ(nan.status, EvalStatus::Degenerate);
  EXPECT_EQ(nan.feature, "q[4]");
  // A joint the term does not select may be anything.
  double s[1];
  EXPECT_TRUE(Posture(kHome, {2}).evaluate(ctx_q(views, q), s).ok());
  // Through a task: the status names the term, e is zero.
  const Task task = posture(kHome);
  vpColVector rows;
  const EvalResult r = task.evaluate(views, 0.0, vec({1.0}), rows);
  EXPECT_EQ(r.status, EvalStatus::JointsMissing);
  EXPECT_EQ(r.term, term.name());
  EXPECT_NE(r.message().find("joints missing: 'q (size 1, expected 7)'"), std::string::npos)
      << r.message();
}

TEST(Posture, ConstructionErrorsNameTheValue) {
  expect_error([] { Posture{vpColVector()}; }, "q_desired is empty");
  expect_error([] { Posture(vec({0.0, NAN, 1.0})); }, "q_desired[1] = nan");
  expect_error([] { Posture(kHome, {1, 7}); }, "joint index 7 is out of range for 7 joints");
  expect_error([] { Posture(kHome, {2, 4, 2}); }, "joint index 2 is selected twice");
  expect_error([] { Posture(kHome, {2, 4}, {1.0}); }, "1 weights for 2 selected joints");
  expect_error([] { Posture(kHome, {2, 4}, {1.0, -0.5}); }, "weight -0.5 of joint 4");
  expect_error([] { Posture(kHome, {}, std::vector<double>(7, INFINITY)); },
               "weight inf of joint 0");
}

TEST(JointCentring, NormalisedOffsetFromTheRangeCentre) {
  const JointCentring term(kMin, kMax);
  EXPECT_EQ(term.rows(), 7u);
  EXPECT_EQ(term.unit(), Unit::Radian);
  const Views views;
  double e[7];
  ASSERT_TRUE(term.evaluate(ctx_q(views, kMin), e).ok());
  for (double x : e) EXPECT_NEAR(x, -1.0, 1e-15);
  ASSERT_TRUE(term.evaluate(ctx_q(views, kMax), e).ok());
  for (double x : e) EXPECT_NEAR(x, 1.0, 1e-15);
  ASSERT_TRUE(term.evaluate(ctx_q(views, 0.5 * (kMin + kMax)), e).ok());
  for (double x : e) EXPECT_NEAR(x, 0.0, 1e-15);
  // A quarter of the way from the lower limit: -0.5, whatever the range.
  ASSERT_TRUE(term.evaluate(ctx_q(views, 0.75 * kMin + 0.25 * kMax), e).ok());
  for (double x : e) EXPECT_NEAR(x, -0.5, 1e-15);
  // A selection.
  const JointCentring wrist(kMin, kMax, {4, 5, 6});
  EXPECT_EQ(wrist.rows(), 3u);
  EXPECT_EQ(wrist.constrained_dof(1), 3u);
  double w[3];
  ASSERT_TRUE(wrist.evaluate(ctx_q(views, kHome), w).ok());
  EXPECT_NEAR(w[0], (0.0 - (-1.75)) / 3.05, 1e-15);
  EXPECT_NEAR(w[1], 0.3 / 1.6, 1e-15);
  EXPECT_NEAR(w[2], -0.1 / 2.2, 1e-15);
}

TEST(JointCentring, JacobianPassesTheChecker) {
  const Views views(1);
  const JointCentring term(kMin, kMax, {6, 0, 3});
  const JointCentring equal(kMin, kMax, {6, 0, 3});
  const JointCentring different(kMin, kMax, {0, 3, 6});
  vt::CheckOptions options;
  options.equal = &equal;
  options.different = &different;
  const vt::CheckReport r = vt::check_primitive(term, views, kHome, options);
  EXPECT_TRUE(r.ok) << r.message();
  EXPECT_LT(r.worst_relative_error, 1e-9);
  const Views none;
  double e[3];
  EXPECT_EQ(term.evaluate(ctx_q(none, vec({0.0})), e).status, EvalStatus::JointsMissing);
}

TEST(JointCentring, ConstructionErrorsNameTheValue) {
  expect_error(
      [] {
        JointCentring(vec({0.0, 1.0}), vec({1.0}));
      },
      "q_min has 2 joints but q_max has 1");
  expect_error(
      [] {
        JointCentring(vec({0.0, 1.0}), vec({1.0, 1.0}));
      },
      "joint 1 has q_max = 1 not above q_min = 1");
  expect_error([] { JointCentring(vec({0.0, -INFINITY}), vec({1.0, 1.0})); }, "q_min[1] = -inf");
  expect_error([] { JointCentring(vpColVector(), vpColVector()); }, "q_min is empty");
  expect_error([] { JointCentring(kMin, kMax, {9}); }, "joint index 9 is out of range");
}

TEST(JointTerms, RankAndRowsInATask) {
  // Joint rows are counted once, not per camera, and give one rank per selected joint.
  const Task task = posture(kHome, {0, 1}) && joint_centring(kMin, kMax, {5});
  EXPECT_EQ(task.rows(3), 3u);
  EXPECT_EQ(task.rank(0, 3, 7), 3u);
  const std::vector<RowInfo> rows = task.row_info(2);
  ASSERT_EQ(rows.size(), 3u);
  for (const RowInfo& r : rows) {
    EXPECT_EQ(r.camera, RowInfo::kNoCamera);
    EXPECT_EQ(r.unit, Unit::Radian);
  }
  EXPECT_TRUE(task == (posture(kHome, {0, 1}) && joint_centring(kMin, kMax, {5})));
  EXPECT_FALSE(task == (posture(kHome, {0, 1}, {1.0, 2.0}) && joint_centring(kMin, kMax, {5})));
  const Views views(2);
  vpColVector e;
  ASSERT_TRUE(task.evaluate(views, 0.0, kMax, e).ok());
  EXPECT_NEAR(e[0], kMax[0] - kHome[0], 1e-15);
  EXPECT_NEAR(e[1], kMax[1] - kHome[1], 1e-15);
  EXPECT_NEAR(e[2], 1.0, 1e-15);
}
