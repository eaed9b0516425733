#include <vistask/tasks/conic.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

namespace {

bool finite(const vpImagePoint& p) {
  return std::isfinite(p.get_u()) && std::isfinite(p.get_v());
}

// Eigenvalues of the symmetric [[a11, a12], [a12, a22]], the smaller first.
void eigenvalues(double a11, double a12, double a22, double& lo, double& hi) {
  const double mean = 0.5 * (a11 + a22);
  const double radius = std::hypot(0.5 * (a11 - a22), a12);
  lo = mean - radius;
  hi = mean + radius;
}

// Semi-axes of (x)ᵀ A x = 1 for a positive definite A; throws when they are degenerate.
void semi_axes(const std::string& where, double a11, double a12, double a22, double& major,
               double& minor) {
  double lo = 0.0, hi = 0.0;
  eigenvalues(a11, a12, a22, lo, hi);
  major = 1.0 / std::sqrt(lo);
  minor = 1.0 / std::sqrt(hi);
  std::ostringstream msg;
  if (!(minor >= ImageConic::kMinSemiAxisPx) || !std::isfinite(major)) {
    msg << where << ": the ellipse is degenerate (a point): its semi-axes are " << major << " and "
        << minor << " px, the smallest accepted is " << ImageConic::kMinSemiAxisPx << " px";
    throw Error(msg.str());
  }
  if (!(major / minor <= ImageConic::kMaxAxisRatio)) {
    msg << where << ": the ellipse is degenerate (a line pair): its semi-axes " << major << " and "
        << minor << " px have a ratio " << major / minor << " above " << ImageConic::kMaxAxisRatio;
    throw Error(msg.str());
  }
}

}  // namespace

// ---- ImageConic ----------------------------------------------------------------------------

ImageConic::ImageConic(double a11, double a12, double a22, double cu, double cv)
    : a11_(a11), a12_(a12), a22_(a22), cu_(cu), cv_(cv) {}

ImageConic ImageConic::ellipse(const vpImagePoint& centre_px, double a_px, double b_px,
                               double angle_rad) {
  std::ostringstream msg;
  msg << "ImageConic::ellipse: ";
  if (!finite(centre_px)) {
    msg << "the centre (u=" << centre_px.get_u() << ", v=" << centre_px.get_v()
        << ") is not finite";
    throw Error(msg.str());
  }
  if (!std::isfinite(angle_rad)) {
    msg << "the angle " << angle_rad << " rad is not finite";
    throw Error(msg.str());
  }
  for (const auto& [label, value] : {std::pair{"a", a_px}, std::pair{"b", b_px}})
    if (!std::isfinite(value) || !(value >= kMinSemiAxisPx)) {
      msg << "the semi-axis " << label << " = " << value << " px must be finite and at least "
          << kMinSemiAxisPx << " px";
      throw Error(msg.str());
    }
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  const double ia = 1.0 / (a_px * a_px), ib = 1.0 / (b_px * b_px);
  // A = R diag(1/a², 1/b²) Rᵀ, R the rotation by angle_rad in (u, v).
  ImageConic conic(c * c * ia + s * s * ib, c * s * (ia - ib), s * s * ia + c * c * ib,
                   centre_px.get_u(), centre_px.get_v());
  semi_axes("ImageConic::ellipse", conic.a11_, conic.a12_, conic.a22_, conic.major_px_,
            conic.minor_px_);
  return conic;
}

