#include <vistask/tasks/task.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

using namespace vistask::tasks;

namespace {

vpImagePoint uv(double u, double v) {
  return vpImagePoint(v, u);
}

// Two cameras seeing a gripper (p1..p4) and a hexagon (p5, p6, h1..h4), thesis Fig. 3.7B.
Views stereo_views() {
  Views views(2);
  const double shift[2] = {0.0, -40.0};
  for (std::size_t c = 0; c < 2; ++c) {
    auto& v = views[c];
    const double s = shift[c];
    v.set("p1", uv(100 + s, 200));
    v.set("p2", uv(90 + s, 150));
    v.set("p3", uv(160 + s, 205));
    v.set("p4", uv(170 + s, 150));
    v.set("p5", uv(300 + s, 210));
    v.set("p6", uv(350 + s, 212));
    v.set("h1", uv(280 + s, 140));
    v.set("h2", uv(320 + s, 140));
    v.set("h3", uv(340 + s, 142));
    v.set("h4", uv(380 + s, 142));
  }
  return views;
}

Task hexagon_grasp() {
  return point_to_point("p1", "p5") && point_to_point("p3", "p6") &&
         point_to_line("p2", "h1", "h2") && point_to_line("p4", "h3", "h4");
}

// A user-defined primitive, written outside the library: the horizontal distance between
// two features, one row per camera, requiring full calibration.
class HorizontalGap final : public Primitive {
 public:
  HorizontalGap(std::string a, std::string b, double gap_px)
      : a_(std::move(a)), b_(std::move(b)), gap_px_(gap_px) {}
  std::string name() const override { return "horizontal_gap(" + a_ + ", " + b_ + ")"; }
  std::vector<std::string> features() const override { return {a_, b_}; }
  std::size_t rows() const override { return 1; }
  Decidability decidability() const override { return Decidability::Euclidean; }
  EvalResult evaluate(const EvalContext& ctx, double* rows) const override {
    const vpImagePoint* a = ctx.view().find(a_);
    const vpImagePoint* b = ctx.view().find(b_);
    if (!a) return EvalResult::missing(a_);
    if (!b) return EvalResult::missing(b_);
    rows[0] = (b->get_u() - a->get_u()) - gap_px_;
    return {};
  }

 private:
  std::string a_, b_;
  double gap_px_;
};

// The context of camera c of `views`, at time 0 without joints.
EvalContext at(const Views& views, std::size_t c) {
  static const vpColVector no_joints;
  return {views, c, 0.0, no_joints};
}

}  // namespace

TEST(Task, HexagonGraspStacksRowsInOrder) {
  // thesis eq. 3.8: E = (E_pp(p1,p5), E_pp(p3,p6), E_pl(p2,L1), E_pl(p4,L2)), and within
  // each primitive the left camera, then the right (eqs 3.6, 3.7).
  const Task task = hexagon_grasp();
  const Views views = stereo_views();
  ASSERT_EQ(task.rows(2), 12u);
  vpColVector e;
  ASSERT_TRUE(task.evaluate(views, e).ok());
  ASSERT_EQ(e.size(), 12u);

  for (std::size_t c = 0; c < 2; ++c) {
    double pp[2];
    ASSERT_TRUE(PointToPoint("p1", "p5").evaluate(at(views, c), pp).ok());
    EXPECT_DOUBLE_EQ(e[2 * c + 0], pp[0]);
    EXPECT_DOUBLE_EQ(e[2 * c + 1], pp[1]);
    ASSERT_TRUE(PointToPoint("p3", "p6").evaluate(at(views, c), pp).ok());
    EXPECT_DOUBLE_EQ(e[4 + 2 * c + 0], pp[0]);
    EXPECT_DOUBLE_EQ(e[4 + 2 * c + 1], pp[1]);
    double pl[1];
    ASSERT_TRUE(PointToLine("p2", "h1", "h2").evaluate(at(views, c), pl).ok());
    EXPECT_DOUBLE_EQ(e[8 + c], pl[0]);
    ASSERT_TRUE(PointToLine("p4", "h3", "h4").evaluate(at(views, c), pl).ok());
    EXPECT_DOUBLE_EQ(e[10 + c], pl[0]);
  }
  // Hand-computed: left camera p5 - p1 = (200, 10); p2 = (90,150) against v = 140 (a
  // line towards +u, d = 140 - v) is -10.
  EXPECT_DOUBLE_EQ(e[0], 200.0);
  EXPECT_DOUBLE_EQ(e[1], 10.0);
  EXPECT_NEAR(e[8], -10.0, 1e-12);
}

TEST(Task, StackingIsAssociativeAndOrdered) {
  const Task a = point_to_point("p1", "p5"), b = point_to_point("p3", "p6"),
             c = point_to_line("p2", "h1", "h2");
  vpColVector e1, e2, e3;
  const Views views = stereo_views();
  ASSERT_TRUE(((a && b) && c).evaluate(views, e1).ok());
  ASSERT_TRUE((a && (b && c)).evaluate(views, e2).ok());
  ASSERT_TRUE((b && a).evaluate(views, e3).ok());
  ASSERT_EQ(e1.size(), 10u);
  for (unsigned i = 0; i < e1.size(); ++i) EXPECT_DOUBLE_EQ(e1[i], e2[i]);
  // b && a puts b's four rows first.
  EXPECT_DOUBLE_EQ(e3[0], e1[4]);
  EXPECT_DOUBLE_EQ(e3[4], e1[0]);
  EXPECT_EQ((a && b).name(), "point_to_point(p1, p5) && point_to_point(p3, p6)");
}

