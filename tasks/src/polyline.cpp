#include <vistask/tasks/polyline.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

namespace {

std::string pixel(const vpImagePoint& p) {
  std::ostringstream s;
  s << "(u=" << p.get_u() << ", v=" << p.get_v() << ")";
  return s.str();
}

bool finite(const vpImagePoint& p) {
  return std::isfinite(p.get_u()) && std::isfinite(p.get_v());
}

}  // namespace

// ---- ImagePolyline -------------------------------------------------------------------------

ImagePolyline::ImagePolyline(std::vector<vpImagePoint> points_px) : points_(std::move(points_px)) {
  if (points_.size() < 2)
    throw Error("ImagePolyline: a polyline needs at least 2 points, got " +
                std::to_string(points_.size()));
  for (std::size_t i = 0; i < points_.size(); ++i)
    if (!finite(points_[i]))
      throw Error("ImagePolyline: point " + std::to_string(i) + " " + pixel(points_[i]) +
                  " is not finite");
  const std::size_t n = points_.size() - 1;
  du_.resize(n);
  dv_.resize(n);
  length_px_.resize(n);
  cumulative_px_.assign(1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double du = points_[i + 1].get_u() - points_[i].get_u();
    const double dv = points_[i + 1].get_v() - points_[i].get_v();
    const double length = std::hypot(du, dv);
    if (!(length > kMinSegmentPx))
      throw Error("ImagePolyline: points " + std::to_string(i) + " and " + std::to_string(i + 1) +
                  " coincide at " + pixel(points_[i]) +
                  "; a path has no repeated consecutive points");
    du_[i] = du / length;
    dv_[i] = dv / length;
    length_px_[i] = length;
    cumulative_px_.push_back(cumulative_px_.back() + length);
  }
}

PolylineProjection ImagePolyline::project(const vpImagePoint& p_px) const {
  const double u = p_px.get_u(), v = p_px.get_v();
  const std::size_t n = segment_count();
  // The nearest segment: the first strictly nearer one wins, so ties go to path order.
  std::size_t best = 0;
  double best_t = 0.0, best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double ru = u - points_[i].get_u(), rv = v - points_[i].get_v();
    const double t = std::clamp((ru * du_[i] + rv * dv_[i]) / length_px_[i], 0.0, 1.0);
    const double eu = ru - t * length_px_[i] * du_[i], ev = rv - t * length_px_[i] * dv_[i];
    const double d2 = eu * eu + ev * ev;
    if (d2 < best_d2) {
      best = i;
      best_t = t;
      best_d2 = d2;
    }
  }
  PolylineProjection out;
  if (!(best_d2 < std::numeric_limits<double>::infinity())) {  // a non-finite pixel
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.foot_px.set_uv(nan, nan);
    out.segment_fraction = out.arc_length_px = out.progress = out.distance_px = nan;
    out.gradient_u = out.gradient_v = out.tangent_u = out.tangent_v = nan;
    return out;
  }
  // A foot at the start of segment i > 0 is the end of segment i - 1: one name per vertex.
  if (best_t <= 0.0 && best > 0) {
    --best;
    best_t = 1.0;
  }
  const bool first_point = best == 0 && best_t <= 0.0;
  const bool last_point = best == n - 1 && best_t >= 1.0;
  out.at_vertex = best_t <= 0.0 || best_t >= 1.0;
  out.segment = best;
  out.segment_fraction = best_t;
  out.tangent_u = du_[best];
  out.tangent_v = dv_[best];
  out.arc_length_px = cumulative_px_[best] + best_t * length_px_[best];
  out.progress = out.arc_length_px / length_px();

  // The left normal of a segment, as ImageLine: (a, b) = (dv, -du).
  const double na = dv_[best], nb = -du_[best];
  if (!out.at_vertex) {
    const vpImagePoint& a = points_[best];
    out.foot_px.set_uv(a.get_u() + best_t * length_px_[best] * du_[best],
                       a.get_v() + best_t * length_px_[best] * dv_[best]);
    out.distance_px = na * (u - a.get_u()) + nb * (v - a.get_v());
    out.gradient_u = na;
    out.gradient_v = nb;
    return out;
  }
  const vpImagePoint& foot = first_point ? points_[0] : points_[best + 1];
  out.foot_px = foot;
  // The side's normal at the vertex: the end segment's, or the sum of the two segments'
  // normals at an interior vertex (for a path that doubles back the sum vanishes; the
  // incoming segment's normal is kept).
  double mu = na, mv = nb;
  if (!first_point && !last_point) {
    const double su = na + dv_[best + 1], sv = nb - du_[best + 1];
    if (std::hypot(su, sv) > 1e-12) {
      const double s = std::hypot(su, sv);
      mu = su / s;
      mv = sv / s;
    }
  }
  const double ru = u - foot.get_u(), rv = v - foot.get_v();
  const double r = std::hypot(ru, rv);
  const double sign = mu * ru + mv * rv < 0.0 ? -1.0 : 1.0;
  out.distance_px = sign * r;
  if (r > 0.0) {
    out.gradient_u = sign * ru / r;
    out.gradient_v = sign * rv / r;
  } else {
    out.gradient_u = mu;
    out.gradient_v = mv;
  }
  return out;
}