ImageConic ImageConic::from_matrix(const vpMatrix& C_in) {
  const std::string where = "ImageConic::from_matrix";
  if (C_in.getRows() != 3 || C_in.getCols() != 3)
    throw Error(where + ": C must be 3x3, got " + std::to_string(C_in.getRows()) + "x" +
                std::to_string(C_in.getCols()));
  double scale = 0.0;
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = 0; c < 3; ++c) {
      if (!std::isfinite(C_in[r][c])) {
        std::ostringstream msg;
        msg << where << ": entry (" << r << ", " << c << ") = " << C_in[r][c] << " is not finite";
        throw Error(msg.str());
      }
      scale = std::max(scale, std::abs(C_in[r][c]));
    }
  if (!(scale > 0.0)) throw Error(where + ": C is zero");
  for (unsigned r = 0; r < 3; ++r)
    for (unsigned c = r + 1; c < 3; ++c)
      if (std::abs(C_in[r][c] - C_in[c][r]) > 1e-9 * scale) {
        std::ostringstream msg;
        msg << where << ": C is not symmetric: entry (" << r << ", " << c << ") = " << C_in[r][c]
            << " but (" << c << ", " << r << ") = " << C_in[c][r];
        throw Error(msg.str());
      }
  // Scaled to a largest entry of 1 and symmetrised.
  auto at = [&](unsigned r, unsigned c) { return 0.5 * (C_in[r][c] + C_in[c][r]) / scale; };
  double a11 = at(0, 0), a12 = at(0, 1), a22 = at(1, 1), b1 = at(0, 2), b2 = at(1, 2), k = at(2, 2);
  double lo = 0.0, hi = 0.0;
  eigenvalues(a11, a12, a22, lo, hi);
  if (!(lo * hi > 0.0)) {
    std::ostringstream msg;
    msg << where << ": C is not an ellipse: its 2x2 block has eigenvalues " << lo << " and " << hi
        << " (scaled to a largest entry of 1), not of one sign, so the conic is a hyperbola, a "
        << "parabola or a line pair";
    throw Error(msg.str());
  }
  if (hi < 0.0) {  // the same conic with a positive definite block
    for (double* x : {&a11, &a12, &a22, &b1, &b2, &k}) *x = -*x;
  }
  // Centre c = -A⁻¹ b, and f at the centre, the Schur complement k - bᵀ A⁻¹ b.
  const double det = a11 * a22 - a12 * a12;
  const double cu = -(a22 * b1 - a12 * b2) / det;
  const double cv = -(-a12 * b1 + a11 * b2) / det;
  const double f_centre = k + b1 * cu + b2 * cv;
  if (!(f_centre < 0.0)) {
    std::ostringstream msg;
    msg << where
        << ": C has no real point (an imaginary ellipse or a single point): at its centre (u=" << cu
        << ", v=" << cv << ") p̃ᵀ C p̃ = " << f_centre
        << " has the sign of the 2x2 block, it must have the opposite sign";
    throw Error(msg.str());
  }
  ImageConic conic(a11 / -f_centre, a12 / -f_centre, a22 / -f_centre, cu, cv);
  semi_axes(where, conic.a11_, conic.a12_, conic.a22_, conic.major_px_, conic.minor_px_);
  return conic;
}

vpMatrix ImageConic::matrix() const {
  // [A, -A c; -(A c)ᵀ, cᵀ A c - 1]
  const double acu = a11_ * cu_ + a12_ * cv_, acv = a12_ * cu_ + a22_ * cv_;
  vpMatrix C(3, 3);
  C[0][0] = a11_;
  C[0][1] = C[1][0] = a12_;
  C[1][1] = a22_;
  C[0][2] = C[2][0] = -acu;
  C[1][2] = C[2][1] = -acv;
  C[2][2] = cu_ * acu + cv_ * acv - 1.0;
  return C;
}

vpImagePoint ImageConic::centre() const {
  vpImagePoint c;
  c.set_uv(cu_, cv_);
  return c;
}

double ImageConic::algebraic(const vpImagePoint& p_px) const {
  // In coordinates about the centre, which keeps the sums small for pixels far from (0, 0).
  const double x = p_px.get_u() - cu_, y = p_px.get_v() - cv_;
  return a11_ * x * x + 2.0 * a12_ * x * y + a22_ * y * y - 1.0;
}

