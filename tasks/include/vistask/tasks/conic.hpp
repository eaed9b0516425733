#pragma once
//! \file conic.hpp
//! Image ellipses as conics, and the point-on-conic term.
//!
//! A conic is p̃ᵀ C p̃ = 0 for homogeneous pixels p̃ = (u, v, 1) and a symmetric 3x3 C
//! (Hartley & Zisserman, Multiple View Geometry, §2.2.3). ImageConic holds real,
//! non-degenerate ellipses only (the image of a circle or an ellipse in front of the
//! camera), normalised so that f(p) = p̃ᵀ C p̃ is -1 at the centre: f < 0 inside, f > 0
//! outside. The point-on-conic error is the Sampson distance (Hartley & Zisserman §4.2.6,
//! the first-order geometric distance)
//!
//!     e(p) = f(p) / ‖∇f(p)‖,   ∇f(p) = 2 (C p̃)_{u,v},
//!
//! which is the signed pixel distance from the ellipse to first order near it (positive
//! outside) and, unlike the algebraic value f, does not depend on the scale of C or on the
//! ellipse's size. Far inside the ellipse it overestimates the distance, without bound
//! toward the centre, where ∇f vanishes and the error is undefined.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpMatrix.h>

#include <vistask/tasks/per_camera.hpp>
#include <vistask/tasks/primitive.hpp>
#include <vistask/tasks/task.hpp>

namespace vistask::tasks {

//! The Sampson distance of a pixel from a conic and its gradient.
struct ConicDistance {
  //! e = f / ‖∇f‖ [px], positive outside the ellipse.
  double distance_px{0.0};
  //! d e / d(u, v) at the pixel.
  double gradient_u{0.0};
  double gradient_v{0.0};
};

//! A real, non-degenerate ellipse in the image, in pixels (u right, v down). A value: it
//! compares by its normalised matrix.
class ImageConic {
 public:
  //! A semi-axis below this is refused as a point (a degenerate conic) [px].
  static constexpr double kMinSemiAxisPx = 1e-3;
  //! A ratio of semi-axes above this is refused as a line pair (a degenerate conic).
  static constexpr double kMaxAxisRatio = 1e6;

  //! The ellipse of centre `centre_px`, semi-axis `a_px` along the direction at `angle_rad`
  //! from the u axis (toward +v) and semi-axis `b_px` across it. Throws vistask::Error
  //! naming a non-finite value, or a semi-axis below kMinSemiAxisPx or an axis ratio above
  //! kMaxAxisRatio.
  static ImageConic ellipse(const vpImagePoint& centre_px, double a_px, double b_px,
                            double angle_rad);
  //! The conic of a 3x3 symmetric matrix C in homogeneous pixel coordinates, at any scale
  //! and sign. Throws vistask::Error naming the value when C is not 3x3, has a non-finite
  //! entry, is not symmetric (to 1e-9 of its largest entry), or is not a real ellipse: a
  //! hyperbola or parabola (its 2x2 block is not definite), an imaginary ellipse (no real
  //! point), or degenerate (a point or a line pair, by the semi-axis limits above).
  static ImageConic from_matrix(const vpMatrix& C);

  //! The normalised C (3x3, symmetric, f = -1 at the centre).
  vpMatrix matrix() const;
  //! The centre of the ellipse [px].
  vpImagePoint centre() const;
  //! The semi-axes [px], the larger first.
  double major_px() const { return major_px_; }
  double minor_px() const { return minor_px_; }
  //! f(p) = p̃ᵀ C p̃ with the normalised C: -1 at the centre, 0 on the ellipse.
  double algebraic(const vpImagePoint& p_px) const;
  //! The Sampson distance and its gradient; nothing at the centre (where ∇f = 0) or for a
  //! non-finite pixel. Never throws.
  std::optional<ConicDistance> distance(const vpImagePoint& p_px) const;

  //! "ellipse((320, 240), 80 x 40 px)".
  std::string describe() const;

  friend bool operator==(const ImageConic& a, const ImageConic& b);
  friend bool operator!=(const ImageConic& a, const ImageConic& b) { return !(a == b); }

 private:
  // (p - c)ᵀ A (p - c) - 1 = f(p), A symmetric positive definite.
  ImageConic(double a11, double a12, double a22, double cu, double cv);
  double a11_, a12_, a22_;
  double cu_, cv_;
  double major_px_{0.0}, minor_px_{0.0};
};

//! Point-on-conic: e = the Sampson distance [px] of feature p from the camera's ellipse
//! (see the file comment), one row per camera, positive outside. The ellipses are constants
//! of the task. Projectively decidable: incidence with a conic is a projective property.
class PointOnConic final : public Primitive {
 public:
  //! The same ellipse in every camera. Throws vistask::Error when `p` is empty.
  PointOnConic(std::string p, ImageConic conic);
  //! One ellipse per camera, nothing where it is not defined (evaluating there gives
  //! TargetMissing, as do cameras beyond the list). Throws vistask::Error when `p` is empty,
  //! the list is empty, or no camera has an ellipse.
  PointOnConic(std::string p, std::vector<std::optional<ImageConic>> conics);

  std::string name() const override;
  std::vector<std::string> features() const override { return {p_}; }
  std::size_t rows() const override { return 1; }
  std::size_t constrained_dof(std::size_t cameras) const override {
    return cameras > 1 ? 2 : cameras;
  }
  //! Degenerate at the ellipse's centre.
  EvalResult evaluate(const EvalContext& ctx, double* e) const override;
  //! ∇e = g/‖g‖ - f A g / (2‖g‖³) with g = A (p - c) = (C p̃)_{u,v} and A the 2x2 block of C.
  EvalResult error_gradient(const EvalContext& ctx, const std::string& feature,
                            double* d) const override;
  bool same_as(const Primitive& other) const override;

  //! The ellipse of a camera, or nullptr where there is none.
  const ImageConic* conic(std::size_t camera) const;

 private:
  EvalResult distance(const EvalContext& ctx, ConicDistance& out) const;
  std::string p_;
  PerCamera<ImageConic> conics_;
};

//! Point-on-conic on the same ellipse in every camera, as a one-term task.
Task point_on_conic(const std::string& p, const ImageConic& conic);
//! Point-on-conic on one ellipse per camera, as a one-term task.
Task point_on_conic(const std::string& p, std::vector<std::optional<ImageConic>> conics);

}  // namespace vistask::tasks
