#pragma once
//! \file unit.hpp
//! The physical unit of a task's error rows. Convergence is judged per unit: pixels are
//! never added to metres.

#include <array>
#include <cstddef>
#include <string>

namespace vistask::tasks {

enum class Unit {
  Pixel,   //!< image rows [px]
  Metre,   //!< positions [m]
  Radian,  //!< angles and joint values [rad]
  Newton,  //!< forces [N]
};

//! The number of units, for arrays indexed by Unit.
inline constexpr std::size_t kUnitCount = 4;

//! "px", "m", "rad", "N".
std::string to_string(Unit u);

//! A value per unit, e.g. the RMS of the rows of each unit or a tolerance per unit.
template <class T>
struct PerUnit {
  std::array<T, kUnitCount> values{};
  T& operator[](Unit u) { return values[static_cast<std::size_t>(u)]; }
  const T& operator[](Unit u) const { return values[static_cast<std::size_t>(u)]; }
};

}  // namespace vistask::tasks
