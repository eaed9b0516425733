#include <vistask/perception/quad_refinement.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <vistask/core/error.hpp>

namespace vistask::perception {

namespace {

struct P2 {
  double u, v;
};
P2 operator+(P2 a, P2 b) {
  return {a.u + b.u, a.v + b.v};
}
P2 operator-(P2 a, P2 b) {
  return {a.u - b.u, a.v - b.v};
}
P2 operator*(double s, P2 a) {
  return {s * a.u, s * a.v};
}
double dot(P2 a, P2 b) {
  return a.u * b.u + a.v * b.v;
}
double cross(P2 a, P2 b) {
  return a.u * b.v - a.v * b.u;
}

// Bilinear grey level at (u, v) (pixel centres on integers); false outside the image.
bool sample(const vpImage<unsigned char>& I, double u, double v, double& out) {
  const int W = static_cast<int>(I.getWidth()), H = static_cast<int>(I.getHeight());
  if (!(u >= 0.0 && v >= 0.0 && u <= W - 1.0 && v <= H - 1.0)) return false;
  const int j = std::min(static_cast<int>(u), W - 2), i = std::min(static_cast<int>(v), H - 2);
  if (j < 0 || i < 0) return false;
  const double a = u - j, b = v - i;
  const unsigned char* r0 = I[i];
  const unsigned char* r1 = I[i + 1];
  out = (1 - b) * ((1 - a) * r0[j] + a * r0[j + 1]) + b * ((1 - a) * r1[j] + a * r1[j + 1]);
  return true;
}

// A line n . p = c with n unit.
struct Line {
  P2 n;
  double c;
};

}  // namespace

void QuadRefinementParams::validate() const {
  const std::string who = "QuadRefinementParams: ";
  auto positive = [&](double x, const char* name) {
    if (!(x > 0.0) || !std::isfinite(x))
      throw Error(who + name + " = " + format_value(x) + " is not > 0");
  };
  positive(cells_across, "cells_across");
  positive(max_half_width_px, "max_half_width_px");
  positive(min_cell_px, "min_cell_px");
  positive(max_shift_px, "max_shift_px");
  if (!(end_margin >= 0.0 && end_margin < 0.5))
    throw Error(who + "end_margin = " + format_value(end_margin) + " is not in [0, 0.5)");
  if (max_profiles < 4)
    throw Error(who + "max_profiles = " + std::to_string(max_profiles) + " is below 4");
  if (!(min_contrast >= 0.0) || !std::isfinite(min_contrast))
    throw Error(who + "min_contrast = " + format_value(min_contrast) + " is not >= 0");
}

std::string to_string(QuadRefinement r) {
  switch (r) {
    case QuadRefinement::Refined:
      return "Refined";
    case QuadRefinement::TooSmall:
      return "TooSmall";
    case QuadRefinement::TooFewProfiles:
      return "TooFewProfiles";
    case QuadRefinement::Rejected:
      return "Rejected";
  }
  return "?";
}

QuadRefinement refine_quad_corners(const vpImage<unsigned char>& I,
                                   std::array<vpImagePoint, 4>& corners,
                                   const QuadRefinementParams& params) {
  QuadRefinementWorkspace workspace;
  return refine_quad_corners(I, corners, params, workspace);
}

QuadRefinement refine_quad_corners(const vpImage<unsigned char>& I,
                                   std::array<vpImagePoint, 4>& corners,
                                   const QuadRefinementParams& params,
                                   QuadRefinementWorkspace& ws) {
  std::array<P2, 4> c;
  for (int k = 0; k < 4; ++k) c[k] = {corners[k].get_u(), corners[k].get_v()};
  const P2 centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);

  double shortest = INFINITY;
  for (int k = 0; k < 4; ++k) {
    const P2 d = c[(k + 1) % 4] - c[k];
    shortest = std::min(shortest, std::sqrt(dot(d, d)));
  }
  if (!std::isfinite(shortest)) return QuadRefinement::TooSmall;
  const double cell = shortest / params.cells_across;
  if (cell < params.min_cell_px) return QuadRefinement::TooSmall;
  const double w = std::min(params.max_half_width_px, 0.5 * cell - 0.5);
  // The profile covers [-w, w] in m samples of step 2w/m (about 0.25 px), each at the
  // centre of its step: the area below is then exact for a piecewise-linear profile.
  const int m = static_cast<int>(std::ceil(2.0 * w / 0.25));
  const double step = 2.0 * w / m;
  const double end = std::min(1.0, 0.5 * w);  // the level windows at each end [px]

