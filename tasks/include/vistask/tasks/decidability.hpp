#pragma once
//! \file decidability.hpp
//! The camera calibration a task needs so that its satisfaction in two views implies its
//! satisfaction in 3D (Hespanha et al., Dodds et al.; thesis §3.1.1.2).

#include <string>

namespace vistask::tasks {

//! Ordered from weakest to strongest requirement.
enum class Decidability {
  Projective,  //!< decidable with uncalibrated (projectively known) cameras: point-to-point,
               //!< point-to-line, collinearity
  Affine,      //!< needs affine calibration: parallelism
  Euclidean,   //!< needs full (metric) calibration: distances, angles
};

//! "projective", "affine" or "euclidean".
std::string to_string(Decidability d);

//! The stronger of two requirements.
inline Decidability strongest(Decidability a, Decidability b) {
  return a < b ? b : a;
}

}  // namespace vistask::tasks
