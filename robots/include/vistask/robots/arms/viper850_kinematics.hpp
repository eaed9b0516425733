#pragma once
//! \file arms/viper850_kinematics.hpp
//! The Adept Viper 850 arm, through ViSP's vpViper850 model.

#include <string>

#include <visp3/robot/vpViper850.h>

#include <vistask/robots/arms/kinematics.hpp>

namespace vistask::robots {

//! ViSP's vpViper850 model (flange frame e at the tool changer, default tool) behind the
//! ArmKinematics interface; joint limits from the model.
class Viper850Kinematics : public ArmKinematics {
 public:
  //! \param qdot_max joint speed limit applied to every joint [rad/s]; throws
  //! vistask::Error when not positive.
  explicit Viper850Kinematics(double qdot_max = 2.0);

  std::string name() const override { return "viper850"; }
  unsigned dof() const override { return 6; }
  //! vpViper850::get_fMe.
  vpHomogeneousMatrix fMe(const vpColVector& q) const override;
  //! vpViper850::get_eJe rotated into f: fJe = [fRe 0; 0 fRe] eJe.
  vpMatrix fJe(const vpColVector& q) const override;
  vpColVector q_min() const override { return model_.getJointMin(); }
  vpColVector q_max() const override { return model_.getJointMax(); }
  vpColVector qdot_max() const override { return qdot_max_; }

  //! The underlying ViSP model.
  const vpViper850& model() const { return model_; }

 private:
  vpViper850 model_;
  vpColVector qdot_max_;
};

}  // namespace vistask::robots