  std::array<Line, 4> lines;
  std::vector<double>&ts = ws.ts, &es = ws.es, &f = ws.profile;
  f.resize(static_cast<std::size_t>(m));
  for (int k = 0; k < 4; ++k) {
    const P2 a = c[k], b = c[(k + 1) % 4];
    const P2 ab = b - a;
    const double L = std::sqrt(dot(ab, ab));
    const P2 d = (1.0 / L) * ab;
    P2 n{-d.v, d.u};
    if (dot(n, 0.5 * (a + b) - centre) < 0) n = -1.0 * n;  // outwards: dark to bright
    const double t0 = std::max(params.end_margin * L, w + 1.0), t1 = L - t0;
    if (!(t1 > t0)) return QuadRefinement::TooFewProfiles;
    const int count = std::clamp(static_cast<int>(t1 - t0), 4, params.max_profiles);
    ts.clear();
    es.clear();
    for (int s = 0; s < count; ++s) {
      const double t = t0 + (t1 - t0) * (s + 0.5) / count;
      const P2 p = a + t * d;
      bool inside = true;
      for (int j = 0; j < m && inside; ++j)
        inside = sample(I, p.u + (-w + (j + 0.5) * step) * n.u, p.v + (-w + (j + 0.5) * step) * n.v,
                        f[j]);
      if (!inside) continue;
      double lo = 0, hi = 0;
      int nlo = 0, nhi = 0;
      for (int j = 0; j < m; ++j) {
        const double s_j = -w + (j + 0.5) * step;
        if (s_j < -w + end) lo += f[j], ++nlo;
        if (s_j > w - end) hi += f[j], ++nhi;
      }
      lo /= nlo;
      hi /= nhi;
      if (!(hi - lo >= params.min_contrast)) continue;
      double area = 0;  // length of the window on the bright side
      for (int j = 0; j < m; ++j) area += std::clamp((f[j] - lo) / (hi - lo), 0.0, 1.0) * step;
      ts.push_back(t);
      es.push_back(w - area);  // edge position along n from the sample line
    }
    if (ts.size() < 4) return QuadRefinement::TooFewProfiles;
    // e(t) = alpha + beta t by least squares, then once more without the profiles beyond
    // three robust sigmas (a data cell or a neighbour reaching into a window).
    auto fit = [&](const std::vector<char>& use, double& alpha, double& beta) {
      double S = 0, St = 0, Se = 0, Stt = 0, Ste = 0;
      for (std::size_t i = 0; i < ts.size(); ++i) {
        if (!use[i]) continue;
        S += 1;
        St += ts[i];
        Se += es[i];
        Stt += ts[i] * ts[i];
        Ste += ts[i] * es[i];
      }
      const double det = S * Stt - St * St;
      if (!(S >= 4) || !(std::abs(det) > 0)) return false;
      beta = (S * Ste - St * Se) / det;
      alpha = (Se - beta * St) / S;
      return true;
    };
    std::vector<char>& use = ws.use;
    use.assign(ts.size(), 1);
    double alpha = 0, beta = 0;
    if (!fit(use, alpha, beta)) return QuadRefinement::TooFewProfiles;
    std::vector<double>& r = ws.residuals;
    r.resize(ts.size());
    for (std::size_t i = 0; i < ts.size(); ++i) r[i] = std::abs(es[i] - alpha - beta * ts[i]);
    std::vector<double>& sorted = ws.sorted;
    sorted.assign(r.begin(), r.end());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(3.0 * 1.4826 * sorted[sorted.size() / 2], 0.05);
    for (std::size_t i = 0; i < ts.size(); ++i) use[i] = r[i] <= limit;
    if (!fit(use, alpha, beta)) return QuadRefinement::TooFewProfiles;
    // Points a + t d + (alpha + beta t) n: a line through a + alpha n along d + beta n.
    const P2 q = a + alpha * n;
    P2 dir = d + beta * n;
    dir = (1.0 / std::sqrt(dot(dir, dir))) * dir;
    const P2 nn{-dir.v, dir.u};
    lines[k] = {nn, dot(nn, q)};
  }

  std::array<P2, 4> refined;
  for (int k = 0; k < 4; ++k) {
    // Corner k is where the edges k-1 and k meet.
    const Line& l1 = lines[(k + 3) % 4];
    const Line& l2 = lines[k];
    const double det = cross(l1.n, l2.n);
    if (!(std::abs(det) > 1e-9)) return QuadRefinement::Rejected;
    refined[k] = {(l1.c * l2.n.v - l2.c * l1.n.v) / det, (l1.n.u * l2.c - l2.n.u * l1.c) / det};
    const P2 shift = refined[k] - c[k];
    if (!(std::sqrt(dot(shift, shift)) <= params.max_shift_px)) return QuadRefinement::Rejected;
  }
  for (int k = 0; k < 4; ++k) corners[k] = vpImagePoint(refined[k].v, refined[k].u);
  return QuadRefinement::Refined;
}

}  // namespace vistask::perception
