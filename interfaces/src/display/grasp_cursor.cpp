#include <vistask/interfaces/display/grasp_cursor.hpp>

#include <cmath>
#include <limits>

#include <vistask/core/error.hpp>
#include <vistask/core/rotation.hpp>

namespace vistask::interfaces::display {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(const vpTranslationVector& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

std::size_t index_of(Approach approach) {
  switch (approach) {
    case Approach::Right:
      return 0;
    case Approach::Left:
      return 1;
    case Approach::Top:
      return 2;
    case Approach::Front:
      return 3;
  }
  return 0;
}

vpTranslationVector unit(const vpTranslationVector& v) {
  return v / v.frobeniusNorm();
}

double dot(const vpTranslationVector& a, const vpTranslationVector& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// The pose of e at `origin` with z_e along `z` and x_e along `x` (unit, orthogonal).
vpHomogeneousMatrix pose(const vpTranslationVector& origin, const vpTranslationVector& x,
                         const vpTranslationVector& z) {
  const vpTranslationVector y = vpTranslationVector::cross(z, x);
  return vpHomogeneousMatrix(origin, rotation_from_axes(x, y, z));
}

}  // namespace

GraspTarget grasp_target(const perception::TabletopObject& object, const vpHomogeneousMatrix& wMk) {
  const vpHomogeneousMatrix wMb = wMk * object.kMb;
  GraspTarget t;
  t.centre_w = wMb.getTranslationVector();
  const vpRotationMatrix wRb = wMb.getRotationMatrix();
  t.normal_w = vpTranslationVector(wRb[0][2], wRb[1][2], wRb[2][2]);
  t.width_m = std::hypot(object.extents[0], object.extents[1]);
  t.height_m = object.extents[2];
  return t;
}

const char* to_string(Approach approach) {
  switch (approach) {
    case Approach::Right:
      return "right";
    case Approach::Left:
      return "left";
    case Approach::Top:
      return "top";
    case Approach::Front:
      return "front";
  }
  return "unknown";
}

const char* to_string(Reach reach) {
  switch (reach) {
    case Reach::Unchecked:
      return "unchecked";
    case Reach::Reachable:
      return "reachable";
    case Reach::Unreachable:
      return "unreachable";
  }
  return "unknown";
}

vpRGBa reach_colour(Reach reach) {
  switch (reach) {
    case Reach::Reachable:
      return vpRGBa(0, 200, 0, 255);
    case Reach::Unreachable:
      return vpRGBa(220, 0, 0, 255);
    case Reach::Unchecked:
      break;
  }
  return vpRGBa(128, 128, 128, 255);
}

void GraspCursorParams::validate() const {
  if (!std::isfinite(standoff_m) || standoff_m <= 0.0)
    throw Error("GraspCursorParams: standoff_m must be finite and > 0, got " +
                format_value(standoff_m));
  if (!std::isfinite(top_height_factor) || top_height_factor < 0.0)
    throw Error("GraspCursorParams: top_height_factor must be finite and >= 0, got " +
                format_value(top_height_factor));
  if (ring_spheres < 3)
    throw Error("GraspCursorParams: ring_spheres must be >= 3, got " +
                std::to_string(ring_spheres));
}

vpTranslationVector GraspCursor::ring_point(double theta) const {
  return centre_w + a_w * (radius_m * std::cos(theta)) + b_w * (radius_m * std::sin(theta));
}

std::vector<vpTranslationVector> GraspCursor::ring(unsigned count) const {
  std::vector<vpTranslationVector> points;
  points.reserve(count);
  for (unsigned i = 0; i < count; ++i) points.push_back(ring_point(2.0 * kPi * i / count));
  return points;
}

const ApproachPose& GraspCursor::at(Approach approach) const {
  return approaches[index_of(approach)];
}

ApproachPose& GraspCursor::at(Approach approach) {
  return approaches[index_of(approach)];
}

const char* to_string(GraspCursorStatus status) {
  switch (status) {
    case GraspCursorStatus::Ok:
      return "ok";
    case GraspCursorStatus::BadTarget:
      return "bad target";
    case GraspCursorStatus::BadNormal:
      return "bad normal";
    case GraspCursorStatus::BadView:
      return "bad view";
  }
  return "unknown";
}

vpTranslationVector ring_axis(const vpTranslationVector& n) {
  // The thesis's a = {1, 1, (-n_x - n_y) / n_z} where it is well conditioned; otherwise a
  // horizontal in-plane direction, n x z.
  if (std::abs(n[2]) >= 0.5) return unit(vpTranslationVector(1.0, 1.0, (-n[0] - n[1]) / n[2]));
  return unit(vpTranslationVector::cross(n, vpTranslationVector(0.0, 0.0, 1.0)));
}

GraspCursorResult make_grasp_cursor(const GraspTarget& target, const vpHomogeneousMatrix& wMk,
                                    const GraspCursorParams& params) {
  params.validate();
  GraspCursorResult out;
  if (!finite(target.centre_w) || !std::isfinite(target.width_m) || target.width_m < 0.0 ||
      !std::isfinite(target.height_m) || target.height_m < 0.0) {
    out.status = GraspCursorStatus::BadTarget;
    return out;
  }
  const double n_norm = target.normal_w.frobeniusNorm();
  if (!finite(target.normal_w) || !(n_norm > 1e-9)) {
    out.status = GraspCursorStatus::BadNormal;
    return out;
  }
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c)
      if (!std::isfinite(wMk[r][c])) {
        out.status = GraspCursorStatus::BadView;
        return out;
      }

  GraspCursor& g = out.cursor;
  g.centre_w = target.centre_w;
  g.normal_w = target.normal_w / n_norm;
  g.a_w = ring_axis(g.normal_w);
  g.b_w = vpTranslationVector::cross(g.a_w, g.normal_w);
  g.radius_m = 0.5 * target.width_m + params.standoff_m;
  g.ring_spheres = params.ring_spheres;
  const vpTranslationVector& n = g.normal_w;

  // The user's right: the image's x axis, projected on the plane.
  const vpTranslationVector x_k(wMk[0][0], wMk[1][0], wMk[2][0]);
  vpTranslationVector right = x_k - n * dot(x_k, n);
  right = right.frobeniusNorm() > 1e-6 ? unit(right) : g.a_w;
  const vpTranslationVector front = vpTranslationVector::cross(right, n);

  const auto side = [&](Approach approach, const vpTranslationVector& dir) {
    ApproachPose& p = g.at(approach);
    p.approach = approach;
    p.theta = std::atan2(dot(dir, g.b_w), dot(dir, g.a_w));
    p.wMe = pose(g.ring_point(p.theta), n, dir * -1.0);
    p.reach = Reach::Unchecked;
  };
  side(Approach::Right, right);
  side(Approach::Left, right * -1.0);
  side(Approach::Front, front);
  ApproachPose& top = g.at(Approach::Top);
  top.approach = Approach::Top;
  top.theta = std::numeric_limits<double>::quiet_NaN();
  top.wMe = pose(g.centre_w + n * (params.top_height_factor * target.height_m + params.standoff_m),
                 front, n * -1.0);
  top.reach = Reach::Unchecked;
  out.status = GraspCursorStatus::Ok;
  return out;
}

void check_reachability(GraspCursor& cursor, const ReachabilityCheck& reachable) {
  for (ApproachPose& p : cursor.approaches)
    p.reach = reachable && reachable(p.wMe) ? Reach::Reachable : Reach::Unreachable;
}

namespace {

std::optional<vpImagePoint> project(const vpTranslationVector& p_w, const vpCameraParameters& cam,
                                    const vpHomogeneousMatrix& kMw) {
  const vpTranslationVector p_k = kMw * p_w;
  if (!(p_k[2] > 1e-9)) return std::nullopt;
  return vpImagePoint(cam.get_v0() + cam.get_py() * p_k[1] / p_k[2],
                      cam.get_u0() + cam.get_px() * p_k[0] / p_k[2]);
}

}  // namespace

CursorPixels project_cursor(const GraspCursor& cursor, const vpCameraParameters& cam,
                            const vpHomogeneousMatrix& wMk) {
  const vpHomogeneousMatrix kMw = wMk.inverse();
  CursorPixels out;
  for (const vpTranslationVector& X : cursor.ring(cursor.ring_spheres))
    out.ring.push_back(project(X, cam, kMw));
  for (std::size_t i = 0; i < cursor.approaches.size(); ++i)
    out.approaches[i] = project(cursor.approaches[i].wMe.getTranslationVector(), cam, kMw);
  return out;
}

std::optional<Approach> approach_under(const CursorPixels& pixels, const vpImagePoint& pointer,
                                       double radius_px) {
  std::optional<Approach> best;
  double best_d = radius_px;
  for (std::size_t i = 0; i < pixels.approaches.size(); ++i) {
    if (!pixels.approaches[i]) continue;
    const double d = vpImagePoint::distance(*pixels.approaches[i], pointer);
    if (d <= best_d) {
      best_d = d;
      best = kApproaches[i];
    }
  }
  return best;
}

const char* to_string(CommitStatus status) {
  switch (status) {
    case CommitStatus::Ok:
      return "ok";
    case CommitStatus::Unreachable:
      return "unreachable";
    case CommitStatus::Unchecked:
      return "unchecked";
  }
  return "unknown";
}

GraspCommit commit(const GraspCursor& cursor, Approach approach) {
  const ApproachPose& p = cursor.at(approach);
  GraspCommit out;
  switch (p.reach) {
    case Reach::Reachable:
      out.status = CommitStatus::Ok;
      out.wMe = p.wMe;
      break;
    case Reach::Unreachable:
      out.status = CommitStatus::Unreachable;
      break;
    case Reach::Unchecked:
      out.status = CommitStatus::Unchecked;
      break;
  }
  return out;
}

}  // namespace vistask::interfaces::display
