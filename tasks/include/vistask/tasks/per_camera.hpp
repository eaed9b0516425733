#pragma once
//! \file per_camera.hpp
//! A constant of a task given for the cameras of a rig: one value shared by every camera, or
//! one value per camera, with cameras where it is not defined (a path clicked in one view
//! only). Used by the primitives whose targets are image shapes (PointOnConic,
//! PointToPolyline).

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

//! T has describe() (a short text) and operator==.
template <class T>
class PerCamera {
 public:
  //! The same value in every camera.
  explicit PerCamera(T shared) : shared_(true), values_{std::move(shared)} {}
  //! One value per camera, std::nullopt where there is none. `owner` names the primitive and
  //! `what` the value in the messages ("point_to_polyline(p)", "polyline"). Throws
  //! vistask::Error when the list is empty or no camera has a value.
  PerCamera(std::vector<std::optional<T>> values, const std::string& owner, const std::string& what)
      : shared_(false), values_(std::move(values)) {
    if (values_.empty()) throw Error(owner + ": the list of per-camera " + what + "s is empty");
    if (std::none_of(values_.begin(), values_.end(), [](const auto& x) { return x.has_value(); }))
      throw Error(owner + ": none of the " + std::to_string(values_.size()) + " cameras has " +
                  (std::string("aeiou").find(what[0]) != std::string::npos ? "an " : "a ") + what);
  }

  //! The value of a camera, or nullptr where there is none (cameras beyond the list too).
  const T* at(std::size_t camera) const {
    if (shared_) return &*values_[0];
    if (camera >= values_.size() || !values_[camera]) return nullptr;
    return &*values_[camera];
  }
  //! The shared value's description, or "[v0, -, v2]" with "-" where there is none.
  std::string describe() const {
    if (shared_) return values_[0]->describe();
    std::string s = "[";
    for (std::size_t c = 0; c < values_.size(); ++c) {
      if (c) s += ", ";
      s += values_[c] ? values_[c]->describe() : "-";
    }
    return s + "]";
  }
  friend bool operator==(const PerCamera& a, const PerCamera& b) {
    return a.shared_ == b.shared_ && a.values_ == b.values_;
  }

 private:
  bool shared_;
  std::vector<std::optional<T>> values_;
};

}  // namespace vistask::tasks