vpImagePoint ImagePolyline::point_at(double arc_length_px) const {
  if (!(arc_length_px > 0.0)) return points_.front();  // also a NaN: the start
  if (arc_length_px >= length_px()) return points_.back();
  // The segment i with cumulative[i] <= s < cumulative[i + 1].
  const auto it = std::upper_bound(cumulative_px_.begin(), cumulative_px_.end(), arc_length_px);
  const std::size_t i = static_cast<std::size_t>(it - cumulative_px_.begin()) - 1;
  const double along = arc_length_px - cumulative_px_[i];
  vpImagePoint p;
  p.set_uv(points_[i].get_u() + along * du_[i], points_[i].get_v() + along * dv_[i]);
  return p;
}

std::string ImagePolyline::describe() const {
  return std::to_string(points_.size()) + "-point path";
}

bool operator==(const ImagePolyline& a, const ImagePolyline& b) {
  if (a.points_.size() != b.points_.size()) return false;
  for (std::size_t i = 0; i < a.points_.size(); ++i)
    if (a.points_[i].get_u() != b.points_[i].get_u() ||
        a.points_[i].get_v() != b.points_[i].get_v())
      return false;
  return true;
}

// ---- PointToPolyline -----------------------------------------------------------------------

PointToPolyline::PointToPolyline(std::string p, ImagePolyline path)
    : p_(std::move(p)), paths_(std::move(path)) {
  if (p_.empty()) throw Error("point_to_polyline: the feature name is empty");
}

PointToPolyline::PointToPolyline(std::string p, std::vector<std::optional<ImagePolyline>> paths)
    : p_(std::move(p)), paths_(std::move(paths), "point_to_polyline(" + p_ + ")", "polyline") {
  if (p_.empty()) throw Error("point_to_polyline: the feature name is empty");
}

const ImagePolyline* PointToPolyline::path(std::size_t camera) const {
  return paths_.at(camera);
}

std::string PointToPolyline::name() const {
  return "point_to_polyline(" + p_ + ", " + paths_.describe() + ")";
}

EvalResult PointToPolyline::project(const EvalContext& ctx, PolylineProjection& out) const {
  const vpImagePoint* p = ctx.view().find(p_);
  if (p == nullptr) return EvalResult::missing(p_);
  const ImagePolyline* line = path(ctx.camera);
  if (line == nullptr) return EvalResult::with(EvalStatus::TargetMissing, "polyline of " + p_);
  if (!finite(*p)) return EvalResult::degenerate(p_);
  out = line->project(*p);
  return {};
}

EvalResult PointToPolyline::evaluate(const EvalContext& ctx, double* e) const {
  PolylineProjection proj;
  if (EvalResult r = project(ctx, proj); !r.ok()) return r;
  e[0] = proj.distance_px;
  return {};
}

EvalResult PointToPolyline::error_gradient(const EvalContext& ctx, const std::string& feature,
                                           double* d) const {
  d[0] = d[1] = 0.0;
  if (feature != p_) return {};
  PolylineProjection proj;
  if (EvalResult r = project(ctx, proj); !r.ok()) return r;
  d[0] = proj.gradient_u;
  d[1] = proj.gradient_v;
  return {};
}

bool PointToPolyline::same_as(const Primitive& other) const {
  const auto* o = dynamic_cast<const PointToPolyline*>(&other);
  return o != nullptr && o->p_ == p_ && o->paths_ == paths_;
}

Task point_to_polyline(const std::string& p, const ImagePolyline& path) {
  return Task(std::make_shared<PointToPolyline>(p, path));
}

Task point_to_polyline(const std::string& p, std::vector<std::optional<ImagePolyline>> paths) {
  return Task(std::make_shared<PointToPolyline>(p, std::move(paths)));
}

}  // namespace vistask::tasks