std::optional<ConicDistance> ImageConic::distance(const vpImagePoint& p_px) const {
  const double x = p_px.get_u() - cu_, y = p_px.get_v() - cv_;
  // g = A (p - c) = (C p̃)_{u,v}; ∇f = 2 g.
  const double gu = a11_ * x + a12_ * y, gv = a12_ * x + a22_ * y;
  const double g = std::hypot(gu, gv);
  if (!(g > 0.0) || !std::isfinite(g)) return std::nullopt;
  const double f = gu * x + gv * y - 1.0;
  // ∇e = g/‖g‖ - f A g / (2‖g‖³)
  const double agu = a11_ * gu + a12_ * gv, agv = a12_ * gu + a22_ * gv;
  const double k = f / (2.0 * g * g * g);
  ConicDistance out;
  out.distance_px = f / (2.0 * g);
  out.gradient_u = gu / g - k * agu;
  out.gradient_v = gv / g - k * agv;
  return out;
}

std::string ImageConic::describe() const {
  std::ostringstream s;
  s << "ellipse((" << cu_ << ", " << cv_ << "), " << major_px_ << " x " << minor_px_ << " px)";
  return s.str();
}

bool operator==(const ImageConic& a, const ImageConic& b) {
  return a.a11_ == b.a11_ && a.a12_ == b.a12_ && a.a22_ == b.a22_ && a.cu_ == b.cu_ &&
         a.cv_ == b.cv_;
}

// ---- PointOnConic --------------------------------------------------------------------------

PointOnConic::PointOnConic(std::string p, ImageConic conic)
    : p_(std::move(p)), conics_(std::move(conic)) {
  if (p_.empty()) throw Error("point_on_conic: the feature name is empty");
}

PointOnConic::PointOnConic(std::string p, std::vector<std::optional<ImageConic>> conics)
    : p_(std::move(p)), conics_(std::move(conics), "point_on_conic(" + p_ + ")", "ellipse") {
  if (p_.empty()) throw Error("point_on_conic: the feature name is empty");
}

const ImageConic* PointOnConic::conic(std::size_t camera) const {
  return conics_.at(camera);
}

std::string PointOnConic::name() const {
  return "point_on_conic(" + p_ + ", " + conics_.describe() + ")";
}

EvalResult PointOnConic::distance(const EvalContext& ctx, ConicDistance& out) const {
  const vpImagePoint* p = ctx.view().find(p_);
  if (p == nullptr) return EvalResult::missing(p_);
  const ImageConic* c = conic(ctx.camera);
  if (c == nullptr) return EvalResult::with(EvalStatus::TargetMissing, "ellipse of " + p_);
  const auto d = c->distance(*p);
  if (!d) return EvalResult::degenerate(p_);
  out = *d;
  return {};
}

EvalResult PointOnConic::evaluate(const EvalContext& ctx, double* e) const {
  ConicDistance d;
  if (EvalResult r = distance(ctx, d); !r.ok()) return r;
  e[0] = d.distance_px;
  return {};
}

EvalResult PointOnConic::error_gradient(const EvalContext& ctx, const std::string& feature,
                                        double* d) const {
  d[0] = d[1] = 0.0;
  if (feature != p_) return {};
  ConicDistance cd;
  if (EvalResult r = distance(ctx, cd); !r.ok()) return r;
  d[0] = cd.gradient_u;
  d[1] = cd.gradient_v;
  return {};
}

bool PointOnConic::same_as(const Primitive& other) const {
  const auto* o = dynamic_cast<const PointOnConic*>(&other);
  return o != nullptr && o->p_ == p_ && o->conics_ == conics_;
}

Task point_on_conic(const std::string& p, const ImageConic& conic) {
  return Task(std::make_shared<PointOnConic>(p, conic));
}

Task point_on_conic(const std::string& p, std::vector<std::optional<ImageConic>> conics) {
  return Task(std::make_shared<PointOnConic>(p, std::move(conics)));
}

}  // namespace vistask::tasks
