// Arm models from URDF files (robots/dynamics/urdf_model): the committed files are what
// to_urdf writes of the code-built models, they load back to the same dynamics, DART's own
// URDF loader reads them (and a URDF that is not in DH form) as load_urdf_model does, and
// every malformed file gives an Error naming the file.
#include <vistask/robots/dynamics/urdf_model.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>
#include "../support/error_of.hpp"

#include <vistask/core/error.hpp>
#include <vistask/robots/dynamics/dynamic_arm.hpp>

#include "kinematics_check.hpp"

using namespace vistask::robots;
using ::testing::HasSubstr;
using vistask::robots::testing::max_abs_diff;
using vistask::robots::testing::random_q;

namespace {

namespace fs = std::filesystem;

struct Arm {
  const char* file;
  ArmDynamicsModel (*model)();
};
const Arm kArms[] = {{"barrett_wam.urdf", barrett_wam_dynamics},
                     {"kinova_jaco.urdf", kinova_jaco_dynamics},
                     {"viper850.urdf", viper850_dynamics}};

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch directory of this test, removed at its end.
class UrdfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("vistask_urdf_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

// Joint-space quantities of two arms at seeded states: M(q), g(q), h(q, qd), fMe, fJe.
void expect_same_dynamics(const ArmDynamicsModel& a, const ArmDynamicsModel& b,
                          const std::string& what, unsigned seed) {
  DynamicArm arm_a(a), arm_b(b);
  ASSERT_EQ(arm_a.dof(), arm_b.dof()) << what;
  EXPECT_LT(max_abs_diff(a.kinematics.q_min(), b.kinematics.q_min()), 1e-11) << what;
  EXPECT_LT(max_abs_diff(a.kinematics.q_max(), b.kinematics.q_max()), 1e-11) << what;
  EXPECT_LT(max_abs_diff(a.kinematics.qdot_max(), b.kinematics.qdot_max()), 1e-11) << what;
  EXPECT_LT(max_abs_diff(a.tau_max, b.tau_max), 1e-11) << what;
  EXPECT_LT(max_abs_diff(a.viscous_friction, b.viscous_friction), 1e-11) << what;
  EXPECT_LT(max_abs_diff(a.coulomb_friction, b.coulomb_friction), 1e-11) << what;
  EXPECT_NEAR(a.total_mass(), b.total_mass(), 1e-11) << what;
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 8; ++trial) {
    const vpColVector q = random_q(a.kinematics, rng);
    vpColVector qd(a.kinematics.dof());
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    for (unsigned j = 0; j < qd.size(); ++j) qd[j] = v(rng);
    arm_a.set_state(q, qd);
    arm_b.set_state(q, qd);
    const std::string at = what + " trial " + std::to_string(trial);
    EXPECT_LT(max_abs_diff(arm_a.mass_matrix(), arm_b.mass_matrix()), 1e-9) << at;
    EXPECT_LT(max_abs_diff(arm_a.gravity_torque(), arm_b.gravity_torque()), 1e-9) << at;
    EXPECT_LT(max_abs_diff(arm_a.bias_torque(), arm_b.bias_torque()), 1e-9) << at;
    EXPECT_LT(max_abs_diff(arm_a.fMe(), arm_b.fMe()), 1e-9) << at;
    EXPECT_LT(max_abs_diff(arm_a.fJe(), arm_b.fJe()), 1e-9) << at;
    EXPECT_LT(max_abs_diff(a.kinematics.fMe(q), b.kinematics.fMe(q)), 1e-9) << at;
  }
}

// The same file read by DART's URDF loader (the fixed base welded to the world; links
// without <inertial> of 1e-20 kg, DART's nearest to the massless frames load_urdf_model
// reads them as) against load_urdf_model.
void expect_dart_reads_it_alike(const std::string& path, const std::string& ee_link, unsigned seed,
                                double kinematics_tol = 1e-9, double dynamics_tol = 1e-9) {
  dart::utils::DartLoader::Options options;
  options.mDefaultRootJointType = dart::utils::DartLoader::RootJointType::FIXED;
  options.mDefaultInertia =
      dart::dynamics::Inertia(1e-20, Eigen::Vector3d::Zero(), 1e-20 * Eigen::Matrix3d::Identity());
  dart::utils::DartLoader loader(options);
  const dart::dynamics::SkeletonPtr skel =
      loader.parseSkeleton(dart::common::Uri::createFromPath(path));
  ASSERT_TRUE(skel) << path;
  skel->setGravity(Eigen::Vector3d(0, 0, -9.81));
  const ArmDynamicsModel model = load_urdf_model(path);
  DynamicArm arm(model);
  ASSERT_EQ(skel->getNumDofs(), arm.dof()) << path;
  const dart::dynamics::BodyNode* ee = skel->getBodyNode(ee_link);
  ASSERT_NE(ee, nullptr) << ee_link;
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 8; ++trial) {
    const vpColVector q = random_q(model.kinematics, rng);
    Eigen::VectorXd qe(q.size()), qde(q.size());
    vpColVector qd(q.size());
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    for (unsigned j = 0; j < q.size(); ++j) {
      qe[j] = q[j];
      qd[j] = qde[j] = v(rng);
    }
    skel->setPositions(qe);
    skel->setVelocities(qde);
    arm.set_state(q, qd);
    const std::string at = path + " trial " + std::to_string(trial);
    const vpMatrix M = arm.mass_matrix();
    const vpColVector g = arm.gravity_torque(), h = arm.bias_torque();
    double dM = 0, dg = 0, dh = 0;
    for (unsigned r = 0; r < arm.dof(); ++r) {
      for (unsigned c = 0; c < arm.dof(); ++c)
        dM = std::max(dM, std::abs(M[r][c] - skel->getMassMatrix()(r, c)));
      dg = std::max(dg, std::abs(g[r] - skel->getGravityForces()[r]));
      dh = std::max(dh, std::abs(h[r] - skel->getCoriolisAndGravityForces()[r]));
    }
    EXPECT_LT(dM, dynamics_tol) << at;
    EXPECT_LT(dg, dynamics_tol) << at;
    EXPECT_LT(dh, dynamics_tol) << at;
    const Eigen::Isometry3d T = ee->getWorldTransform();
    const vpHomogeneousMatrix fMe = arm.fMe();
    double dT = 0;
    for (unsigned r = 0; r < 3; ++r)
      for (unsigned c = 0; c < 4; ++c) dT = std::max(dT, std::abs(fMe[r][c] - T.matrix()(r, c)));
    EXPECT_LT(dT, kinematics_tol) << at;
  }
  for (unsigned j = 0; j < arm.dof(); ++j) {
    const dart::dynamics::DegreeOfFreedom* dof = skel->getDof(j);
    EXPECT_DOUBLE_EQ(dof->getPositionLowerLimit(), model.kinematics.q_min()[j]) << j;
    EXPECT_DOUBLE_EQ(dof->getPositionUpperLimit(), model.kinematics.q_max()[j]) << j;
    EXPECT_DOUBLE_EQ(dof->getForceUpperLimit(), model.tau_max[j]) << j;
    EXPECT_DOUBLE_EQ(dof->getDampingCoefficient(), model.viscous_friction[j]) << j;
    EXPECT_DOUBLE_EQ(dof->getCoulombFriction(), model.coulomb_friction[j]) << j;
  }
}

