#pragma once
//! \file dof_selection.hpp
//! The degrees of freedom of the command a term may use: joints for a joint-velocity
//! robot, twist components (vx, vy, vz, wx, wy, wz) for a twist-commanded one. The other
//! directions are left to another controller (hybrid vision/force control): a task whose
//! terms select only translations commands exactly zero rotation.

#include <cstdint>
#include <initializer_list>
#include <string>

namespace vistask::tasks {

class DofSelection {
 public:
  //! Every degree of freedom (the default).
  DofSelection() = default;
  //! The listed indices; throws vistask::Error when the list is empty or an index is 64 or
  //! more.
  static DofSelection only(std::initializer_list<unsigned> dofs);
  //! Twist components 0..2 (vx, vy, vz).
  static DofSelection translations() { return only({0, 1, 2}); }
  //! Twist components 3..5 (wx, wy, wz).
  static DofSelection rotations() { return only({3, 4, 5}); }

  //! True when every degree of freedom is selected.
  bool all() const { return all_; }
  //! True when index i may be used.
  bool selects(unsigned i) const { return all_ || (i < 64 && ((mask_ >> i) & 1u) != 0); }
  //! The highest selected index plus one (0 for all()).
  unsigned extent() const;
  //! "all" or "{0, 1, 2}".
  std::string describe() const;
  friend bool operator==(const DofSelection& a, const DofSelection& b) {
    return a.all_ == b.all_ && a.mask_ == b.mask_;
  }
  friend bool operator!=(const DofSelection& a, const DofSelection& b) { return !(a == b); }

 private:
  bool all_{true};
  std::uint64_t mask_{0};
};

}  // namespace vistask::tasks
