#include <vistask/vs/stage.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

using namespace vistask::tasks;
using vistask::vs::Sequence;
using vistask::vs::Stage;

TEST(Sequence, StagesKeepOrderAndTolerances) {
  Sequence s;
  s.then({"approach", point_to_point("p1", "p5_pre"), 2.0, 200})
      .then({"grasp", point_to_point("p1", "p5"), 0.5, 300});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "approach");
  EXPECT_DOUBLE_EQ(s[0].tolerance_px, 2.0);
  EXPECT_EQ(s[1].max_iterations, 300u);
  EXPECT_EQ(s.decidability(), Decidability::Projective);
  s.then({"align", parallel_lines("a", "b", "c", "d"), 1.0, 10});
  EXPECT_EQ(s.decidability(), Decidability::Affine);
}

TEST(Sequence, BadStagesAreRejectedByName) {
  Sequence s;
  try {
    s.then({"approach", point_to_point("a", "b"), -1.0, 10});
    FAIL() << "expected vistask::Error";
  } catch (const vistask::Error& e) {
    EXPECT_NE(std::string(e.what()).find("approach"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.then({"empty", Task(), 1.0, 10}), vistask::Error);
  EXPECT_THROW(s.then({"zero", point_to_point("a", "b"), 1.0, 0}), vistask::Error);
  EXPECT_EQ(s.size(), 0u);
}

TEST(Sequence, ValidateNamesStageAndFeature) {
  const Sequence s({{"approach", point_to_point("p1", "p5_pre"), 1.0, 10},
                    {"grasp", point_to_point("p1", "p5"), 1.0, 10}});
  try {
    s.validate({"p1", "p5_pre"});
    FAIL() << "expected vistask::Error";
  } catch (const vistask::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("grasp"), std::string::npos) << what;
    EXPECT_NE(what.find("'p5'"), std::string::npos) << what;
  }
}

namespace {

// A Cartesian term in metres, written as a user would: the height of a measured pose.
class Height final : public Primitive {
 public:
  std::string name() const override { return "height(wMe)"; }
  Space space() const override { return Space::Cartesian; }
  Unit unit() const override { return Unit::Metre; }
  std::size_t rows() const override { return 1; }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override {
    const vpHomogeneousMatrix* wMe = ctx.views.pose("wMe");
    if (!wMe) return EvalResult::with(EvalStatus::PoseMissing, "wMe");
    e[0] = (*wMe)[2][3] - 0.5;
    return {};
  }
};

}  // namespace

TEST(Stage, RowsOfAUnitWithoutToleranceAreRefusedByName) {
  Stage stage{"lift", point_to_point("a", "b") && Task(std::make_shared<Height>()), 1.0, 10};
  try {
    stage.validate();
    FAIL() << "expected vistask::Error";
  } catch (const vistask::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("lift"), std::string::npos) << what;
    EXPECT_NE(what.find("height(wMe)"), std::string::npos) << what;
    EXPECT_NE(what.find("tolerance_m"), std::string::npos) << what;
  }
  stage.tolerance_m = 1e-3;
  EXPECT_NO_THROW(stage.validate());
  EXPECT_EQ(stage.tolerance(Unit::Metre), 1e-3);
  EXPECT_FALSE(stage.tolerance(Unit::Newton).has_value());
  stage.tolerance_m = -1.0;
  EXPECT_THROW(stage.validate(), vistask::Error);
}

TEST(Stage, BadLevelsTimesGuardsAndGainsAreRefused) {
  const Task two = point_to_point("a", "b") >> point_to_point("c", "d");
  Stage stage{"s", two, 1.0, 10};
  stage.converge_levels = 3;
  EXPECT_THROW(stage.validate(), vistask::Error);
  stage.converge_levels = 2;
  EXPECT_NO_THROW(stage.validate());
  stage.max_time = 0.0;
  EXPECT_THROW(stage.validate(), vistask::Error);
  stage.max_time.reset();
  stage.guards.push_back({"empty", {}});
  EXPECT_THROW(stage.validate(), vistask::Error);
  stage.guards.clear();
  stage.settings.gain = NAN;
  EXPECT_THROW(stage.validate(), vistask::Error);
}
