#include <vistask/tasks/task.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include <vistask/core/error.hpp>

namespace vistask::tasks {

namespace {

void require_weight(double w, const std::string& where) {
  if (!std::isfinite(w) || !(w > 0.0)) {
    std::ostringstream msg;
    msg << where << ": row weight " << w << " must be finite and positive";
    throw Error(msg.str());
  }
}

// Rows of one term for a rig of `cameras` cameras.
std::size_t term_rows(const Term& t, std::size_t cameras) {
  return t.primitive->space() == Space::Image ? t.primitive->rows() * cameras : t.primitive->rows();
}

// The largest number of degrees of freedom one rigid body has.
constexpr std::size_t kBodyDof = 6;

}  // namespace

bool operator==(const Term& a, const Term& b) {
  if (a.weight != b.weight || a.dofs != b.dofs) return false;
  if (a.primitive == b.primitive) return true;
  return a.primitive && b.primitive && a.primitive->same_as(*b.primitive);
}

Task::Task(std::shared_ptr<const Primitive> primitive, double weight) {
  if (!primitive) throw Error("Task: the primitive is null");
  require_weight(weight, primitive->name());
  if (primitive->rows() == 0)
    throw Error("Task: primitive " + primitive->name() + " declares zero rows");
  levels_.push_back({Term{std::move(primitive), weight, {}}});
}

Task Task::weighted(double w) const {
  require_weight(w, "Task::weighted(" + name() + ")");
  Task t = *this;
  for (auto& level : t.levels_)
    for (auto& term : level) term.weight *= w;
  return t;
}

Task Task::only(const DofSelection& dofs) const {
  Task t = *this;
  for (auto& level : t.levels_)
    for (auto& term : level) term.dofs = dofs;
  return t;
}

Task operator&&(const Task& a, const Task& b) {
  Task t = a;
  if (t.levels_.size() < b.levels_.size()) t.levels_.resize(b.levels_.size());
  for (std::size_t i = 0; i < b.levels_.size(); ++i)
    t.levels_[i].insert(t.levels_[i].end(), b.levels_[i].begin(), b.levels_[i].end());
  return t;
}

Task operator>>(const Task& a, const Task& b) {
  Task t = a;
  t.levels_.insert(t.levels_.end(), b.levels_.begin(), b.levels_.end());
  return t;
}

bool operator==(const Task& a, const Task& b) {
  return a.levels_ == b.levels_;
}

const std::vector<Term>& Task::terms() const {
  static const std::vector<Term> none;
  return levels_.empty() ? none : levels_[0];
}

std::size_t Task::rows(std::size_t camera_count) const {
  std::size_t n = 0;
  for (std::size_t l = 0; l < levels_.size(); ++l) n += rows(l, camera_count);
  return n;
}

std::size_t Task::rows(std::size_t level, std::size_t camera_count) const {
  std::size_t n = 0;
  for (const auto& term : levels_.at(level)) n += term_rows(term, camera_count);
  return n;
}

std::vector<RowInfo> Task::row_info(std::size_t camera_count) const {
  std::vector<RowInfo> out;
  out.reserve(rows(camera_count));
  for (std::size_t l = 0; l < levels_.size(); ++l)
    for (std::size_t t = 0; t < levels_[l].size(); ++t) {
      const Primitive& p = *levels_[l][t].primitive;
      const bool image = p.space() == Space::Image;
      const std::size_t cameras = image ? camera_count : 1;
      for (std::size_t c = 0; c < cameras; ++c)
        for (std::size_t r = 0; r < p.rows(); ++r)
          out.push_back({l, t, image ? c : RowInfo::kNoCamera, r, p.unit()});
    }
  return out;
}

std::size_t Task::rank(std::size_t level, std::size_t camera_count, std::size_t dof) const {
  std::size_t body = 0, joints = 0;
  bool all_dofs = false;
  std::uint64_t used = 0;
  for (const auto& term : levels_.at(level)) {
    const std::size_t d = term.primitive->constrained_dof(camera_count);
    (term.primitive->space() == Space::Joint ? joints : body) += d;
    if (term.dofs.all()) {
      all_dofs = true;
    } else {
      for (unsigned i = 0; i < 64 && i < dof; ++i)
        if (term.dofs.selects(i)) used |= std::uint64_t{1} << i;
    }
  }
  std::size_t r = std::min(body, kBodyDof) + joints;
  r = std::min({r, rows(level, camera_count), dof});
  if (!all_dofs) {
    std::size_t usable = 0;
    for (unsigned i = 0; i < 64; ++i) usable += (used >> i) & 1u;
    r = std::min(r, usable);
  }
  return r;
}

std::vector<Unit> Task::units() const {
  std::vector<Unit> out;
  for (const auto& level : levels_)
    for (const auto& term : level)
      if (std::find(out.begin(), out.end(), term.primitive->unit()) == out.end())
        out.push_back(term.primitive->unit());
  return out;
}

Decidability Task::decidability() const {
  Decidability d = Decidability::Projective;
  for (const auto& level : levels_)
    for (const auto& term : level) d = strongest(d, term.primitive->decidability());
  return d;
}

std::vector<std::string> Task::features() const {
  std::vector<std::string> out;
  for (const auto& level : levels_)
    for (const auto& term : level)
      for (auto& f : term.primitive->features())
        if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(std::move(f));
  return out;
}

bool Task::time_varying() const {
  for (const auto& level : levels_)
    for (const auto& term : level)
      if (term.primitive->time_varying()) return true;
  return false;
}

bool Task::restricts_dofs() const {
  for (const auto& level : levels_)
    for (const auto& term : level)
      if (!term.dofs.all()) return true;
  return false;
}

void Task::validate(const std::vector<std::string>& known) const {
  for (const auto& level : levels_)
    for (const auto& term : level)
      for (const auto& f : term.primitive->features())
        if (std::find(known.begin(), known.end(), f) == known.end())
          throw Error("task " + term.primitive->name() + " names the unknown feature '" + f + "'");
}

std::string Task::name() const {
  std::string s;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    if (l > 0) s += " >> ";
    std::string level;
    for (const auto& term : levels_[l]) {
      if (!level.empty()) level += " && ";
      level += term.primitive->name();
    }
    s += levels_.size() > 1 && levels_[l].size() > 1 ? "(" + level + ")" : level;
  }
  return s.empty() ? "(empty task)" : s;
}

