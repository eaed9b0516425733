#include <vistask/tasks/testing.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>

#include <visp3/core/vpExponentialMap.h>

namespace vistask::tasks::testing {

namespace {

// The central-difference step of a variable of size |x| (see testing.hpp).
double step(double x) {
  return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(x));
}

// Written past the end of each output, to catch a primitive that writes more than it says.
constexpr double kSentinel = -1.2345678912345e300;
constexpr std::size_t kGuard = 4;

const char* const kTwistAxis[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

std::string number(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

// A copy of the views without one pose (Views has no way to erase one).
Views without_pose(const Views& views, const std::string& name) {
  Views out(views.camera_count());
  for (std::size_t c = 0; c < views.camera_count(); ++c) out[c] = views[c];
  for (const auto& [n, M] : views.poses())
    if (n != name) out.set_pose(n, M);
  return out;
}

class Checker {
 public:
  Checker(const Primitive& p, const Views& views, const vpColVector& q, const CheckOptions& options,
          CheckReport& report)
      : p_(p), views_(views), q_(q), options_(options), report_(report) {}

  void run() {
    rows_ = p_.rows();
    if (rows_ == 0) return fail("rows() is 0; a term has at least one row");
    const Space space = p_.space();
    const std::size_t cameras = space == Space::Image ? views_.camera_count() : 1;
    if (space == Space::Image && cameras == 0)
      return fail("the views have no camera to evaluate the image term in");
    const std::size_t constrained = p_.constrained_dof(space == Space::Image ? cameras : 1);
    const std::size_t limit = space == Space::Image ? rows_ * cameras : rows_;
    if (constrained > limit)
      fail("constrained_dof() is " + std::to_string(constrained) + ", more than the " +
           std::to_string(limit) + " rows");

    for (std::size_t c = 0; c < cameras; ++c) {
      const EvalContext ctx{views_, space == Space::Image ? c : 0, options_.time, q_};
      const std::string where = space == Space::Image ? " in camera " + std::to_string(c) : "";
      std::vector<double> e0;
      if (!evaluate_ok(ctx, e0, "evaluate" + where)) continue;
      for (std::size_t i = 0; i < rows_; ++i)
        if (!std::isfinite(e0[i]))
          fail("evaluate" + where + ": row " + std::to_string(i) + " is " + number(e0[i]));
      std::vector<double> e1;
      if (evaluate_ok(ctx, e1, "evaluate (again)" + where))
        for (std::size_t i = 0; i < rows_; ++i)
          if (!(e1[i] == e0[i]) && std::isfinite(e0[i])) {
            fail("evaluate" + where + " is not repeatable: row " + std::to_string(i) + " gave " +
                 number(e0[i]) + " then " + number(e1[i]));
            break;
          }
      if (space == Space::Image) check_image(ctx, where);
      check_rate(ctx, where);
    }
    if (space == Space::Cartesian) check_cartesian();
    if (space == Space::Joint) check_joint();
    check_same_as();
  }

 private:
  void fail(std::string what) {
    report_.ok = false;
    report_.failures.push_back(std::move(what));
  }

  // Calls f(out) guarded against exceptions and writes past `n` values; nothing when it threw.
  std::optional<EvalResult> guarded(const std::string& what, std::size_t n,
                                    std::vector<double>& out,
                                    const std::function<EvalResult(double*)>& f) {
    out.assign(n + kGuard, kSentinel);
    EvalResult r;
    try {
      r = f(out.data());
    } catch (const std::exception& ex) {
      fail(what + " threw: " + ex.what());
      return std::nullopt;
    } catch (...) {
      fail(what + " threw");
      return std::nullopt;
    }
    for (std::size_t i = n; i < n + kGuard; ++i)
      if (!(out[i] == kSentinel)) {
        fail(what + " wrote past its " + std::to_string(n) + " values");
        break;
      }
    out.resize(n);
    return r;
  }

  std::optional<EvalResult> evaluate(const EvalContext& ctx, std::vector<double>& e,
                                     const std::string& what) {
    return located(guarded(what, rows_, e, [&](double* out) { return p_.evaluate(ctx, out); }),
                   ctx);
  }

  // A primitive's result does not know its camera (Task fills it in); neither does ours.
  static std::optional<EvalResult> located(std::optional<EvalResult> r, const EvalContext& ctx) {
    if (r) r->camera = ctx.camera;
    return r;
  }

  // Evaluates and requires Ok.
  bool evaluate_ok(const EvalContext& ctx, std::vector<double>& e, const std::string& what) {
    const auto r = evaluate(ctx, e, what);
    if (!r) return false;
    if (!r->ok()) {
      fail(what + " gave " + r->message() +
           "; check_primitive needs inputs where the term is defined");
      return false;
    }
    return true;
  }

  // Compares an analytic block (rows_ x cols, row-major) with its numeric estimate.
  void compare(const std::string& what, std::size_t cols, const std::vector<double>& analytic,
               const std::vector<double>& numeric,
               const std::function<std::string(std::size_t)>& column) {
    double scale = options_.unit_scale;
    for (std::size_t k = 0; k < rows_ * cols; ++k) {
      if (!std::isfinite(analytic[k]) || !std::isfinite(numeric[k])) {
        fail(what + ", row " + std::to_string(k / cols) + ", " + column(k % cols) + ": analytic " +
             number(analytic[k]) + ", numeric " + number(numeric[k]));
        return;
      }
      scale = std::max({scale, std::abs(analytic[k]), std::abs(numeric[k])});
    }
    std::size_t worst = 0;
    double error = 0.0;
    for (std::size_t k = 0; k < rows_ * cols; ++k) {
      const double d = std::abs(analytic[k] - numeric[k]) / scale;
      if (d > error) {
        error = d;
        worst = k;
      }
    }
    ++report_.blocks;
    const std::string at =
        what + ", row " + std::to_string(worst / cols) + ", " + column(worst % cols);
    if (error >= report_.worst_relative_error) {
      report_.worst_relative_error = error;
      report_.worst = at;
    }
    if (error > options_.tolerance)
      fail(at + ": analytic " + number(analytic[worst]) + ", numeric " + number(numeric[worst]) +
           " (relative error " + number(error) + ", tolerance " + number(options_.tolerance) + ")");
  }

  // Central difference of evaluate() between two contexts, into column `col` of d (rows_ x cols).
  bool difference(const EvalContext& plus, const EvalContext& minus, double h, std::size_t col,
                  std::size_t cols, std::vector<double>& d, const std::string& what) {
    std::vector<double> ep, em;
    if (!evaluate_ok(plus, ep, "evaluate at +h for " + what)) return false;
    if (!evaluate_ok(minus, em, "evaluate at -h for " + what)) return false;
    for (std::size_t i = 0; i < rows_; ++i) d[i * cols + col] = (ep[i] - em[i]) / (2.0 * h);
    return true;
  }

  void check_image(const EvalContext& ctx, const std::string& where) {
    const std::size_t c = ctx.camera;
    const std::vector<std::string> names = p_.features();
    for (const std::string& f : names) {
      const vpImagePoint* p = views_[c].find(f);
      if (p == nullptr) {
        fail("feature '" + f + "' is not visible" + where +
             "; give views where every feature is visible");
        continue;
      }
      const std::string what = "error_gradient of '" + f + "'" + where;
      std::vector<double> analytic;
      const auto r = located(guarded(what, 2 * rows_, analytic,
                                     [&](double* d) { return p_.error_gradient(ctx, f, d); }),
                             ctx);
      if (r && !r->ok()) fail(what + " gave " + r->message());
      if (r && r->ok()) {
        std::vector<double> numeric(2 * rows_);
        bool done = true;
        for (int axis = 0; axis < 2 && done; ++axis) {
          const double x = axis == 0 ? p->get_u() : p->get_v();
          const double h = step(x);
          Views plus = views_, minus = views_;
          vpImagePoint pp = *p, pm = *p;
          if (axis == 0) {
            pp.set_u(x + h);
            pm.set_u(x - h);
          } else {
            pp.set_v(x + h);
            pm.set_v(x - h);
          }
          plus[c].set(f, pp);
          minus[c].set(f, pm);
          done = difference({plus, c, ctx.time, q_}, {minus, c, ctx.time, q_}, h,
                            static_cast<std::size_t>(axis), 2, numeric, what);
        }
        if (done)
          compare(what, 2, analytic, numeric,
                  [](std::size_t k) { return k == 0 ? "d/du" : "d/dv"; });
      }
      if (!options_.check_missing_inputs) continue;
      Views erased = views_;
      erased[c].erase(f);
      const EvalContext ectx{erased, c, ctx.time, q_};
      std::vector<double> e;
      if (const auto m = evaluate(ectx, e, "evaluate without '" + f + "'" + where)) {
        if (m->status != EvalStatus::FeatureMissing)
          fail("evaluate without '" + f + "'" + where + " gave " + m->message() +
               ", not feature missing");
        else if (m->feature != f)
          fail("evaluate without '" + f + "'" + where + " named the missing feature '" +
               m->feature + "'");
      }
      std::vector<double> d;
      if (const auto m = guarded(what + " without it", 2 * rows_, d,
                                 [&](double* out) { return p_.error_gradient(ectx, f, out); });
          m && m->ok())
        fail(what + " is Ok while the feature is not visible");
    }
    // A feature the term does not read: zero gradient.
    std::string other = "check_primitive:unread";
    while (std::find(names.begin(), names.end(), other) != names.end()) other += "_";
    std::vector<double> d;
    const std::string what = "error_gradient of a feature the term does not read" + where;
    if (const auto r =
            located(guarded(what, 2 * rows_, d,
                            [&](double* out) { return p_.error_gradient(ctx, other, out); }),
                    ctx)) {
      if (!r->ok())
        fail(what + " gave " + r->message());
      else if (std::any_of(d.begin(), d.end(), [](double x) { return x != 0.0; }))
        fail(what + " is not zero");
    }
  }

  void check_rate(const EvalContext& ctx, const std::string& where) {
    const std::string what =
        std::string("error_rate") + where +
        (p_.time_varying() ? "" : " (the term does not declare itself time_varying)");
    std::vector<double> analytic;
    const auto r = located(
        guarded(what, rows_, analytic, [&](double* out) { return p_.error_rate(ctx, out); }), ctx);
    if (!r) return;
    if (!r->ok()) return fail(what + " gave " + r->message());
    const double h = step(ctx.time);
    std::vector<double> numeric(rows_);
    if (difference({ctx.views, ctx.camera, ctx.time + h, q_},
                   {ctx.views, ctx.camera, ctx.time - h, q_}, h, 0, 1, numeric, what))
      compare(what, 1, analytic, numeric, [](std::size_t) { return "d/dt"; });
  }

  void check_cartesian() {
    const EvalContext ctx{views_, 0, options_.time, q_};
    const std::string frame = p_.twist_frame();
    if (frame.empty()) fail("twist_frame() is empty for a Cartesian term");
    if (options_.moving_poses.empty())
      return fail(
          "a Cartesian term needs CheckOptions::moving_poses: the poses its frame's twist moves");
    for (const MovingPose& m : options_.moving_poses)
      if (views_.pose(m.name) == nullptr)
        return fail("the moving pose '" + m.name + "' is not in the views");
    const std::string what = "twist_jacobian against the twist of '" + frame + "'";
    std::vector<double> analytic;
    const auto r =
        guarded(what, 6 * rows_, analytic, [&](double* J) { return p_.twist_jacobian(ctx, J); });
    if (r && r->status == EvalStatus::NotAvailable) {
      if (options_.require_jacobian) fail(what + " is not available");
    } else if (r && !r->ok()) {
      fail(what + " gave " + r->message());
    } else if (r) {
      const double h = step(0.0);
      std::vector<double> numeric(6 * rows_);
      bool done = true;
      for (unsigned k = 0; k < 6 && done; ++k) {
        Views plus = views_, minus = views_;
        for (const MovingPose& m : options_.moving_poses) {
          const vpHomogeneousMatrix& M = *views_.pose(m.name);
          vpColVector xi(6, 0.0);
          xi[k] = h;
          const vpHomogeneousMatrix step_plus = vpExponentialMap::direct(xi);
          xi[k] = -h;
          const vpHomogeneousMatrix step_minus = vpExponentialMap::direct(xi);
          if (m.side == PoseSide::Child) {
            plus.set_pose(m.name, M * step_plus);
            minus.set_pose(m.name, M * step_minus);
          } else {
            plus.set_pose(m.name, step_plus.inverse() * M);
            minus.set_pose(m.name, step_minus.inverse() * M);
          }
        }
        done =
            difference({plus, 0, ctx.time, q_}, {minus, 0, ctx.time, q_}, h, k, 6, numeric, what);
      }
      if (done)
        compare(what, 6, analytic, numeric,
                [](std::size_t k) { return std::string(kTwistAxis[k]); });
    }
    if (!options_.check_missing_inputs) return;
    for (const MovingPose& m : options_.moving_poses) {
      const Views erased = without_pose(views_, m.name);
      std::vector<double> e;
      const std::string ewhat = "evaluate without the pose '" + m.name + "'";
      if (const auto s = evaluate({erased, 0, ctx.time, q_}, e, ewhat)) {
        if (s->status != EvalStatus::PoseMissing)
          fail(ewhat + " gave " + s->message() + ", not pose missing");
        else if (s->feature != m.name)
          fail(ewhat + " named the missing pose '" + s->feature + "'");
      }
    }
  }

  void check_joint() {
    if (q_.size() == 0) return fail("a Joint term needs a joint readout q");
    const std::size_t dof = q_.size();
    const EvalContext ctx{views_, 0, options_.time, q_};
    const std::string what = "joint_jacobian";
    std::vector<double> analytic;
    const auto r =
        guarded(what, rows_ * dof, analytic, [&](double* J) { return p_.joint_jacobian(ctx, J); });
    if (r && r->status == EvalStatus::NotAvailable) {
      if (options_.require_jacobian) fail(what + " is not available");
    } else if (r && !r->ok()) {
      fail(what + " gave " + r->message());
    } else if (r) {
      std::vector<double> numeric(rows_ * dof);
      bool done = true;
      for (unsigned j = 0; j < dof && done; ++j) {
        const double h = step(q_[j]);
        vpColVector qp = q_, qm = q_;
        qp[j] += h;
        qm[j] -= h;
        done = difference({views_, 0, ctx.time, qp}, {views_, 0, ctx.time, qm}, h, j, dof, numeric,
                          what);
      }
      if (done)
        compare(what, dof, analytic, numeric,
                [](std::size_t j) { return "d/dq[" + std::to_string(j) + "]"; });
    }
    if (!options_.check_missing_inputs) return;
    vpColVector longer(static_cast<unsigned>(dof + 1), 0.0);
    for (unsigned j = 0; j < dof; ++j) longer[j] = q_[j];
    const vpColVector none;
    for (const vpColVector* bad : {static_cast<const vpColVector*>(&longer), &none}) {
      std::vector<double> e;
      const std::string ewhat =
          "evaluate with a joint readout of size " + std::to_string(bad->size());
      if (const auto s = evaluate({views_, 0, ctx.time, *bad}, e, ewhat);
          s && s->status != EvalStatus::JointsMissing)
        fail(ewhat + " gave " + s->message() + ", not joints missing");
    }
  }

  void check_same_as() {
    auto same = [&](const Primitive& a, const Primitive& b,
                    const std::string& what) -> std::optional<bool> {
      try {
        return a.same_as(b);
      } catch (...) {
        fail(what + " threw");
        return std::nullopt;
      }
    };
    if (const auto s = same(p_, p_, "same_as(itself)"); s && !*s) fail("same_as(itself) is false");
    if (options_.equal != nullptr) {
      if (const auto s = same(p_, *options_.equal, "same_as(equal)"); s && !*s)
        fail("same_as is false for the equal primitive " + options_.equal->name());
      if (const auto s = same(*options_.equal, p_, "equal.same_as"); s && !*s)
        fail("the equal primitive " + options_.equal->name() + " is not same_as this one");
    }
    if (options_.different != nullptr) {
      if (const auto s = same(p_, *options_.different, "same_as(different)"); s && *s)
        fail("same_as is true for the different primitive " + options_.different->name());
      if (const auto s = same(*options_.different, p_, "different.same_as"); s && *s)
        fail("the different primitive " + options_.different->name() + " is same_as this one");
    }
  }

  const Primitive& p_;
  const Views& views_;
  const vpColVector& q_;
  const CheckOptions& options_;
  CheckReport& report_;
  std::size_t rows_{0};
};

}  // namespace

std::string CheckReport::message() const {
  if (ok) {
    return "ok: " + std::to_string(blocks) + " derivative blocks, worst relative error " +
           number(worst_relative_error) + (worst.empty() ? "" : " (" + worst + ")");
  }
  std::string s = failures.empty() ? "failed" : failures.front();
  if (failures.size() > 1) s += " (and " + std::to_string(failures.size() - 1) + " more)";
  return s;
}

CheckReport check_primitive(const Primitive& primitive, const Views& views, const vpColVector& q,
                            const CheckOptions& options) {
  CheckReport report;
  Checker checker(primitive, views, q, options, report);
  try {
    checker.run();
  } catch (const std::exception& ex) {
    report.ok = false;
    report.failures.push_back(std::string("the primitive threw: ") + ex.what());
  } catch (...) {
    report.ok = false;
    report.failures.push_back("the primitive threw");
  }
  return report;
}

}  // namespace vistask::tasks::testing