using vistask::test::error_of;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos)
    ADD_FAILURE() << "the template has no \"" << from << "\"";
  else
    text.replace(at, from.size(), to);
  return text;
}

// The line of the first occurrence of `needle` (1-based).
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// A small arm that is not in DH form: joint origins off the axes' common normals, axes
// along x, y and a slanted one, parallel, intersecting and collinear consecutive axes,
// inertial frames turned against their links, and fixed links with masses (a sensor on
// link a, a camera on link b, a tool on link e) to be lumped into the moving bodies.
const char* kGeneralArm = R"(<?xml version="1.0"?>
<robot name="general">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.5 -0.2 0.8" rpy="0.1 0.2 -0.3"/>
  </joint>
  <link name="base">
    <inertial>
      <mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="ja" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0.1 0.05 0.3" rpy="0.2 -0.1 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2.5" effort="40" velocity="1.5"/>
    <dynamics damping="0.3" friction="0.2"/>
  </joint>
  <link name="a">
    <inertial>
      <origin xyz="0.02 0.1 -0.03" rpy="0.4 0.1 -0.2"/>
      <mass value="2.5"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.02" iyz="0.0015" izz="0.025"/>
    </inertial>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="a"/>
    <child link="sensor"/>
    <origin xyz="0 0.1 0.1" rpy="0 0.5 0"/>
  </joint>
  <link name="sensor">
    <inertial>
      <origin xyz="0.01 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/>
    </inertial>
  </link>
  <joint name="jb" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.05 0.25 0.02" rpy="0 0 0.4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="2"/>
  </joint>
  <link name="b">
    <inertial>
      <origin xyz="0.1 0.1 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="b"/>
    <child link="camera"/>
    <origin xyz="0 0.05 0.08" rpy="1.2 0 0"/>
  </joint>
  <link name="camera">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="jc" type="revolute">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="0.03 0.2 0.1"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="2"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="c">
    <inertial>
      <origin xyz="0.05 0.08 0.01"/>
      <mass value="1.1"/>
      <inertia ixx="0.006" ixy="0.0005" ixz="0" iyy="0.004" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <joint name="jd" type="revolute">
    <parent link="c"/>
    <child link="d"/>
    <origin xyz="0.05 0 0" rpy="0 0 0.7"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <link name="d">
    <inertial>
      <origin xyz="0 0.03 0.05"/>
      <mass value="0.7"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="je" type="revolute">
    <parent link="d"/>
    <child link="e"/>
    <origin xyz="0.06 0 0.08"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-3" upper="3" effort="5" velocity="3"/>
  </joint>
  <link name="e">
    <inertial>
      <origin xyz="0.01 -0.02 0.03" rpy="0.3 0.3 0.3"/>
      <mass value="0.3"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="e"/>
    <child link="tool"/>
    <origin xyz="0.02 0.01 0.12" rpy="0.1 -0.4 0.2"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 -0.03"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
