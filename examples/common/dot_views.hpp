#pragma once
//! \file dot_views.hpp
//! Tracked dots into a camera's view. perception::DotTracker gives named image points and
//! does not know tasks::Views; this adapter sits above both modules.

#include <vistask/perception/dot_tracker.hpp>
#include <vistask/tasks/views.hpp>

namespace vistask::examples {

//! Sets the cog of each tracked dot under its name in `view` and erases the lost ones, so
//! that a stale position never survives.
inline void fill_view(const perception::TrackResult& result, tasks::CameraView& view) {
  for (const std::string& name : result.lost) view.erase(name);
  for (const auto& [name, p_px] : result.tracked) view.set(name, p_px);
}

}  // namespace vistask::examples
