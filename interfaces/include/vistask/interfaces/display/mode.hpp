#pragma once
//! \file display/mode.hpp
//! The display interface's modes, its levels of autonomy (thesis §5.2.1), and their cycle.
//!
//! The cycle order, which the thesis leaves unstated (§5.2.2.1: "by clicking on it, the
//! modes can be cycled"), is chosen from its design notes: the minimalistic object modes
//! first (1D list, then 2D click: the default is the one needing the least input), then
//! the fall-backs for what detection misses (General Pick, then General Place, which
//! follows a pick), then the Compliant tasks; after Compliant the cycle wraps to 1D list.

#include <string>
#include <vector>

namespace vistask::interfaces::display {

enum class Mode {
  List,          //!< 1D list: a trigger steps through the objects, then the approaches
  Click,         //!< 2D image plane: a click snaps to the nearest object centroid in 3D
  GeneralPick,   //!< a click gives a 3D point above the plane; a step-through trajectory
  GeneralPlace,  //!< the same, for putting a held object down
  Compliant,     //!< select a handle or a lid, then pull/push or rotate compliantly
};

//! "1D list", "2D click", "general pick", "general place", "compliant": the mode label.
const char* to_string(Mode mode);
//! "list", "click", "pick", "place", "compliant": the prefix of the mode's state names
//! ("click/idle", "pick/paused", ...).
const char* state_prefix(Mode mode);

//! The default cycle (see the file comment).
std::vector<Mode> default_mode_cycle();

}  // namespace vistask::interfaces::display
