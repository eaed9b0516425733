#pragma once
//! \file arms/arm_models.hpp
//! Kinematic models of the arms vistask simulates, from published parameters.

#include <memory>

#include <vistask/robots/arms/dh_kinematics.hpp>
#include <vistask/robots/arms/viper850_kinematics.hpp>

namespace vistask::robots {

//! Barrett WAM, 7 DOF, from Barrett's WAM Arm User's Manual (D1001): e is the tool plate.
DhKinematics barrett_wam();

//! Kinova JACO2 6 DOF curved wrist (j2n6s300, 60 deg wrist bends) from Kinova's DH
//! parameter document; q are Kinova's actuator angles, e is the end-effector frame of
//! that document.
DhKinematics kinova_jaco();

//! Adept Viper 850 through ViSP's model.
std::shared_ptr<const ArmKinematics> viper850();

}  // namespace vistask::robots
