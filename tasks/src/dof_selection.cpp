#include <vistask/tasks/dof_selection.hpp>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

DofSelection DofSelection::only(std::initializer_list<unsigned> dofs) {
  if (dofs.size() == 0)
    throw Error("DofSelection::only: the selection is empty, it selects no degree of freedom");
  DofSelection s;
  s.all_ = false;
  for (unsigned i : dofs) {
    if (i >= 64) throw Error("DofSelection::only: index " + std::to_string(i) + " is beyond 63");
    s.mask_ |= std::uint64_t{1} << i;
  }
  return s;
}

unsigned DofSelection::extent() const {
  if (all_) return 0;
  unsigned n = 0;
  for (unsigned i = 0; i < 64; ++i)
    if ((mask_ >> i) & 1u) n = i + 1;
  return n;
}

std::string DofSelection::describe() const {
  if (all_) return "all";
  std::string s = "{";
  for (unsigned i = 0; i < 64; ++i)
    if ((mask_ >> i) & 1u) s += (s.size() > 1 ? ", " : "") + std::to_string(i);
  return s + "}";
}

}  // namespace vistask::tasks