TEST(Task, WeightsScaleTheirRowsOnly) {
  const Views views = stereo_views();
  vpColVector plain, weighted;
  ASSERT_TRUE(
      (point_to_point("p1", "p5") && point_to_line("p2", "h1", "h2")).evaluate(views, plain).ok());
  ASSERT_TRUE((point_to_point("p1", "p5") && point_to_line("p2", "h1", "h2").weighted(3.0))
                  .evaluate(views, weighted)
                  .ok());
  for (unsigned i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(weighted[i], plain[i]);
  for (unsigned i = 4; i < 6; ++i) EXPECT_DOUBLE_EQ(weighted[i], 3.0 * plain[i]);
  EXPECT_THROW(point_to_point("a", "b").weighted(0.0), vistask::Error);
  EXPECT_THROW(point_to_point("a", "b").weighted(NAN), vistask::Error);
}

TEST(Task, DecidabilityIsTheStrongestPartsNeed) {
  EXPECT_EQ(hexagon_grasp().decidability(), Decidability::Projective);
  EXPECT_EQ((line_to_line("a", "b", "c", "d") && point_to_point("a", "c")).decidability(),
            Decidability::Projective);
  EXPECT_EQ((hexagon_grasp() && parallel_lines("a", "b", "c", "d")).decidability(),
            Decidability::Affine);
  const Task user(std::make_shared<HorizontalGap>("p1", "p3", 60.0));
  EXPECT_EQ((parallel_lines("a", "b", "c", "d") && user).decidability(), Decidability::Euclidean);
  EXPECT_EQ(Task().decidability(), Decidability::Projective);
  EXPECT_EQ(to_string(Decidability::Affine), "affine");
}

TEST(Task, UserDefinedPrimitiveComposesWithoutLibraryChanges) {
  const Task task =
      point_to_point("p1", "p5") && Task(std::make_shared<HorizontalGap>("p1", "p3", 50.0));
  const Views views = stereo_views();
  ASSERT_EQ(task.rows(2), 6u);
  vpColVector e;
  ASSERT_TRUE(task.evaluate(views, e).ok());
  // p3.u - p1.u - 50 = 60 - 50 in both cameras.
  EXPECT_DOUBLE_EQ(e[4], 10.0);
  EXPECT_DOUBLE_EQ(e[5], 10.0);
  EXPECT_EQ(task.features(), (std::vector<std::string>{"p1", "p5", "p3"}));
}

TEST(Task, MissingFeatureGivesStatusAndZeroRows) {
  Views views = stereo_views();
  views[1].erase("h2");
  vpColVector e;
  const EvalResult r = hexagon_grasp().evaluate(views, e);
  EXPECT_EQ(r.status, EvalStatus::FeatureMissing);
  EXPECT_EQ(r.feature, "h2");
  EXPECT_EQ(r.camera, 1u);
  ASSERT_EQ(e.size(), 12u);
  for (unsigned i = 0; i < e.size(); ++i) EXPECT_EQ(e[i], 0.0);
}

TEST(Task, NonFiniteObservationIsDegenerate) {
  Views views = stereo_views();
  views[0].set("p5", uv(NAN, 3));
  vpColVector e;
  EXPECT_EQ(hexagon_grasp().evaluate(views, e).status, EvalStatus::Degenerate);
}

TEST(Task, ValidateNamesTheUnknownFeature) {
  const std::vector<std::string> known = {"p1", "p2", "p3", "p4", "p5", "p6", "h1", "h2", "h3"};
  try {
    hexagon_grasp().validate(known);
    FAIL() << "expected vistask::Error";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'h4'"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((point_to_point("p1", "p5")).validate(known));
}

TEST(Task, RowInfoFollowsRowOrder) {
  const Task task = hexagon_grasp();
  const std::vector<RowInfo> rows = task.row_info(2);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0].term, 0u);
  EXPECT_EQ(rows[0].camera, 0u);
  EXPECT_EQ(rows[0].component, 0u);
  EXPECT_EQ(rows[3].term, 0u);
  EXPECT_EQ(rows[3].camera, 1u);
  EXPECT_EQ(rows[3].component, 1u);
  EXPECT_EQ(rows[11].term, 3u);
  EXPECT_EQ(rows[11].camera, 1u);
  EXPECT_EQ(task.term_name(rows[11]), "point_to_line(p4, h3, h4)");
  for (const RowInfo& r : rows) {
    EXPECT_EQ(r.unit, Unit::Pixel);
    EXPECT_EQ(r.level, 0u);
  }
}

TEST(Task, RmsIsPerRow) {
  vpColVector e(4);
  e[0] = 3;
  e[1] = 4;
  e[2] = 0;
  e[3] = 0;
  EXPECT_DOUBLE_EQ(rms(e), 2.5);
  EXPECT_DOUBLE_EQ(rms(vpColVector()), 0.0);
}