</robot>
)";

// The template of the malformed files: two revolute joints, valid as it stands.
const char* kTwoJoints = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.2" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
</robot>
)";

}  // namespace

TEST(UrdfModel, CommittedFilesAreTheGeneratedOnes) {
  // The generated text is also written to the build tree, to be copied over the committed
  // file when a model changes on purpose.
  const fs::path out = fs::path(VISTASK_TEST_BINARY_DIR) / "urdf_generated";
  fs::create_directories(out);
  for (const Arm& a : kArms) {
    const std::string generated = to_urdf(a.model());
    std::ofstream(out / a.file, std::ios::binary) << generated;
    const fs::path committed = fs::path(VISTASK_URDF_MODELS_DIR) / a.file;
    EXPECT_EQ(read_text(committed), generated)
        << committed << " is not to_urdf of its code-built model; if the model changed on "
        << "purpose, cp " << (out / a.file) << " " << committed;
  }
}

TEST(UrdfModel, ModelDirectoryHoldsTheThreeArms) {
  for (const Arm& a : kArms)
    EXPECT_TRUE(fs::is_regular_file(fs::path(urdf_model_directory()) / a.file)) << a.file;
}

TEST(UrdfModel, CommittedFilesLoadAsTheCodeBuiltModels) {
  unsigned seed = 1;
  for (const Arm& a : kArms) {
    const std::string path = urdf_model_directory() + "/" + a.file;
    const ArmDynamicsModel loaded = load_urdf_model(path);
    const ArmDynamicsModel built = a.model();
    EXPECT_EQ(loaded.kinematics.name(), built.kinematics.name());
    EXPECT_EQ(loaded.source, "URDF file " + path);
    expect_same_dynamics(loaded, built, a.file, seed++);
  }
}

TEST(UrdfModel, DartsUrdfLoaderReadsTheCommittedFilesAlike) {
  unsigned seed = 10;
  for (const Arm& a : kArms)
    expect_dart_reads_it_alike(urdf_model_directory() + "/" + a.file, "ee", seed++);
}

TEST_F(UrdfFiles, AChainNotInDhFormLoadsAsDartReadsIt) {
  const std::string path = write("general.urdf", kGeneralArm);
  const ArmDynamicsModel m = load_urdf_model(path);
  EXPECT_EQ(m.kinematics.dof(), 5u);
  // The fixed base's 5 kg does not move; the sensor, camera and tool are lumped.
  EXPECT_NEAR(m.total_mass(), 2.5 + 0.4 + 1.8 + 0.25 + 1.1 + 0.7 + 0.3 + 0.2, 1e-12);
  EXPECT_NEAR(m.links[0].mass, 2.9, 1e-12);
  EXPECT_NEAR(m.links[4].mass, 0.5, 1e-12);
  expect_dart_reads_it_alike(path, "tool", 20);
  // Its URDF, written in DH form and read again, is the same arm.
  const std::string again = write("general_dh.urdf", to_urdf(m));
  expect_same_dynamics(load_urdf_model(again), m, "general round trip", 21);
}

