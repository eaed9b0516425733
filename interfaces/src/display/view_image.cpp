#include <vistask/interfaces/display/view_image.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpRect.h>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>

namespace vistask::interfaces::display {

namespace {

bool finite(const vpImagePoint& p) {
  return std::isfinite(p.get_u()) && std::isfinite(p.get_v());
}

// Paints the pixels whose distance to c is in [r_in, r_out], clipped to the image. The
// caller's radii are overlay values: a non-finite or negative outer radius draws nothing.
void fill_annulus(vpImage<vpRGBa>& I, const vpImagePoint& c, double r_in, double r_out,
                  const vpColor& colour) {
  if (!finite(c) || !std::isfinite(r_out) || r_out < 0.0) return;
  const double w = I.getWidth(), h = I.getHeight();
  const double u0 = std::max(0.0, std::floor(c.get_u() - r_out));
  const double u1 = std::min(w - 1.0, std::ceil(c.get_u() + r_out));
  const double v0 = std::max(0.0, std::floor(c.get_v() - r_out));
  const double v1 = std::min(h - 1.0, std::ceil(c.get_v() + r_out));
  if (u0 > u1 || v0 > v1) return;
  const vpRGBa px(colour.R, colour.G, colour.B);
  for (auto v = static_cast<unsigned>(v0); v <= static_cast<unsigned>(v1); ++v)
    for (auto u = static_cast<unsigned>(u0); u <= static_cast<unsigned>(u1); ++u) {
      const double d = std::hypot(u - c.get_u(), v - c.get_v());
      if (d >= r_in && d <= r_out) I[v][u] = px;
    }
}

void fill_disc(vpImage<vpRGBa>& I, const vpImagePoint& c, double r, const vpColor& colour) {
  fill_annulus(I, c, -1.0, r, colour);
}

// The box [left, left + width) x [top, top + height), clipped; filled or as an outline.
void draw_box(vpImage<vpRGBa>& I, const vpImagePoint& top_left, double width, double height,
              const vpColor& colour, double thickness, bool filled) {
  if (!finite(top_left) || !std::isfinite(width) || !std::isfinite(height) || width <= 0.0 ||
      height <= 0.0)
    return;
  const double w = I.getWidth(), h = I.getHeight();
  const double l = top_left.get_u(), t = top_left.get_v();
  const vpRGBa px(colour.R, colour.G, colour.B);
  const double u0 = std::max(0.0, std::ceil(l)), u1 = std::min(w, std::ceil(l + width));
  const double v0 = std::max(0.0, std::ceil(t)), v1 = std::min(h, std::ceil(t + height));
  for (double v = v0; v < v1; ++v)
    for (double u = u0; u < u1; ++u) {
      const bool edge = u < l + thickness || u >= l + width - thickness || v < t + thickness ||
                        v >= t + height - thickness;
      if (filled || edge) I[static_cast<unsigned>(v)][static_cast<unsigned>(u)] = px;
    }
}

void draw_text_at(vpImage<vpRGBa>& I, const std::string& text, const vpImagePoint& at,
                  const vpColor& colour) {
  if (text.empty() || !finite(at)) return;
  // draw_text keeps the text inside the image; a position far outside is clamped first so
  // that its arithmetic stays in range.
  const double big = 1e6;
  const vpImagePoint p(std::clamp(at.get_v(), -big, big), std::clamp(at.get_u(), -big, big));
  report::draw_text(I, text, p, colour);
}

void draw_cross_and_text(vpImage<vpRGBa>& I, const Overlay& o, const vpColor& colour) {
  if (!finite(o.at)) return;
  report::draw_mark(I, report::Mark::Cross, o.at, colour, 12, 2);
  draw_text_at(I, o.text, {o.at.get_v() + 10.0, o.at.get_u() + 10.0}, colour);
}

}  // namespace

void RenderParams::validate() const {
  if (!std::isfinite(ring_thickness_px) || ring_thickness_px <= 0.0)
    throw Error("RenderParams: ring_thickness_px " + format_value(ring_thickness_px) +
                " must be positive and finite");
  if (!std::isfinite(highlight_gap_px) || highlight_gap_px < 0.0)
    throw Error("RenderParams: highlight_gap_px " + format_value(highlight_gap_px) +
                " must be zero or positive and finite");
  if (!std::isfinite(label_pad_px) || label_pad_px < 0.0)
    throw Error("RenderParams: label_pad_px " + format_value(label_pad_px) +
                " must be zero or positive and finite");
}

vpColor overlay_colour(OverlayColour colour) {
  switch (colour) {
    case OverlayColour::Green:
      return vpColor(0, 200, 0);
    case OverlayColour::Red:
      return vpColor(230, 0, 0);
    case OverlayColour::Blue:
      return vpColor(0, 90, 255);
    case OverlayColour::Purple:
      return vpColor(170, 0, 220);
    case OverlayColour::Grey:
      return vpColor(150, 150, 150);
    case OverlayColour::White:
      return vpColor(255, 255, 255);
    case OverlayColour::Yellow:
      return vpColor(255, 220, 0);
  }
  return vpColor(255, 255, 255);
}

const char* to_string(RenderStatus status) {
  switch (status) {
    case RenderStatus::Ok:
      return "ok";
    case RenderStatus::EmptyImage:
      return "empty image";
  }
  return "unknown";
}

RenderStatus draw_view(vpImage<vpRGBa>& I, const ViewModel& vm, const std::string& view,
                       const RenderParams& params) {
  if (I.getWidth() == 0 || I.getHeight() == 0) return RenderStatus::EmptyImage;
  std::vector<const Overlay*> mine;
  for (const Overlay& o : vm.overlays)
    if (o.view == view) mine.push_back(&o);
  const auto each = [&](OverlayKind kind, auto&& draw) {
    for (const Overlay* o : mine)
      if (o->kind == kind) draw(*o, overlay_colour(o->colour));
  };
  const vpColor white = overlay_colour(OverlayColour::White);
  const auto highlight_ring = [&](const Overlay& o) {
    if (!o.highlighted) return;
    const double r = o.radius_px + params.highlight_gap_px;
    fill_annulus(I, o.at, r - 1.0, r + 1.0, white);
  };

  // The trajectory: segments between consecutive steps, then the steps.
  std::map<std::size_t, vpImagePoint> steps;
  each(OverlayKind::TrajectoryStep, [&](const Overlay& o, const vpColor&) {
    if (o.index && finite(o.at)) steps[*o.index] = o.at;
  });
  for (auto it = steps.begin(); it != steps.end(); ++it) {
    const auto next = std::next(it);
    if (next != steps.end() && next->first == it->first + 1)
      report::draw_segment(I, it->second, next->second, overlay_colour(OverlayColour::Yellow), 1);
  }
  each(OverlayKind::TrajectoryStep, [&](const Overlay& o, const vpColor& c) {
    highlight_ring(o);
    fill_disc(I, o.at, o.radius_px, c);
  });
  const double half = 0.5 * params.ring_thickness_px;
  each(OverlayKind::ObjectRing, [&](const Overlay& o, const vpColor& c) {
    fill_annulus(I, o.at, o.radius_px - half, o.radius_px + half, c);
  });
  each(OverlayKind::CursorRing,
       [&](const Overlay& o, const vpColor& c) { fill_disc(I, o.at, o.radius_px, c); });
  each(OverlayKind::GraspPoint, [&](const Overlay& o, const vpColor& c) {
    highlight_ring(o);
    fill_disc(I, o.at, o.radius_px, c);
  });
  each(OverlayKind::ClickPoint,
       [&](const Overlay& o, const vpColor& c) { fill_disc(I, o.at, o.radius_px, c); });
  each(OverlayKind::Reachability,
       [&](const Overlay& o, const vpColor& c) { fill_disc(I, o.at, o.radius_px, c); });
  each(OverlayKind::PresetIcon, [&](const Overlay& o, const vpColor& c) {
    draw_box(I, o.at, o.width_px, o.height_px, c, o.highlighted ? 4.0 : 2.0, false);
    draw_text_at(I, o.text, {o.at.get_v() + o.height_px + 2.0, o.at.get_u()}, c);
  });
  each(OverlayKind::ModeLabel, [&](const Overlay& o, const vpColor& c) {
    draw_box(I, o.at, o.width_px, o.height_px, c, 0.0, true);
    draw_text_at(I, o.text,
                 {o.at.get_v() + params.label_pad_px, o.at.get_u() + params.label_pad_px}, white);
  });

  each(OverlayKind::CompliantAction,
       [&](const Overlay& o, const vpColor& c) { draw_cross_and_text(I, o, c); });
  each(OverlayKind::Distance,
       [&](const Overlay& o, const vpColor& c) { draw_cross_and_text(I, o, c); });
  each(OverlayKind::RobotState,
       [&](const Overlay& o, const vpColor& c) { draw_text_at(I, "robot: " + o.text, o.at, c); });
  each(OverlayKind::Status,
       [&](const Overlay& o, const vpColor& c) { draw_text_at(I, o.text, o.at, c); });
  each(OverlayKind::Text,
       [&](const Overlay& o, const vpColor& c) { draw_text_at(I, o.text, o.at, c); });
  return RenderStatus::Ok;
}

vpImage<vpRGBa> render_view(const vpImage<vpRGBa>& image, const ViewModel& vm,
                            const std::string& view, const RenderParams& params) {
  params.validate();
  if (image.getWidth() == 0 || image.getHeight() == 0)
    throw Error("render_view: the image of view \"" + view + "\" is empty (" +
                std::to_string(image.getWidth()) + " x " + std::to_string(image.getHeight()) +
                " px)");
  vpImage<vpRGBa> out = image;
  draw_view(out, vm, view, params);
  return out;
}

}  // namespace vistask::interfaces::display