std::string Task::term_name(const RowInfo& row) const {
  return levels_.at(row.level).at(row.term).primitive->name();
}

std::string Task::component_name(const RowInfo& row) const {
  return levels_.at(row.level).at(row.term).primitive->component_name(row.component);
}

namespace {

// Calls f(term, ctx, out) for every term (per camera for image terms), writing rows() rows
// at out; then weights and checks them. Stops at the first failure.
template <class F>
EvalResult for_each_row_block(const std::vector<std::vector<Term>>& levels, const Views& views,
                              double time, const vpColVector& q, vpColVector& e, F&& f) {
  const std::size_t cameras = views.camera_count();
  double* out = e.data;
  for (const auto& level : levels)
    for (const auto& term : level) {
      const Primitive& p = *term.primitive;
      const std::size_t k = p.rows();
      const bool image = p.space() == Space::Image;
      const std::size_t n = image ? cameras : 1;
      for (std::size_t c = 0; c < n; ++c) {
        const EvalContext ctx{views, image ? c : 0, time, q};
        // Primitives are an open set and must not throw; one that does is named here.
        EvalResult r;
        try {
          r = f(p, ctx, out);
        } catch (const std::exception& ex) {
          r = EvalResult::threw(p.name(), ex.what());
        } catch (...) {
          r = EvalResult::threw(p.name(), "an exception that is not a std::exception");
        }
        if (r.ok()) {
          for (std::size_t i = 0; i < k; ++i) {
            if (!std::isfinite(out[i])) r = EvalResult::degenerate(p.name());
            out[i] *= term.weight;
          }
        }
        if (!r.ok()) {
          r.camera = image ? c : 0;
          r.term = p.name();
          if (e.size() > 0) e = 0.0;
          return r;
        }
        out += k;
      }
    }
  return {};
}

}  // namespace

EvalResult Task::evaluate(const Views& views, double time, const vpColVector& q,
                          vpColVector& e) const {
  const std::size_t n = rows(views.camera_count());
  if (e.size() != n) e.resize(static_cast<unsigned>(n), false);
  return for_each_row_block(
      levels_, views, time, q, e,
      [](const Primitive& p, const EvalContext& ctx, double* out) { return p.evaluate(ctx, out); });
}

EvalResult Task::evaluate(const Views& views, vpColVector& e) const {
  static const vpColVector no_joints;
  return evaluate(views, 0.0, no_joints, e);
}

EvalResult Task::error_rate(const Views& views, double time, const vpColVector& q,
                            vpColVector& de_dt) const {
  const std::size_t n = rows(views.camera_count());
  if (de_dt.size() != n) de_dt.resize(static_cast<unsigned>(n), false);
  return for_each_row_block(levels_, views, time, q, de_dt,
                            [](const Primitive& p, const EvalContext& ctx, double* out) {
                              return p.error_rate(ctx, out);
                            });
}

Task point_to_point(const std::string& a, const std::string& b) {
  return Task(std::make_shared<PointToPoint>(a, b));
}

Task point_to_target(const std::string& p, const Target& target) {
  return Task(std::make_shared<PointToTarget>(p, target));
}

Task point_to_line(const std::string& p, const std::string& a, const std::string& b) {
  return Task(std::make_shared<PointToLine>(p, a, b));
}

Task line_through_target(const std::string& a, const std::string& b, const Target& target) {
  return Task(std::make_shared<LineThroughTarget>(a, b, target));
}

Task line_to_line(const std::string& a1, const std::string& a2, const std::string& b1,
                  const std::string& b2) {
  return Task(std::make_shared<LineToLine>(a1, a2, b1, b2));
}

Task parallel_lines(const std::string& a1, const std::string& a2, const std::string& b1,
                    const std::string& b2) {
  return Task(std::make_shared<ParallelLines>(a1, a2, b1, b2));
}

double rms(const vpColVector& e) {
  if (e.size() == 0) return 0.0;
  double s = 0.0;
  for (unsigned i = 0; i < e.size(); ++i) s += e[i] * e[i];
  return std::sqrt(s / e.size());
}

PerUnit<double> rms_per_unit(const vpColVector& e, const std::vector<RowInfo>& rows,
                             std::size_t level_limit) {
  PerUnit<double> sum;
  PerUnit<std::size_t> count;
  const std::size_t n = std::min<std::size_t>(e.size(), rows.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (rows[i].level >= level_limit) continue;
    sum[rows[i].unit] += e[static_cast<unsigned>(i)] * e[static_cast<unsigned>(i)];
    ++count[rows[i].unit];
  }
  PerUnit<double> out;
  for (std::size_t u = 0; u < kUnitCount; ++u)
    out.values[u] = count.values[u] ? std::sqrt(sum.values[u] / count.values[u]) : 0.0;
  return out;
}

}  // namespace vistask::tasks
