#include <vistask/report/overlay.hpp>

#include <algorithm>
#include <cmath>

#include <visp3/core/vpFont.h>
#include <visp3/core/vpImageDraw.h>

#include <vistask/tasks/image_line.hpp>

namespace vistask::report {

namespace {

const vpFont& font() {
  static const vpFont f(14);
  return f;
}

bool inside(const vpImage<vpRGBa>& I, const vpImagePoint& p, double margin) {
  return p.get_u() >= margin && p.get_v() >= margin && p.get_u() <= I.getWidth() - 1 - margin &&
         p.get_v() <= I.getHeight() - 1 - margin;
}

// The part of segment a-b inside the image (Liang-Barsky), if any.
bool clip(const vpImage<vpRGBa>& I, vpImagePoint& a, vpImagePoint& b) {
  const double du = b.get_u() - a.get_u(), dv = b.get_v() - a.get_v();
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-du, du, -dv, dv};
  const double q[4] = {a.get_u(), I.getWidth() - 1.0 - a.get_u(), a.get_v(),
                       I.getHeight() - 1.0 - a.get_v()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const vpImagePoint a0 = a;
  a = vpImagePoint(a0.get_v() + t0 * dv, a0.get_u() + t0 * du);
  b = vpImagePoint(a0.get_v() + t1 * dv, a0.get_u() + t1 * du);
  return true;
}

bool finite(const vpImagePoint& p) {
  return std::isfinite(p.get_u()) && std::isfinite(p.get_v());
}

}  // namespace

const vpColor& legend_panel_colour() {
  static const vpColor c(20, 28, 60);
  return c;
}

const std::vector<vpColor>& trajectory_colours() {
  static const std::vector<vpColor> c = {vpColor(230, 40, 40),   vpColor(255, 150, 0),
                                         vpColor(240, 60, 200),  vpColor(0, 190, 230),
                                         vpColor(180, 110, 255), vpColor(255, 230, 0)};
  return c;
}

const vpColor& target_colour() {
  static const vpColor c(0, 200, 60);
  return c;
}

const vpColor& line_colour() {
  static const vpColor c(60, 120, 255);
  return c;
}

void draw_segment(vpImage<vpRGBa>& I, vpImagePoint a, vpImagePoint b, const vpColor& colour,
                  unsigned thickness, bool dotted) {
  if (!finite(a) || !finite(b) || !clip(I, a, b)) return;
  if (dotted)
    vpImageDraw::drawDottedLine(I, a, b, colour, thickness);
  else
    vpImageDraw::drawLine(I, a, b, colour, thickness);
}

void draw_mark(vpImage<vpRGBa>& I, Mark mark, const vpImagePoint& p, const vpColor& colour,
               unsigned size, unsigned thickness) {
  if (!finite(p)) return;
  const double h = size / 2.0;
  switch (mark) {
    case Mark::Cross:
      draw_segment(I, {p.get_v() - h, p.get_u()}, {p.get_v() + h, p.get_u()}, colour, thickness);
      draw_segment(I, {p.get_v(), p.get_u() - h}, {p.get_v(), p.get_u() + h}, colour, thickness);
      break;
    case Mark::Circle:
      if (inside(I, p, h + thickness))
        vpImageDraw::drawCircle(I, p, std::max(1u, size / 2), colour, thickness);
      break;
    case Mark::Square: {
      const vpImagePoint a(p.get_v() - h, p.get_u() - h), b(p.get_v() - h, p.get_u() + h),
          c(p.get_v() + h, p.get_u() + h), d(p.get_v() + h, p.get_u() - h);
      draw_segment(I, a, b, colour, thickness);
      draw_segment(I, b, c, colour, thickness);
      draw_segment(I, c, d, colour, thickness);
      draw_segment(I, d, a, colour, thickness);
      break;
    }
    case Mark::Line:
      draw_segment(I, {p.get_v(), p.get_u() - h}, {p.get_v(), p.get_u() + h}, colour, thickness);
      break;
    case Mark::Dot:
      for (unsigned r = 1; r <= size / 2; ++r)
        if (inside(I, p, r + 1.0)) vpImageDraw::drawCircle(I, p, r, colour, 1);
      if (inside(I, p, 0.0))
        I[static_cast<unsigned>(p.get_v())][static_cast<unsigned>(p.get_u())] =
            vpRGBa(colour.R, colour.G, colour.B);
      break;
  }
}

namespace {

// ViSP 3.5's vpFont::drawText corrupts its heap on some strings (a descender beside a digit,
// "p1", "q0"): its text box is smaller than the glyphs it then copies. Each glyph is drawn
// alone instead (a one-glyph box is its own), placed on a common baseline from the font's
// cap and x heights.
double glyph_top(char c, double baseline, double cap, double x_height, double h) {
  static const std::string descending = "gpqy", small = "acemnorsuvwxz";
  if (descending.find(c) != std::string::npos || small.find(c) != std::string::npos)
    return baseline - x_height;
  switch (c) {
    case 'j':
    case '(':
    case ')':
    case '[':
    case ']':
    case '{':
    case '}':
    case '|':
      return baseline - cap - 1.0;
    case '-':
    case '+':
    case '=':
    case '~':
    case '*':
      return baseline - 0.5 * x_height - 0.5 * h;
    case '_':
      return baseline + 1.0;
    case ',':
    case ';':
      return baseline - 0.6 * h;
    case '\'':
    case '"':
    case '^':
      return baseline - cap;
    default:
      return baseline - h;
  }
}

// The advance of each printable glyph [px]: a measured box does not count the space a glyph
// leaves after it (nor a space at all), the difference of "x" c "x" and "xx" does.
double advance(char c) {
  static const std::vector<double> table = [] {
    std::vector<double> t(128, 0.0);
    const double xx = font().getMeasure("xx").get_u();
    for (int k = 32; k < 127; ++k)
      t[static_cast<std::size_t>(k)] =
          font().getMeasure("x" + std::string(1, static_cast<char>(k)) + "x").get_u() - xx;
    return t;
  }();
  const auto k = static_cast<unsigned char>(c);
  return k < 128 ? table[k] : 0.0;
}

double text_width(const std::string& text) {
  double w = 0.0;
  for (char c : text) w += advance(c);
  return w;
}

}  // namespace

vpImagePoint text_size(const std::string& text) {
  if (text.empty()) return {0.0, 0.0};
  const double cap = font().getMeasure("H").get_v();
  const double descent = font().getMeasure("p").get_v() - font().getMeasure("x").get_v();
  return {cap + descent + 3.0, text_width(text) + 3.0};
}

void draw_text(vpImage<vpRGBa>& I, const std::string& text, const vpImagePoint& at,
               const vpColor& colour) {
  if (text.empty() || !finite(at)) return;
  const vpImagePoint size = text_size(text);  // (height, width)
  vpImagePoint p = at;
  p.set_u(std::clamp(p.get_u(), 0.0, std::max(0.0, I.getWidth() - 1.0 - size.get_u())));
  p.set_v(std::clamp(p.get_v(), 0.0, std::max(0.0, I.getHeight() - 1.0 - size.get_v())));
  vpImageDraw::drawRectangle(I, vpRect(p.get_u(), p.get_v(), size.get_u(), size.get_v()),
                             legend_panel_colour(), true);
  const double cap = font().getMeasure("H").get_v(), x_height = font().getMeasure("x").get_v();
  const double baseline = p.get_v() + 1.0 + cap;
  double pen = p.get_u() + 1.0;
  for (const char c : text) {
    const double u = pen;
    pen += advance(c);
    if (c < 33 || c > 126) continue;  // spaces carry no glyph; others are not in the font
    const std::string glyph(1, c);
    const double h = font().getMeasure(glyph).get_v();
    const double top = std::max(0.0, glyph_top(c, baseline, cap, x_height, h));
    if (u + font().getMeasure(glyph).get_u() >= I.getWidth() || top + h >= I.getHeight()) continue;
    font().drawText(I, glyph, vpImagePoint(top, u), colour);
  }
}

vpRect legend_box(const vpImage<vpRGBa>& I, const std::vector<LegendEntry>& entries,
                  const std::string& title, Corner corner) {
  const double row = 20.0, pad = 6.0, mark_w = 28.0;
  double width = 0.0;
  for (const LegendEntry& e : entries) width = std::max(width, mark_w + text_size(e.text).get_u());
  if (!title.empty()) width = std::max(width, text_size(title).get_u());
  width += 2 * pad;
  const double lines = static_cast<double>(entries.size() + (title.empty() ? 0 : 1));
  const double height = lines * row + 2 * pad;
  width = std::min(width, I.getWidth() - 8.0);
  const bool right = corner == Corner::TopRight || corner == Corner::BottomRight;
  const bool bottom = corner == Corner::BottomLeft || corner == Corner::BottomRight;
  const double left = right ? I.getWidth() - 4.0 - width : 4.0;
  const double top = bottom ? I.getHeight() - 4.0 - height : 4.0;
  return vpRect(left, top, width, height);
}

vpRect draw_legend(vpImage<vpRGBa>& I, const std::vector<LegendEntry>& entries,
                   const std::string& title, Corner corner) {
  const double row = 20.0, pad = 6.0, mark_w = 28.0;
  const vpRect box = legend_box(I, entries, title, corner);
  const double left = box.getLeft(), top = box.getTop();
  vpImageDraw::drawRectangle(I, box, legend_panel_colour(), true);
  double v = top + pad;
  if (!title.empty()) {
    draw_text(I, title, {v + 2, left + pad}, vpColor::white);
    v += row;
  }
  for (const LegendEntry& e : entries) {
    const vpImagePoint mark(v + row / 2.0, left + pad + 10.0);
    if (e.mark == Mark::Line)
      draw_segment(I, {mark.get_v(), mark.get_u() - 9}, {mark.get_v(), mark.get_u() + 9}, e.colour,
                   2);
    else
      draw_mark(I, e.mark, mark, e.colour, 12, 2);
    draw_text(I, e.text, {v + 2, left + pad + mark_w}, vpColor::white);
    v += row;
  }
  return box;
}

vpRect draw_feature_overlay(vpImage<vpRGBa>& I, const vs::Trace& trace, std::size_t camera,
                            const FeatureOverlay& o, const std::string& caption) {
  std::vector<LegendEntry> legend;
  const auto& colours = trajectory_colours();
  const tasks::CameraView* last = nullptr;
  for (auto it = trace.rows().rbegin(); it != trace.rows().rend(); ++it)
    if (camera < it->views.camera_count()) {
      last = &it->views[camera];
      break;
    }

  // Lines through features, across the image.
  for (const auto& [a, b] : o.lines) {
    const vpImagePoint *pa = last ? last->find(a) : nullptr, *pb = last ? last->find(b) : nullptr;
    if (!pa || !pb) continue;
    const vpImagePoint d(pb->get_v() - pa->get_v(), pb->get_u() - pa->get_u());
    const double n = std::hypot(d.get_u(), d.get_v());
    if (!(n > 1e-9)) continue;
    const double far = 4.0 * (I.getWidth() + I.getHeight()) / n;
    draw_segment(I, {pa->get_v() - far * d.get_v(), pa->get_u() - far * d.get_u()},
                 {pa->get_v() + far * d.get_v(), pa->get_u() + far * d.get_u()}, line_colour(), 1);
    const vpImagePoint mid(0.5 * (pa->get_v() + pb->get_v()), 0.5 * (pa->get_u() + pb->get_u()));
    draw_text(I, a + "-" + b, {mid.get_v() + 4, mid.get_u() + 6}, line_colour());
  }
  if (!o.lines.empty()) legend.push_back({Mark::Line, line_colour(), "line through two features"});

  // Targets: observed ones and desired positions.
  for (const auto& name : o.targets)
    if (const vpImagePoint* p = last ? last->find(name) : nullptr) {
      draw_mark(I, Mark::Cross, *p, target_colour(), 14, 2);
      draw_text(I, name, {p->get_v() + 6, p->get_u() + 8}, target_colour());
    }
  for (const auto& [name, p] : o.desired) {
    draw_mark(I, Mark::Cross, p, target_colour(), 14, 2);
    draw_text(I, name, {p.get_v() + 6, p.get_u() + 8}, target_colour());
  }
  if (!o.targets.empty() || !o.desired.empty())
    legend.push_back({Mark::Cross, target_colour(), "target"});

  // Trajectories: path, start, now, name.
  for (std::size_t k = 0; k < o.tracked.size(); ++k) {
    const std::string& name = o.tracked[k];
    const vpColor& c = colours[k % colours.size()];
    const vpImagePoint* prev = nullptr;
    const vpImagePoint* first = nullptr;
    for (const auto& row : trace.rows()) {
      if (camera >= row.views.camera_count()) continue;
      const vpImagePoint* p = row.views[camera].find(name);
      if (!p) continue;
      if (!first) first = p;
      if (prev) draw_segment(I, *prev, *p, c, 1);
      prev = p;
    }
    if (first) draw_mark(I, Mark::Square, *first, c, 8, 1);
    if (prev) {
      draw_mark(I, Mark::Circle, *prev, c, 10, 2);
      draw_text(I, name, {prev->get_v() - 20, prev->get_u() + 8}, c);
    }
    legend.push_back({Mark::Line, c, name + " trajectory"});
  }
  if (!o.tracked.empty()) {
    legend.push_back({Mark::Square, vpColor::white, "start"});
    legend.push_back({Mark::Circle, vpColor::white, "current (last step)"});
  }
  // The legend goes in the corner that hides the fewest observed points of the run (ties: top
  // right, top left, bottom right, bottom left).
  Corner best = Corner::TopRight;
  std::size_t fewest = static_cast<std::size_t>(-1);
  for (Corner c : {Corner::TopRight, Corner::TopLeft, Corner::BottomRight, Corner::BottomLeft}) {
    // With a margin for the labels beside the points.
    const vpRect tight = legend_box(I, legend, caption, c);
    const vpRect box(tight.getLeft() - 40, tight.getTop() - 30, tight.getWidth() + 80,
                     tight.getHeight() + 60);
    std::size_t hidden = 0;
    for (const auto& row : trace.rows())
      if (camera < row.views.camera_count())
        for (const auto& kv : row.views[camera].points()) hidden += box.isInside(kv.second);
    for (const auto& d : o.desired) hidden += box.isInside(d.second);
    if (hidden < fewest) fewest = hidden, best = c;
  }
  return draw_legend(I, legend, caption, best);
}

}  // namespace vistask::report