TEST_F(UrdfFiles, NearlyParallelAxesLoadAsDartReadsThem) {
  // Axes 2 and 3 (0.2 m apart) turned w apart, as rounded text makes them. Above the
  // parallel tolerance their common normal, the DH frame and the link's centre of mass in
  // it are some 0.2 / w m away: the kinematics stay exact, M(q) loses about
  // m (0.2 / w)^2 1e-16 (the header's figures). Below it the axes are taken as parallel:
  // off by w, about w m at the tool.
  const std::string general = kGeneralArm;
  const std::string axis = "<axis xyz=\"-1 0 0\"/>";
  const std::string far = write("w1e-3.urdf", replaced(general, axis, "<axis xyz=\"-1 1e-3 0\"/>"));
  expect_dart_reads_it_alike(far, "tool", 22);
  const std::string farther =
      write("w1e-5.urdf", replaced(general, axis, "<axis xyz=\"-1 1e-5 0\"/>"));
  expect_dart_reads_it_alike(farther, "tool", 23, 1e-9, 1e-6);
  const std::string parallel =
      write("w1e-7.urdf", replaced(general, axis, "<axis xyz=\"-1 1e-7 0\"/>"));
  expect_dart_reads_it_alike(parallel, "tool", 24, 1e-6, 1e-6);
  // A tolerance of 1e-4 takes the 1e-5 pair as parallel too: the tool is then off by
  // more than rounding, and by less than 1e-5 rad at the arm's reach (under 3 m).
  UrdfLoadOptions coarse;
  coarse.parallel_tolerance = 1e-4;
  const ArmDynamicsModel exact = load_urdf_model(farther),
                         approx = load_urdf_model(farther, coarse);
  std::mt19937 rng(25);
  double worst = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const vpColVector q = random_q(exact.kinematics, rng);
    worst = std::max(worst, max_abs_diff(exact.kinematics.fMe(q), approx.kinematics.fMe(q)));
  }
  EXPECT_GT(worst, 1e-8);
  EXPECT_LT(worst, 3e-5);
  coarse.parallel_tolerance = -1.0;
  EXPECT_THAT(
      error_of([&] { load_urdf_model(farther, coarse); }),
      HasSubstr("UrdfLoadOptions::parallel_tolerance must be in [1e-12, 0.1) rad (got -1)"));
}

TEST_F(UrdfFiles, EndEffectorLinkOption) {
  const std::string path = write("general.urdf", kGeneralArm);
  UrdfLoadOptions options;
  options.end_effector_link = "e";
  const ArmDynamicsModel at_e = load_urdf_model(path, options);
  const ArmDynamicsModel at_tool = load_urdf_model(path);
  // e and tool differ by the tool mount, at every q.
  // URDF's rpy="r p y" is Rz(y) Ry(p) Rx(r): vpRzyxVector(y, p, r).
  const vpHomogeneousMatrix eMtool(vpTranslationVector(0.02, 0.01, 0.12),
                                   vpRotationMatrix(vpRzyxVector(0.2, -0.4, 0.1)));
  std::mt19937 rng(30);
  for (int trial = 0; trial < 5; ++trial) {
    const vpColVector q = random_q(at_e.kinematics, rng);
    EXPECT_LT(max_abs_diff(at_e.kinematics.fMe(q) * eMtool, at_tool.kinematics.fMe(q)), 1e-12);
  }
  options.end_effector_link = "camera";
  EXPECT_THAT(error_of([&] { load_urdf_model(path, options); }),
              HasSubstr(path + ":" + std::to_string(line_of(kGeneralArm, "<link name=\"camera\"")) +
                        ": end_effector_link \"camera\" is not the last moving link \"e\""));
  options.end_effector_link = "nowhere";
  EXPECT_THAT(error_of([&] { load_urdf_model(path, options); }),
              HasSubstr(path + ": no link named \"nowhere\""));
}

