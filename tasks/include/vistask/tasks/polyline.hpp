#pragma once
//! \file polyline.hpp
//! An image polyline (a path clicked in the image: pixels in order) and the point-to-polyline
//! term, the signed pixel distance of a feature from the nearest segment of the path. The
//! projection also gives the foot point's progress along the path, which the path fixtures
//! use. This is the image-space form of the path constraint of thesis eq. 6.1, which takes
//! the nearest clicked sample; here the feature is projected onto the segments between the
//! samples, so that a sparse click sequence still gives a continuous error.
//!
//! Sign and gradient. The distance is positive on the left of the path direction, in (u, v)
//! coordinates, as ImageLine's. Away from the path it is the signed distance field of the
//! polyline, and its gradient with respect to the pixel is the unit vector from the foot
//! point to the pixel times the sign: the segment's unit normal (ImageLine's (a, b)) when the
//! foot lies inside a segment, and the direction from the vertex when the foot is a vertex.
//! The side at a vertex between two segments is the side of the sum of their two normals
//! (the outer side of the turn, since a pixel inside the turn projects inside a segment);
//! at the first and last points it is the side of the end segment's line, so the distance
//! changes sign across the extension of an end segment beyond the path. On the path
//! itself, where the gradient is not defined, it is the segment's normal, or at a vertex the
//! normalised sum of the two normals. Where the path comes back near itself, a pixel
//! equidistant from two non-adjacent parts of it may be on different sides of each; the
//! nearest part decides (the first in path order on a tie), and the sign changes there.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpImagePoint.h>

#include <vistask/tasks/per_camera.hpp>
#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/task.hpp>

namespace vistask::tasks {

//! Where a pixel projects onto a polyline.
struct PolylineProjection {
  //! The nearest point of the polyline (the foot of the pixel) [px].
  vpImagePoint foot_px;
  //! The segment holding the foot, from point `segment` to point `segment + 1`. When the
  //! foot is a vertex shared by two segments, the first of them (foot at its end).
  std::size_t segment{0};
  //! Where the foot lies on its segment: 0 at the segment's first point, 1 at its second.
  double segment_fraction{0.0};
  //! Arc length along the polyline from its first point to the foot [px].
  double arc_length_px{0.0};
  //! The arc length as a fraction of the polyline's length, in [0, 1].
  double progress{0.0};
  //! Signed distance of the pixel from the polyline [px], positive on the left of the path.
  double distance_px{0.0};
  //! d distance_px / d(u, v) at the pixel: a unit vector (see the file comment).
  double gradient_u{0.0};
  double gradient_v{0.0};
  //! Unit direction (du, dv) of the segment holding the foot.
  double tangent_u{0.0};
  double tangent_v{0.0};
  //! True when the foot is a vertex (the first or last point included), not inside a segment.
  bool at_vertex{false};
};

//! An oriented polyline in the image, in pixels (u right, v down), from its first point to
//! its last. A value: it compares by its points.
class ImagePolyline {
 public:
  //! Consecutive points closer than this are refused as repeated [px].
  static constexpr double kMinSegmentPx = 1e-9;

  //! The polyline through `points_px` in order. Throws vistask::Error when there are fewer
  //! than 2 points, a point is not finite, or two consecutive points coincide (closer than
  //! kMinSegmentPx), naming the point.
  explicit ImagePolyline(std::vector<vpImagePoint> points_px);

  const std::vector<vpImagePoint>& points() const { return points_; }
  std::size_t segment_count() const { return points_.size() - 1; }
  //! Total length [px].
  double length_px() const { return cumulative_px_.back(); }

  //! The projection of a pixel onto the nearest segment (the first segment in path order
  //! among equally near ones). Never throws; a non-finite pixel gives non-finite fields.
  PolylineProjection project(const vpImagePoint& p_px) const;
  //! The point of the polyline at an arc length from its first point [px], clamped to
  //! [0, length_px()].
  vpImagePoint point_at(double arc_length_px) const;

  //! "4-point path".
  std::string describe() const;

  friend bool operator==(const ImagePolyline& a, const ImagePolyline& b);
  friend bool operator!=(const ImagePolyline& a, const ImagePolyline& b) { return !(a == b); }

 private:
  std::vector<vpImagePoint> points_;
  // Per segment: unit direction and length; per point: arc length from the first point.
  std::vector<double> du_, dv_, length_px_;
  std::vector<double> cumulative_px_;
};

//! Point-to-polyline: e = the signed distance [px] of feature p from the nearest segment of
//! the camera's polyline, one row per camera, positive on the left of the path. The
//! polylines are constants of the task (a clicked path is a target, not an observation).
//! Projectively decidable, like point-to-line.
class PointToPolyline final : public Primitive {
 public:
  //! The same polyline in every camera. Throws vistask::Error when `p` is empty.
  PointToPolyline(std::string p, ImagePolyline path);
  //! One polyline per camera, nothing where the path is not defined (evaluating there gives
  //! TargetMissing, as do cameras beyond the list). Throws vistask::Error when `p` is empty,
  //! the list is empty, or no camera has a polyline.
  PointToPolyline(std::string p, std::vector<std::optional<ImagePolyline>> paths);

  std::string name() const override;
  std::vector<std::string> features() const override { return {p_}; }
  std::size_t rows() const override { return 1; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 2 : cameras;
  }
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! The gradient of the file comment for p; zero for any other feature.
  EvalResult error_gradient(const EvalContext& ctx, const std::string& feature,
                            double* d) const override;
  bool same_as(const Primitive& other) const override;

  //! The projection of p onto the polyline of ctx.camera: the foot, its segment and its
  //! progress along the path. Never throws; FeatureMissing, TargetMissing (no polyline in
  //! that camera) or Degenerate (a non-finite pixel) otherwise.
  EvalResult project(const EvalContext& ctx, PolylineProjection& out) const;
  //! The polyline of a camera, or nullptr where there is none.
  const ImagePolyline* path(std::size_t camera) const;

 private:
  std::string p_;
  PerCamera<ImagePolyline> paths_;
};

//! Point-to-polyline on the same polyline in every camera, as a one-term task.
Task point_to_polyline(const std::string& p, const ImagePolyline& path);
//! Point-to-polyline on one polyline per camera, as a one-term task.
Task point_to_polyline(const std::string& p, std::vector<std::optional<ImagePolyline>> paths);

}  // namespace vistask::tasks
