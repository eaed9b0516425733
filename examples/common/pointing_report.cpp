#include "pointing_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageDraw.h>

#include <vistask/core/error.hpp>
#include <vistask/report/overlay.hpp>

namespace vistask::examples {

using interfaces::pointing::Candidate;
using interfaces::pointing::GestureEvent;
using interfaces::pointing::PickAndPlaceDialogue;
using interfaces::pointing::PointingRay;
using interfaces::pointing::Selection;
using interfaces::pointing::SelectPurpose;

namespace {

// The bones drawn between the tracker's joints.
constexpr std::array<std::pair<SkeletonJoint, SkeletonJoint>, 9> kBones{{
    {SkeletonJoint::Head, SkeletonJoint::Neck},
    {SkeletonJoint::Neck, SkeletonJoint::Torso},
    {SkeletonJoint::Neck, SkeletonJoint::LeftShoulder},
    {SkeletonJoint::LeftShoulder, SkeletonJoint::LeftElbow},
    {SkeletonJoint::LeftElbow, SkeletonJoint::LeftHand},
    {SkeletonJoint::Neck, SkeletonJoint::RightShoulder},
    {SkeletonJoint::RightShoulder, SkeletonJoint::RightElbow},
    {SkeletonJoint::RightElbow, SkeletonJoint::RightHand},
    {SkeletonJoint::LeftShoulder, SkeletonJoint::RightShoulder},
}};

const vpColor kSkeletonColour = vpColor::yellow;
const vpColor kRayColour = vpColor::orange;
const vpColor kHitColour = vpColor::red;
const vpColor kSnappedColour = vpColor::green;
const vpColor kAlternativeColour = vpColor::cyan;
const vpColor kRobotColour = vpColor(255, 64, 255);

// Points in front of the sensor nearer than this are not drawn [m].
constexpr double kMinDepth = 0.05;

std::optional<vpImagePoint> project(const robots::RgbdFrame& frame,
                                    const vpTranslationVector& p_k) {
  if (!(p_k[2] > kMinDepth)) return std::nullopt;
  const auto uv = robots::pixel_of(frame, p_k);
  if (!uv || !std::isfinite((*uv)[0]) || !std::isfinite((*uv)[1])) return std::nullopt;
  return vpImagePoint((*uv)[1], (*uv)[0]);
}

void text(vpImage<vpRGBa>& I, const std::string& s, vpImagePoint at, const vpColor& c) {
  report::draw_text(I, s, at, c);
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::string number(std::size_t n) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02zu", n);
  return buf;
}

// The gestures of a cycle, '+'-joined (empty for none).
std::string kinds(const std::vector<GestureEvent>& gestures) {
  std::string s;
  for (const GestureEvent& g : gestures) s += (s.empty() ? "" : "+") + to_string(g.kind);
  return s;
}

vpTranslationVector fingertip_w(const PointingWorld& world) {
  const vpHomogeneousMatrix wMe = world.arm.wMe();
  for (const robots::Marker& m : world.scene.hand_markers)
    if (m.name == "finger_tip") return m.position_w(wMe);
  throw Error("PointingReport: the hand has no 'finger_tip' marker");
}

std::string purpose_name(SelectPurpose p) {
  return p == SelectPurpose::Object ? "object" : "container";
}

// The dialogue's choice state that calls the select hook for a purpose (pick_and_place.hpp).
std::string selecting_state(SelectPurpose p) {
  return p == SelectPurpose::Object ? "save_hit" : "save_drop";
}

}  // namespace

PointingReport::PointingReport(const std::string& dir, const std::string& title,
                               const PointingWorld& world,
                               const interfaces::pointing::PointingUser& user)
    : dir_(dir), page_(dir, title), world_(world), user_(user) {
  const std::string path = dir_ + "/trace.csv";
  trace_.open(path);
  if (!trace_) throw Error("cannot write '" + path + "' in the report folder");
  trace_ << "t,state,gesture,tracked,hand_x_k,hand_y_k,hand_z_k";
  for (unsigned i = 0; i < world_.arm.q().size(); ++i) trace_ << ",q" << i;
  trace_ << ",tip_x_w,tip_y_w,tip_z_w,held\n";
  page_.heading("Images");
}

void PointingReport::on_cycle(const PickAndPlaceDialogue& dialogue, const Skeleton& skeleton_k,
                              const std::vector<GestureEvent>& gestures) {
  for (const GestureEvent& g : gestures)
    events_.push_back({g.time, Event::Gesture, "gesture      " + to_string(g.kind)});

  // The trace: the skeleton's time is the cycle's (the frame the gestures were read on).
  const SkeletonJoint dominant = hand(user_.dominant);
  trace_ << format("%.3f", skeleton_k.time) << ',' << dialogue.state() << ',' << kinds(gestures)
         << ',' << (skeleton_k.tracked ? 1 : 0) << ',';
  if (skeleton_k.usable(dominant, user_.min_confidence)) {
    const vpTranslationVector& p = skeleton_k[dominant].p_k;
    trace_ << format("%.4f,%.4f,%.4f", p[0], p[1], p[2]);
  } else {
    trace_ << ",,";
  }
  const vpColVector& q = world_.arm.q();
  for (unsigned i = 0; i < q.size(); ++i) trace_ << ',' << format("%.5f", q[i]);
  const vpTranslationVector tip = fingertip_w(world_);
  trace_ << ',' << format("%.4f,%.4f,%.4f", tip[0], tip[1], tip[2]) << ',' << world_.held() << '\n';

  // The robot points at its candidate: an image of what it offers.
  const auto& history = dialogue.history();
  for (; seen_history_ < history.size(); ++seen_history_) {
    if (history[seen_history_].to != "ask") continue;
    const Selection& s = dialogue.selection();
    SceneOverlay o;
    o.skeleton_k = &skeleton_k;
    o.ray_k = object_ray_k_ ? &*object_ray_k_ : nullptr;
    o.selection = &s;
    if (const Candidate* c = dialogue.candidate())
      o.snapped = static_cast<std::size_t>(c - s.ranked.data());
    o.time = history[seen_history_].time;
    o.label = "ask: offer " + std::to_string(dialogue.offers()) + " of " +
              std::to_string(s.ranked.size()) + format(", the ray of %.2f s", object_ray_time_);
    write_image("ask_" + number(images_ + 1) + ".png", o);
  }
}

void PointingReport::on_selection(const PointingRay& ray_k, SelectPurpose purpose,
                                  const Selection& selection, const Skeleton& skeleton_k) {
  SceneOverlay o;
  o.time = world_.loop.time();
  if (purpose == SelectPurpose::Object) {
    object_ray_k_ = ray_k;
    object_ray_time_ = o.time;
  }
  o.skeleton_k = &skeleton_k;
  o.ray_k = &ray_k;
  o.selection = &selection;
  if (selection.hit()) o.snapped = 0;
  o.label = selecting_state(purpose) + " (" + purpose_name(purpose) +
            "): " + to_string(selection.status) + ", " + std::to_string(selection.ranked.size()) +
            " ranked";
  write_image("sel_" + number(images_ + 1) + "_" + purpose_name(purpose) + ".png", o);
}

void PointingReport::write_image(const std::string& name, const SceneOverlay& o) {
  const robots::RgbdFrame frame = world_.frame();
  vpImage<vpRGBa> I = frame.colour;
  const vpHomogeneousMatrix kMw_estimated = world_.wMk_estimated.inverse();
  const vpHomogeneousMatrix kMw = world_.scene.wMk.inverse();

  // The skeleton: bones, then joints.
  if (o.skeleton_k && o.skeleton_k->tracked) {
    const Skeleton& sk = *o.skeleton_k;
    auto at = [&](SkeletonJoint j) -> std::optional<vpImagePoint> {
      return sk.usable(j, user_.min_confidence) ? project(frame, sk[j].p_k) : std::nullopt;
    };
    for (const auto& [a, b] : kBones)
      if (auto pa = at(a), pb = at(b); pa && pb)
        report::draw_segment(I, *pa, *pb, kSkeletonColour, 2);
    for (std::size_t j = 0; j < kSkeletonJoints; ++j)
      if (auto p = at(static_cast<SkeletonJoint>(j)))
        report::draw_mark(I, report::Mark::Dot, *p, kSkeletonColour, 8);
  }

  // The ray: origin through the hand, on to the hit (or 3 m on, dotted, when it hit nothing).
  std::optional<vpImagePoint> hit;
  if (o.selection && o.selection->hit_w) hit = project(frame, kMw_estimated * *o.selection->hit_w);
  if (o.ray_k) {
    const auto origin = project(frame, o.ray_k->origin);
    const auto hand = project(frame, o.ray_k->hand);
    if (origin && hand) report::draw_segment(I, *origin, *hand, kRayColour, 3);
    if (hand && hit) {
      report::draw_segment(I, *hand, *hit, kRayColour, 2);
    } else if (hand) {
      if (const auto far = project(frame, o.ray_k->at(o.ray_k->length + 3.0)))
        report::draw_segment(I, *hand, *far, kRayColour, 2, true);
    }
  }
  if (hit) report::draw_mark(I, report::Mark::Cross, *hit, kHitColour, 16, 3);

  // The candidates: the snapped (or offered) one large, the others small with their rank.
  if (o.selection) {
    const auto& ranked = o.selection->ranked;
    for (std::size_t r = 0; r < ranked.size(); ++r) {
      const auto p = project(frame, kMw_estimated * ranked[r].top_w);
      if (!p) continue;
      const bool snapped = o.snapped && *o.snapped == r;
      const vpColor& c = snapped ? kSnappedColour : kAlternativeColour;
      const unsigned radius = snapped ? 14 : 8;
      report::draw_mark(I, report::Mark::Circle, *p, c, 2 * radius, snapped ? 3 : 2);
      text(I, std::to_string(r + 1), vpImagePoint(p->get_v() - 8, p->get_u() + radius + 4), c);
    }
  }

  // The robot's fingertip (ground truth, through the true sensor pose).
  if (const auto tip = project(frame, kMw * fingertip_w(world_))) {
    report::draw_mark(I, report::Mark::Cross, *tip, kRobotColour, 14, 2);
    report::draw_mark(I, report::Mark::Circle, *tip, kRobotColour, 12, 2);
    text(I, "robot", vpImagePoint(tip->get_v() - 28, tip->get_u() - 18), kRobotColour);
  }

  // The state, top left; the legend, bottom left.
  text(I, format("t = %.2f s  ", o.time) + o.label, vpImagePoint(6, 8), vpColor::white);
  report::draw_legend(I,
                      {{report::Mark::Dot, kSkeletonColour, "skeleton (filtered)"},
                       {report::Mark::Line, kRayColour, "pointing ray"},
                       {report::Mark::Cross, kHitColour, "hit"},
                       {report::Mark::Circle, kSnappedColour, "snapped (its top)"},
                       {report::Mark::Circle, kAlternativeColour, "ranked alternatives (rank)"},
                       {report::Mark::Cross, kRobotColour, "robot fingertip"}},
                      {}, report::Corner::BottomLeft);

  page_.image(name, I, format("t = %.2f s: ", o.time) + o.label);
  ++images_;
  events_.push_back({o.time, Event::Image, "image        " + name + "  " + o.label});
}

std::string PointingReport::write(const PickAndPlaceDialogue& dialogue, const std::string& result) {
  const bool traced = static_cast<bool>(trace_);
  trace_.close();
  if (!traced || !trace_) throw Error("cannot write '" + dir_ + "/trace.csv'");
  const std::string path = dir_ + "/timeline.txt";
  std::ofstream out(path);
  if (!out) throw Error("cannot write '" + path + "'");
  out << "# The dialogue's transitions (from --trigger--> to, the reason when there is one), the\n"
         "# gestures recognised and the images written, in time order [s].\n";
  // At one time a gesture comes before the transitions it causes, and an image after them.
  std::vector<Event> lines = events_;
  for (const auto& h : dialogue.history()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "transition   %-12s --%s--> %s", h.from.c_str(),
                  h.trigger.c_str(), h.to.c_str());
    lines.push_back({h.time, Event::Transition,
                     std::string(buf) + (h.reason.empty() ? "" : "  (" + h.reason + ")")});
  }
  std::stable_sort(lines.begin(), lines.end(), [](const Event& a, const Event& b) {
    return a.time != b.time ? a.time < b.time : a.order < b.order;
  });
  for (const Event& l : lines) out << format("%8.2f", l.time) << "  " << l.text << '\n';
  out.close();
  if (!out) throw Error("cannot write '" + path + "'");
  page_.result(result);
  page_.heading("Files");
  page_.file("timeline.txt",
             "the dialogue's transitions, the gestures recognised and the images, in time order");
  page_.file("trace.csv",
             "one row per cycle: time, state, gestures, the tracked hand in k, the joints, the "
             "fingertip in w, the object held");
  return page_.write();
}

}  // namespace vistask::examples