TEST_F(UrdfFiles, RoundTripOfModelsWithABaseAndAToolOffset) {
  for (const Arm& a : kArms) {
    const ArmDynamicsModel built = a.model();
    const DhKinematics& k = built.kinematics;
    ArmDynamicsModel m{
        DhKinematics(k.name() + "_on_a_table", k.joints(),
                     vpHomogeneousMatrix(0.3, -0.1, 0.75, 0.2, -0.3, 1.1) * k.fM0(),
                     k.flange_Me() * vpHomogeneousMatrix(0.01, 0.02, 0.15, 0.5, 0, 0)),
        built.links,
        built.tau_max,
        built.viscous_friction,
        built.coulomb_friction,
        built.source};
    const std::string path = write(std::string("table_") + a.file, to_urdf(m));
    const ArmDynamicsModel loaded = load_urdf_model(path);
    EXPECT_EQ(loaded.kinematics.name(), m.kinematics.name());
    expect_same_dynamics(loaded, m, path, 40);
  }
}

TEST_F(UrdfFiles, TheTemplateOfTheMalformedFilesLoads) {
  const ArmDynamicsModel m = load_urdf_model(write("two.urdf", kTwoJoints));
  EXPECT_EQ(m.kinematics.dof(), 2u);
  EXPECT_NEAR(m.total_mass(), 2.3, 1e-12);
  EXPECT_DOUBLE_EQ(m.kinematics.q_min()[1], -1.0);
  EXPECT_DOUBLE_EQ(m.tau_max[0], 10.0);
}

TEST_F(UrdfFiles, AMissingFileIsNamed) {
  const std::string path = (dir_ / "absent.urdf").string();
  EXPECT_THAT(error_of([&] { load_urdf_model(path); }), HasSubstr(path + ": no such file"));
  EXPECT_THAT(error_of([&] { load_urdf_model(dir_.string()); }),
              HasSubstr(dir_.string() + ": is a directory"));
}

TEST_F(UrdfFiles, TextThatIsNotXmlIsNamedWithItsLine) {
  const std::string junk = write("junk.urdf", "solid cube\n  facet normal 0 0 1 <\n");
  EXPECT_THAT(error_of([&] { load_urdf_model(junk); }),
              HasSubstr(junk + ":2: not a well-formed XML file"));
  const std::string text = kTwoJoints;
  const std::string cut = write("cut.urdf", text.substr(0, text.find("  <link name=\"l2\">")));
  EXPECT_THAT(error_of([&] { load_urdf_model(cut); }), HasSubstr(cut + ":"));
  EXPECT_THAT(error_of([&] { load_urdf_model(cut); }), HasSubstr("not a well-formed XML file"));
  const std::string empty = write("empty.urdf", "");
  EXPECT_THAT(error_of([&] { load_urdf_model(empty); }), HasSubstr(empty + ":"));
}

TEST_F(UrdfFiles, NoRobotElementIsNamed) {
  const std::string path =
      write("sdf.urdf", "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n</sdf>\n");
  EXPECT_THAT(error_of([&] { load_urdf_model(path); }),
              HasSubstr(path + ":2: no <robot> element (the root element is <sdf>)"));
  const std::string no_joint =
      write("lonely.urdf", "<robot name=\"lonely\">\n  <link name=\"base\"/>\n</robot>\n");
  EXPECT_THAT(error_of([&] { load_urdf_model(no_joint); }),
              HasSubstr(no_joint + ":1: <robot name=\"lonely\"> has no revolute joint"));
}

TEST_F(UrdfFiles, EachMalformedElementIsNamedWithFileAndLine) {
  const std::string T = kTwoJoints;
  struct Case {
    const char* name;
    std::string text;
    std::string expected;  // after "<path>:<line>: "
    const char* line_at;   // the text whose line the message names
  };
  const std::string j2 = "<joint name=\"j2\" type=\"revolute\">";
  const std::string l2_inertial =
      "    <inertial>\n      <origin xyz=\"0.1 0 0\"/>\n      <mass value=\"0.8\"/>\n"
      "      <inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" iyy=\"0.004\" iyz=\"0\" "
      "izz=\"0.004\"/>\n    </inertial>\n";
  const std::string j2_limit = "<limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"1\"/>";
  const Case cases[] = {
      {"prismatic", replaced(T, j2, "<joint name=\"j2\" type=\"prismatic\">"),
       "joint \"j2\" is of type \"prismatic\": only revolute and fixed joints are supported",
       "<joint name=\"j2\""},
      {"continuous", replaced(T, j2, "<joint name=\"j2\" type=\"continuous\">"),
       "joint \"j2\" is of type \"continuous\" (a joint without position limits",
       "<joint name=\"j2\""},
      {"no inertial", replaced(T, l2_inertial, ""), "link \"l2\" has no <inertial>",
       "<link name=\"l2\""},
      {"zero mass", replaced(T, "<mass value=\"0.8\"/>", "<mass value=\"0\"/>"),
       "link \"l2\": mass 0 kg is not > 0", "<mass value=\"0\""},
      {"negative mass", replaced(T, "<mass value=\"0.8\"/>", "<mass value=\"-0.8\"/>"),
       "link \"l2\": mass -0.8 kg is not > 0", "<mass value=\"-0.8\""},
      {"no mass", replaced(T, "<mass value=\"0.8\"/>", ""),
       "link \"l2\"'s <inertial> has no <mass>", "<inertial>\n      <origin xyz=\"0.1 0 0\""},
      {"not positive definite",
       replaced(T, "ixx=\"0.002\" ixy=\"0\"", "ixx=\"0.002\" ixy=\"0.01\""),
       "link \"l2\": inertia is not positive definite", "ixx=\"0.002\""},
      {"triangle inequality",
       replaced(T, "iyy=\"0.004\" iyz=\"0\" izz=\"0.004\"", "iyy=\"0.004\" iyz=\"0\" izz=\"0.04\""),
       "link \"l2\": principal moments 0.002, 0.004, 0.04 kg m^2 violate the triangle inequality",
       "<link name=\"l2\""},
      {"no limit", replaced(T, j2_limit, ""), "joint \"j2\" has no <limit>", "<joint name=\"j2\""},
      {"no effort", replaced(T, j2_limit, "<limit lower=\"-1\" upper=\"1\" velocity=\"1\"/>"),
       "joint \"j2\": <limit> has no effort attribute", "<limit lower=\"-1\""},
      {"empty range",
       replaced(T, j2_limit, "<limit lower=\"1\" upper=\"1\" effort=\"5\" velocity=\"1\"/>"),
       "joint \"j2\": <limit> lower 1 rad is not below upper 1 rad", "<limit lower=\"1\""},
      {"bad number", replaced(T, "<origin xyz=\"0 0 0.2\"", "<origin xyz=\"0 0 0.2m\""),
       "joint \"j2\": <origin xyz=\"0 0 0.2m\"> is not 3 finite numbers",
       "<origin xyz=\"0 0 0.2m\""},
      {"unknown link", replaced(T, "<parent link=\"l1\"/>", "<parent link=\"l0\"/>"),
       "joint \"j2\": its parent link \"l0\" is not defined", "<parent link=\"l0\""},
      {"mimic", replaced(T, j2_limit, j2_limit + "\n    <mimic joint=\"j1\"/>"),
       "joint \"j2\" mimics another joint", "<mimic"},
      {"two parents",
       replaced(T, "</robot>",
                "  <joint name=\"j3\" type=\"fixed\">\n    <parent link=\"base\"/>\n"
                "    <child link=\"l2\"/>\n  </joint>\n</robot>"),
       "link \"l2\" is the child of two joints, \"j2\" and \"j3\"", "<joint name=\"j3\""},
      {"two roots", replaced(T, "</robot>", "  <link name=\"stray\"/>\n</robot>"),
       "two root links, \"base\" (line 3) and \"stray\" (line 32)", nullptr},
      {"branch",
       replaced(T, "</robot>",
                "  <joint name=\"finger\" type=\"revolute\">\n    <parent link=\"l1\"/>\n"
                "    <child link=\"f\"/>\n    " +
                    j2_limit +
                    "\n  </joint>\n"
                    "  <link name=\"f\"/>\n</robot>"),
       "the movable joints branch at link \"l1\" (joints \"j2\" and \"finger\")",
       "<joint name=\"finger\""},
  };
  for (const Case& c : cases) {
    const std::string path = write(std::string(c.name) + ".urdf", c.text);
    const std::string message = error_of([&] { load_urdf_model(path); });
    EXPECT_THAT(message, HasSubstr(path + ":")) << c.name;
    EXPECT_THAT(message, HasSubstr(c.expected)) << c.name;
    if (c.line_at) {
      EXPECT_THAT(message, HasSubstr(path + ":" + std::to_string(line_of(c.text, c.line_at)) +
                                     ": " + c.expected.substr(0, 6)))
          << c.name;
    }
  }
}
