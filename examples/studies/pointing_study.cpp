// pointing_study — the pointing interface's studies beside the thesis's (chapter 4, §4.4):
//   accuracy   pointing accuracy and precision on the table (5x6 at 10 cm), floor (3x3 at
//              50 cm) and wall (14x10 at 10 cm) grids, for LHH and LEH, with and without the
//              One Euro filter, 5 simulated people (thesis: LHH 8.8 / 11.3 / 8.8 cm, precision
//              1.1 / 3.1 / 3.4 cm, LHH better than LEH);
//   size       hit rate by object size on the table (thesis: big 100, medium 57, small 41 %);
//   selection  the pick-and-place dialogue with and without feedback on the normal and line
//              arrangements (thesis: 88 % without feedback, 100 % completion with);
//   calibration the final grasp error of the image-space tasks and of a calibrated Cartesian
//              reach when the vision system's calibration to the robot is off by 1 cm and 2 deg.
// Everything but the person, the sensors and the arm is the library's. The person model's
// parameters are stated below and in robots/people; none is fitted to the thesis's results.
//
// Usage: pointing_study [--study all|accuracy|size|selection|calibration] [--trials N]
//                       [--out FILE.md]

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/look_at.hpp>
#include <vistask/core/random.hpp>
#include <vistask/core/rotation.hpp>
#include <vistask/interfaces/pointing/gestures.hpp>
#include <vistask/interfaces/pointing/one_euro_filter.hpp>
#include <vistask/interfaces/pointing/pick_and_place.hpp>
#include <vistask/interfaces/pointing/selection.hpp>
#include <vistask/interfaces/pointing/selector.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/octree_map.hpp>
#include <vistask/robots/arms/kinematics.hpp>
#include <vistask/robots/people/person.hpp>
#include <vistask/robots/people/skeleton_tracker.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>

#include "common/cli.hpp"

#include "../common/pointing_world.hpp"
#include "common/pointing_session.hpp"

using namespace vistask;
using namespace vistask::interfaces::pointing;

namespace {

// ---- progress -----------------------------------------------------------------------------

void progress(const std::string& what, int done, int total) {
  const int width = 30, filled = total > 0 ? done * width / total : width;
  std::fprintf(stderr, "\r%-12s [%s%s] %d/%d", what.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / v.size();
  }
  double sd() const {
    if (v.size() < 2) return 0.0;
    const double m = mean();
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / (v.size() - 1));
  }
  double median() const {
    std::vector<double> w = v;
    std::sort(w.begin(), w.end());
    return w.empty()      ? 0.0
           : w.size() % 2 ? w[w.size() / 2]
                          : 0.5 * (w[w.size() / 2 - 1] + w[w.size() / 2]);
  }
};

// ---- the simulated people -----------------------------------------------------------------

// Person p of the study: stature N(1.75, 0.07) m (an adult population's spread, chosen),
// a constant aiming bias N(0, 0.02 rad) in azimuth and elevation (chosen: Herbort and
// Kunde find people unbiased on average; individual offsets of about a degree), per act
// noise 0.01 rad and elbow flexion 10 deg (robots/people/aiming.hpp), right-handed as the
// thesis's subjects.
robots::PersonParams person_params(int p) {
  Rng rng(derive_seed(1000, static_cast<std::uint64_t>(p)));
  robots::PersonParams pp;
  pp.body = robots::BodyDimensions::of_stature(rng.normal(1.75, 0.07));
  pp.aiming.bias_yaw_rad = rng.normal(0.0, 0.02);
  pp.aiming.bias_pitch_rad = rng.normal(0.0, 0.02);
  pp.aiming.seed = static_cast<std::uint64_t>(100 + p);
  return pp;
}

// ---- accuracy and hit rate ----------------------------------------------------------------

// A layout: the surface, where the person stands (facing +x_w), the sensor, the targets.
struct Layout {
  std::string name;
  robots::SceneSolid surface;
  vpHomogeneousMatrix wMh, wMk;
  std::vector<vpTranslationVector> targets;  // the thesis's protocol: targets x repetitions
  int repetitions{2};
};

std::vector<Layout> layouts() {
  std::vector<Layout> out;
  {
    // Table: 0.67 m high, a 5 x 6 grid of 10 cm squares, the person 0.5 m from its edge.
    Layout l;
    l.name = "table";
    l.surface = {1,
                 robots::Shape::Plane,
                 vpHomogeneousMatrix(vpTranslationVector(0.80, 0.0, 0.67), vpRotationMatrix()),
                 {{0.6, 0.8, 0.0}},
                 vpRGBa(200, 180, 150, 255)};
    l.wMh = vpHomogeneousMatrix();  // at the origin, facing +x_w
    l.wMk = look_at(vpTranslationVector(2.0, 1.0, 1.5), vpTranslationVector(0.5, 0.0, 0.95));
    // Four targets, twice each (§4.4.1.3).
    for (auto [i, j] : {std::pair{0, 1}, std::pair{1, 4}, std::pair{3, 2}, std::pair{4, 5}})
      l.targets.push_back(vpTranslationVector(0.60 + 0.1 * i, -0.25 + 0.1 * j, 0.67));
    l.repetitions = 2;
    out.push_back(l);
  }
  {
    // Floor: a 3 x 3 grid of 50 cm squares in front of the person.
    Layout l;
    l.name = "floor";
    l.surface = {1,
                 robots::Shape::Plane,
                 vpHomogeneousMatrix(vpTranslationVector(2.0, 0.0, 0.0), vpRotationMatrix()),
                 {{6.0, 6.0, 0.0}},
                 vpRGBa(150, 140, 130, 255)};
    l.wMh = vpHomogeneousMatrix();  // at the origin, facing +x_w
    l.wMk = look_at(vpTranslationVector(3.2, 1.6, 1.9), vpTranslationVector(1.3, 0.0, 0.5));
    // Three targets, four times each.
    for (auto [i, j] : {std::pair{0, 0}, std::pair{1, 2}, std::pair{2, 1}})
      l.targets.push_back(vpTranslationVector(1.5 + 0.5 * i, -0.5 + 0.5 * j, 0.0));
    l.repetitions = 4;
    out.push_back(l);
  }
  {
    // Wall: a poster of 14 x 10 squares of 10 cm, the person 0.8 m from it, centred.
    Layout l;
    l.name = "wall";
    const vpRotationMatrix R = rotation_from_axes(
        vpTranslationVector(0, 1, 0), vpTranslationVector(0, 0, 1), vpTranslationVector(1, 0, 0));
    l.surface = {1,
                 robots::Shape::Plane,
                 vpHomogeneousMatrix(vpTranslationVector(0.80, 0.0, 1.4), R),
                 {{3.0, 2.4, 0.0}},
                 vpRGBa(230, 230, 225, 255)};
    l.wMh = vpHomogeneousMatrix();  // at the origin, facing +x_w
    l.wMk = look_at(vpTranslationVector(-1.3, 1.9, 1.9), vpTranslationVector(0.5, 0.0, 1.2));
    // Three targets, twice each.
    for (auto [i, j] : {std::pair{2, 3}, std::pair{6, 9}, std::pair{8, 5}})
      l.targets.push_back(vpTranslationVector(0.80, -0.65 + 0.1 * j, 0.95 + 0.1 * i));
    l.repetitions = 2;
    out.push_back(l);
  }
  return out;
}

// The four interpretations of one stream of skeleton frames.
struct Interpreter {
  RayConfig ray;
  bool filtered;
  GestureRecognizer gestures;
  std::optional<PointingRay> last;
};

std::string key(RayConfig r, bool filtered) {
  return to_string(r) + (filtered ? " filtered" : " raw");
}

// One pointing act at target_w by the person in the layout: the hits of each
// interpretation (in w), or none where it gave no Pointing event or no hit.
// Feeds the person's frames from t until `end` to the interpreters (each its raw or its
// filtered frame), keeping each one's last Pointing ray. Returns the last filtered frame.
Skeleton observe(const vpHomogeneousMatrix& wMk, const robots::SimulatedPerson& person,
                 robots::SkeletonTracker& tracker, std::vector<Interpreter>& interpreters,
                 SkeletonFilter& filter, double& t, double end) {
  Skeleton smooth;
  for (; t < end; t += 1.0 / 30.0) {
    const Skeleton raw = tracker.observe(person, t, wMk);
    smooth = filter.filter(raw);
    for (Interpreter& in : interpreters)
      for (const GestureEvent& g : in.gestures.update(in.filtered ? smooth : raw))
        if (g.kind == GestureKind::Pointing) in.last = g.ray;
  }
  return smooth;
}

// One pointing act at target_w, SEPO's way: point with the other hand raised, hold, lower
// it and keep pointing until the hit fires. Returns the last filtered frame.
Skeleton point_act(const vpHomogeneousMatrix& wMk, robots::SimulatedPerson& person,
                   robots::SkeletonTracker& tracker, std::vector<Interpreter>& interpreters,
                   SkeletonFilter& filter, double& t, const vpTranslationVector& target_w) {
  const double move = person.params().transition_s;
  for (Interpreter& in : interpreters) in.last.reset();
  person.point_at(target_w, true, t);
  const double lower = t + move + 1.0;
  observe(wMk, person, tracker, interpreters, filter, t, lower);
  person.point_at(target_w, false, t);
  return observe(wMk, person, tracker, interpreters, filter, t, lower + move + 1.2);
}

// Back to stand-by after a pointing act.
void relax(const vpHomogeneousMatrix& wMk, robots::SimulatedPerson& person,
           robots::SkeletonTracker& tracker, std::vector<Interpreter>& interpreters,
           SkeletonFilter& filter, double& t) {
  person.stand_by(t);
  observe(wMk, person, tracker, interpreters, filter, t, t + person.params().transition_s + 0.5);
}

// One pointing act at target_w by the person in the layout: the hits of each
// interpretation (in w), or none where it gave no Pointing event or no hit.
std::map<std::string, std::optional<vpTranslationVector>> point_once(
    const Layout& l, robots::SimulatedPerson& person, robots::SkeletonTracker& tracker,
    robots::RgbdSensor& sensor, std::vector<Interpreter>& interpreters, SkeletonFilter& filter,
    const robots::RgbdScene& scene, double& t, const vpTranslationVector& target_w) {
  const Skeleton smooth = point_act(l.wMk, person, tracker, interpreters, filter, t, target_w);
  // The hit through the cloud of this frame (the person in it).
  robots::RgbdScene world = scene;
  person.draw(world, t, 50);
  const robots::RgbdFrame f = sensor.render(world, l.wMk);
  perception::OctreeMap map;
  map.build(perception::cloud_from_depth(f.depth, f.colour, f.intrinsics), l.wMk);
  std::map<std::string, std::optional<vpTranslationVector>> hits;
  SelectionParams sp;
  for (Interpreter& in : interpreters) {
    std::optional<vpTranslationVector>& h = hits[key(in.ray, in.filtered)];
    if (!in.last) continue;
    perception::TabletopObject everywhere;  // select_object needs objects; the hit is enough
    const Selection s =
        select_object(map, in.last->transformed(l.wMk), {everywhere}, l.wMk, &smooth, sp);
    h = s.hit_w;
  }
  relax(l.wMk, person, tracker, interpreters, filter, t);
  return hits;
}

std::vector<Interpreter> interpreters(const vpHomogeneousMatrix& wMk) {
  std::vector<Interpreter> out;
  for (RayConfig r : {RayConfig::HeadHand, RayConfig::ElbowHand})
    for (bool filtered : {true, false}) {
      GestureParams gp;
      gp.user.ray = r;
      gp.up_k = wMk.getRotationMatrix().inverse() * vpTranslationVector(0, 0, 1);
      out.push_back({r, filtered, GestureRecognizer(gp), std::nullopt});
    }
  return out;
}

std::string accuracy_study(int people, std::ostream& md) {
  struct Cell {
    Stats error;   // distance hit-target [m]
    Stats spread;  // per target: RMS distance of the hits from their mean [m]
    int missing{0};
  };
  std::map<std::string, std::map<std::string, Cell>> cells;  // layout -> interpretation
  const std::vector<Layout> ls = layouts();
  int done = 0, total = 0;
  for (const Layout& l : ls) total += people * static_cast<int>(l.targets.size()) * l.repetitions;
  for (const Layout& l : ls) {
    for (int p = 0; p < people; ++p) {
      robots::SimulatedPerson person(l.wMh, person_params(p));
      robots::SkeletonTrackerParams tp;
      tp.seed = static_cast<std::uint64_t>(200 + p);
      robots::SkeletonTracker tracker(tp);
      robots::RgbdSensor sensor;
      robots::RgbdScene scene;
      scene.solids.push_back(l.surface);
      std::vector<Interpreter> in = interpreters(l.wMk);
      SkeletonFilter filter;
      double t = 0.0;
      // The tracker's calibration in the stand-by pose.
      observe(l.wMk, person, tracker, in, filter, t, 1.5);
      for (const vpTranslationVector& target : l.targets) {
        std::map<std::string, std::vector<vpTranslationVector>> per_target;
        for (int r = 0; r < l.repetitions; ++r) {
          for (const auto& [k, hit] :
               point_once(l, person, tracker, sensor, in, filter, scene, t, target)) {
            Cell& c = cells[l.name][k];
            if (!hit) {
              ++c.missing;
              continue;
            }
            c.error.add((*hit - target).frobeniusNorm());
            per_target[k].push_back(*hit);
          }
          progress("accuracy", ++done, total);
        }
        for (const auto& [k, hits] : per_target) {
          if (hits.size() < 2) continue;
          vpTranslationVector m(0, 0, 0);
          for (const auto& h : hits) m = m + h;
          m = m / static_cast<double>(hits.size());
          double s = 0;
          for (const auto& h : hits) s += (h - m).sumSquare();
          cells[l.name][k].spread.add(std::sqrt(s / (hits.size() - 1)));
        }
      }
    }
  }
  const std::map<std::string, std::pair<double, double>> thesis = {
      {"table", {8.8, 1.1}}, {"floor", {11.3, 3.1}}, {"wall", {8.8, 3.4}}};
  md << "### Pointing accuracy and precision (§4.4.1)\n\n"
     << "Accuracy: the mean distance from the hit to the target; precision: the spread of the "
        "hits on one target (the RMS distance from their mean), averaged over targets. "
     << people
     << " simulated people, the thesis's protocol (table 4 targets x 2, floor 3 x 4, "
        "wall 3 x 2), hits through the octree of the simulated Kinect's cloud.\n\n"
     << "| layout | ray | accuracy [cm] | sd [cm] | precision [cm] | no hit | thesis LHH accuracy "
        "(precision) [cm] |\n"
     << "|---|---|---|---|---|---|---|\n";
  std::ostringstream verdict;
  bool lhh_better = true;
  for (const Layout& l : ls) {
    for (RayConfig r : {RayConfig::HeadHand, RayConfig::ElbowHand})
      for (bool f : {true, false}) {
        const Cell& c = cells[l.name][key(r, f)];
        char row[256];
        std::snprintf(row, sizeof row, "| %s | %s | %.1f | %.1f | %.1f | %d | %s |\n",
                      l.name.c_str(), key(r, f).c_str(), 100 * c.error.mean(), 100 * c.error.sd(),
                      100 * c.spread.mean(), c.missing,
                      r == RayConfig::HeadHand && f
                          ? (std::to_string(thesis.at(l.name).first).substr(0, 4) + " (" +
                             std::to_string(thesis.at(l.name).second).substr(0, 3) + ")")
                                .c_str()
                          : "");
        md << row;
      }
    const double lhh = cells[l.name][key(RayConfig::HeadHand, true)].error.mean();
    const double leh = cells[l.name][key(RayConfig::ElbowHand, true)].error.mean();
    lhh_better = lhh_better && lhh < leh;
    verdict << l.name << ": LHH " << 100 * lhh << " cm, LEH " << 100 * leh << " cm; ";
  }
  md << "\nLHH < LEH on every layout (filtered): " << (lhh_better ? "yes" : "no") << ".\n\n";
  return verdict.str() + (lhh_better ? "LHH < LEH: yes" : "LHH < LEH: no");
}

std::string size_study(int people, std::ostream& md) {
  // The thesis's last task (§4.4.1.3): real objects on the table grid, 2 big, 3 medium and 6
  // small (its objects 10-11, 7-9 and 1-6), each pointed at once per person; the system's
  // output (the objects segmented from the cloud, the hit snapped to the nearest centroid)
  // is a hit when it is the object pointed at.
  struct Size {
    std::string name, thesis;
    robots::Shape shape;
    std::array<double, 3> size;
    int count;
  };
  const std::vector<Size> sizes = {
      {"big (box 19 x 7 x 26 cm, long side along the rows)",
       "100",
       robots::Shape::Box,
       {{0.19, 0.07, 0.26}},
       2},
      {"medium (box 8 x 8 x 10 cm)", "57", robots::Shape::Box, {{0.08, 0.08, 0.10}}, 3},
      {"small (ball 4 cm)", "41", robots::Shape::Sphere, {{0.04, 0.04, 0.04}}, 6}};
  const Layout table = layouts()[0];
  std::map<std::string, std::pair<int, int>> score;  // size -> hits, tries
  int done = 0;
  const int total = people * 11;
  for (int p = 0; p < people; ++p) {
    // The 11 objects on a checkerboard of the 5 x 6 grid, so that the clusters of
    // neighbours stay apart, the tall ones at the back as a person would set them (a 26 cm
    // box in front hides what is behind it from the person's eye): big on the far row,
    // medium on the middle rows, small on the near rows, in seeded order within a band.
    Rng rng(derive_seed(400, static_cast<std::uint64_t>(p)));
    auto band = [&](int row_lo, int row_hi) {
      std::vector<int> sq;
      for (int i = row_lo * 6; i < (row_hi + 1) * 6; ++i)
        if ((i / 6 + i % 6) % 2 == 0) sq.push_back(i);
      for (int i = static_cast<int>(sq.size()) - 1; i > 0; --i)
        std::swap(sq[i], sq[rng.below(static_cast<std::uint32_t>(i + 1))]);
      return sq;
    };
    std::vector<int> squares;
    for (const std::vector<int>& b : {band(4, 4), band(2, 3), band(0, 1)}) {
      squares.insert(squares.end(), b.begin(), b.end());
    }
    robots::RgbdScene scene;
    scene.solids.push_back(table.surface);
    struct Placed {
      std::string name;
      vpTranslationVector at;
      std::uint16_t id;
    };
    std::vector<Placed> placed;
    std::uint16_t id = 2;
    const std::size_t band_start[3] = {0, 3, 9};
    for (std::size_t k = 0; k < sizes.size(); ++k)
      for (int c = 0; c < sizes[k].count; ++c) {
        const Size& sz = sizes[k];
        const int sq = squares[band_start[k] + static_cast<std::size_t>(c)];
        const double h = sz.shape == robots::Shape::Sphere ? sz.size[0] : sz.size[2];
        const vpTranslationVector at(0.60 + 0.1 * (sq / 6), -0.25 + 0.1 * (sq % 6), 0.67 + 0.5 * h);
        placed.push_back({sz.name, at, id});
        scene.solids.push_back({id++, sz.shape, vpHomogeneousMatrix(at, vpRotationMatrix()),
                                sz.size, vpRGBa(200, 60, 50, 255)});
      }
    robots::SimulatedPerson person(table.wMh, person_params(p));
    robots::SkeletonTrackerParams tp;
    tp.seed = static_cast<std::uint64_t>(300 + p);
    robots::SkeletonTracker tracker(tp);
    robots::RgbdSensor sensor;
    std::vector<Interpreter> in = interpreters(table.wMk);
    in.resize(1);  // LHH filtered
    SkeletonFilter filter;
    double t = 0.0;
    observe(table.wMk, person, tracker, in, filter, t, 1.5);
    for (const Placed& target : placed) {
      const vpTranslationVector& at = target.at;
      // Point, then read the system's output from the frame at the hit.
      const Skeleton smooth = point_act(table.wMk, person, tracker, in, filter, t, at);
      robots::RgbdScene world = scene;
      person.draw(world, t, 50);
      const robots::RgbdFrame f = sensor.render(world, table.wMk);
      PointingSelector selector;
      selector.update(perception::cloud_from_depth(f.depth, f.colour, f.intrinsics), table.wMk,
                      &smooth);
      bool hit = false;
      if (in[0].last) {
        const Selection sel = selector.select(*in[0].last, SelectPurpose::Object);
        if (sel.hit()) {
          // The object selected, by the ground-truth labels of its pixels (the majority).
          std::map<std::uint16_t, int> votes;
          for (std::uint32_t px : selector.objects()[sel.ranked.front().index].pixels)
            ++votes[f.label.bitmap[px]];
          std::uint16_t chosen = 0;
          int most = 0;
          for (const auto& [label, n] : votes)
            if (n > most) most = n, chosen = label;
          hit = chosen == target.id;
        }
      }
      score[target.name].first += hit;
      ++score[target.name].second;
      relax(table.wMk, person, tracker, in, filter, t);
      progress("size", ++done, total);
    }
  }
  md << "### Hit rate by object size (§4.4.1.4, table)\n\n"
     << "The thesis's last task: 11 objects on the table grid (2 big, 3 medium, 6 small, on "
        "seeded distinct squares), each pointed at once by each of "
     << people
     << " people "
        "(LHH, filtered); a hit when the system's selection (segmentation, octree, nearest "
        "centroid) is the object pointed at.\n\n"
     << "| size | hit rate | thesis |\n|---|---|---|\n";
  std::ostringstream verdict;
  for (const Size& sz : sizes) {
    const auto [h, n] = score[sz.name];
    char row[200];
    std::snprintf(row, sizeof row, "| %s | %.0f %% (%d/%d) | %s %% |\n", sz.name.c_str(),
                  100.0 * h / std::max(1, n), h, n, sz.thesis.c_str());
    md << row;
    verdict << sz.name.substr(0, sz.name.find(' ')) << " " << 100 * h / std::max(1, n) << "%; ";
  }
  md << "\n";
  return verdict.str();
}

// ---- selection with and without feedback -----------------------------------------------------

bool verbose = false;

struct DialogueOutcome {
  std::string last_states;
  //! success, wrong object, wrong container, stage failed, not selected
  std::string outcome;
  bool success{false};
  int misreads{0};
  int offers{0};
  double time{0.0};
};

DialogueOutcome one_dialogue(robots::Arrangement arrangement, bool feedback, std::uint64_t seed,
                             double calibration_error_m = 0.0, double calibration_error_rad = 0.0) {
  examples::PointingWorldParams wp;
  wp.scene.arrangement = arrangement;
  wp.scene.seed = seed;
  wp.seed = seed;
  wp.person = person_params(static_cast<int>(seed % 5));
  wp.person.aiming.seed = seed;
  wp.tracker.seed = seed;
  wp.calibration_error_m = calibration_error_m;
  wp.calibration_error_rad = calibration_error_rad;
  examples::PointingWorld world(wp);
  examples::PointingSession session(world);
  if (verbose)
    session.on_selection = [&](SelectPurpose purpose, const Selection& sel) {
      const PointingSelector& selector = session.selector();
      std::fprintf(stderr, "  select %s: %s, %zu objects %zu containers",
                   purpose == SelectPurpose::Object ? "object" : "container",
                   to_string(sel.status).c_str(), selector.objects().size(),
                   selector.containers().size());
      if (sel.hit_w)
        std::fprintf(stderr, " hit (%.2f %.2f %.2f)", (*sel.hit_w)[0], (*sel.hit_w)[1],
                     (*sel.hit_w)[2]);
      for (const auto& c : selector.containers()) {
        auto w = world.wMk_estimated * c.centroid;
        std::fprintf(stderr, " C(%.2f %.2f ext %.2f %.2f %.2f)", w[0], w[1], c.extents[0],
                     c.extents[1], c.extents[2]);
      }
      std::fprintf(stderr, "\n");
    };
  const DialogueHooks hooks = session.hooks();
  DialogueParams dp;
  dp.feedback = feedback;
  PickAndPlaceDialogue dialogue(world.actions(), hooks, dp);
  dialogue.start();
  Rng rng(derive_seed(seed, 3));
  const std::uint16_t object = world.scene.object_ids[rng.below(4)];
  const std::uint16_t container = world.scene.container_ids[rng.below(2)];
  examples::PersonAgent person(world, {{object, container}}, {0.10, seed}, feedback ? 4 : 1);
  // The person's patience: four minutes of simulated time for one wish.
  while (!person.done() && world.loop.time() < 240.0) {
    person.act(dialogue);
    session.step(dialogue);
  }
  DialogueOutcome o;
  if (!person.results().empty()) {
    const examples::WishResult& r = person.results().front();
    o.success = r.success;
    o.offers = r.offers;
    o.misreads = r.misreads;
    o.time = r.time;
    o.outcome = r.success                          ? "success"
                : r.finished && r.picked != object ? "wrong object"
                : r.finished                       ? "wrong container"
                                                   : "not completed";
  }
  if (o.outcome == "not completed")
    for (const auto& h : dialogue.history())
      if (h.reason.find("limit") != std::string::npos) o.outcome = "not completed (joint limit)";
  for (std::size_t i = dialogue.history().size() > 6 && !verbose ? dialogue.history().size() - 6
                                                                 : 0;
       i < dialogue.history().size(); ++i) {
    const auto& h = dialogue.history()[i];
    o.last_states += h.from + " -" + h.trigger + "-> " + h.to +
                     (h.reason.empty() ? "" : " (" + h.reason + ")") + "; ";
  }
  return o;
}

// Which rows of the selection study run, and from which seed (to rerun a few dialogues).
struct SelectionRows {
  std::string arrangement{"both"};
  std::string feedback{"both"};
  int first_seed{1};
};

std::string selection_study(int trials, const SelectionRows& rows, std::ostream& md) {
  md << "### Selection with and without feedback (§4.4.2-4.4.5)\n\n"
     << trials
     << " seeded dialogues per row: a random tabletop of 4 objects and 2 containers "
        "(the thesis's geometry: table centre 1.00 m in front of and 0.40 m to the left of the "
        "person), a random object wanted in a random container, the WAM servoing the composed "
        "image tasks. With feedback the person answers the robot's pointing (misreading it with "
        "probability 0.10) and points again after a miss; success is the wanted object in the "
        "wanted container (task completion). Without feedback the robot picks its first "
        "interpretation of one pointing.\n\n"
     << "| arrangement | feedback | success | median offers | mean offers | median time [s] | "
        "failures | thesis |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::ostringstream verdict;
  int done = 0;
  const int total =
      (rows.arrangement == "both" ? 2 : 1) * (rows.feedback == "both" ? 2 : 1) * trials;
  for (robots::Arrangement a : {robots::Arrangement::Normal, robots::Arrangement::Line})
    for (bool feedback : {true, false}) {
      const char* name = a == robots::Arrangement::Normal ? "normal" : "line";
      if (rows.arrangement != "both" && rows.arrangement != name) continue;
      if (rows.feedback != "both" && (rows.feedback == "yes") != feedback) continue;
      int ok = 0;
      Stats offers, time;
      std::map<std::string, int> failures;
      for (int k = rows.first_seed; k < rows.first_seed + trials; ++k) {
        const DialogueOutcome o = one_dialogue(a, feedback, static_cast<std::uint64_t>(k));
        if (verbose)
          std::fprintf(stderr, "\n%s %s seed %d: %s (%s, misreads %d), %d offers, %.1f s, %s\n",
                       a == robots::Arrangement::Normal ? "normal" : "line",
                       feedback ? "feedback" : "no-feedback", k, o.success ? "ok" : "FAILED",
                       o.outcome.c_str(), o.misreads, o.offers, o.time, o.last_states.c_str());
        ok += o.success;
        if (!o.success) ++failures[o.outcome.empty() ? "not completed" : o.outcome];
        if (o.success) {
          offers.add(o.offers);
          time.add(o.time);
        }
        progress("selection", ++done, total);
      }
      std::string why;
      for (const auto& [k, n] : failures)
        why += (why.empty() ? "" : ", ") + k + " " + std::to_string(n);
      char row[512];
      std::snprintf(
          row, sizeof row, "| %s | %s | %.0f %% (%d/%d) | %.0f | %.2f | %.1f | %s | %s |\n", name,
          feedback ? "yes" : "no", 100.0 * ok / trials, ok, trials,
          feedback ? offers.median() : 0.0, feedback ? offers.mean() : 0.0, time.median(),
          why.empty() ? "-" : why.c_str(), feedback ? "100 % completion" : "88 % (robot)");
      md << row;
      verdict << name << (feedback ? " feedback " : " no-feedback ") << ok << "/" << trials << "; ";
    }
  md << "\n";
  return verdict.str();
}

// ---- calibration error ----------------------------------------------------------------------

std::string calibration_study(int trials, std::ostream& md) {
  md << "### Calibration error (1 cm and 2 deg)\n\n"
     << "The vision system's calibration to the robot (the Kinect and the rig, calibrated to each "
        "other) is off by 1 cm and 2 deg about seeded random axes. The grasp target is the "
        "candidate the selection gives from the cloud, in the estimated robot frame. Image-space: "
        "the pre-grasp and grasp stages (targets projected through the estimated rig), Broyden "
        "UVS. Cartesian: the arm sent by inverse kinematics to the same estimated 3D target. The "
        "error is the grasp point's distance to where the same candidate is with the true "
        "calibration (the perception's own error is common to both and left out).\n\n"
     << "| error | image-space grasp error [mm] mean (max) | Cartesian reach error [mm] mean (max) "
        "|\n"
     << "|---|---|---|\n";
  std::ostringstream verdict;
  int done = 0;
  for (double scale : {0.0, 1.0}) {
    Stats image, cartesian;
    for (int k = 0; k < trials; ++k) {
      examples::PointingWorldParams wp;
      wp.scene.seed = static_cast<std::uint64_t>(1 + k);
      wp.seed = wp.scene.seed;
      wp.calibration_error_m = 0.01 * scale;
      wp.calibration_error_rad = 2.0 * M_PI / 180.0 * scale;
      examples::PointingWorld world(wp);
      // The candidate from the cloud: in the true frame and in the estimated one.
      PointingSelector selector;
      const Skeleton body = world.skeleton();
      selector.update(world.cloud(), world.wMk_estimated, &body);
      if (selector.objects().empty()) continue;
      const perception::TabletopObject& o = selector.objects().front();
      const Candidate est = candidate(o, 0, world.wMk_estimated);
      const Candidate truth = candidate(o, 0, world.scene.wMk);
      const RobotActions actions = world.actions();
      // Image space.
      const vs::StageResult pre = world.loop.run(actions.pre_grasp(est));
      const vs::StageResult gr = pre.succeeded() ? world.loop.run(actions.grasp(est)) : pre;
      const bool grasped = gr.succeeded();

      const vpTranslationVector g = world.arm.wMe() * world.scene.grasp_point_e;
      if (grasped) image.add((g - actions.grasp_target(truth)).frobeniusNorm());
      // Cartesian: inverse kinematics to the estimated target, the hand down.
      vpRotationMatrix down;
      down[1][1] = -1;
      down[2][2] = -1;
      const vpTranslationVector goal = actions.grasp_target(est);
      const vpHomogeneousMatrix wMe(goal - down * world.scene.grasp_point_e, down);
      if (const auto q = robots::solve_ik(*world.scene.arm, wMe, world.scene.q_home))
        cartesian.add(
            (world.scene.arm->fMe(*q) * world.scene.grasp_point_e - actions.grasp_target(truth))
                .frobeniusNorm());
      progress("calibration", ++done, 2 * trials);
    }
    auto max = [](const Stats& s) {
      return s.v.empty() ? 0.0 : *std::max_element(s.v.begin(), s.v.end());
    };
    char row[200];
    std::snprintf(row, sizeof row, "| %s | %.1f (%.1f), %zu grasps | %.1f (%.1f) |\n",
                  scale > 0 ? "1 cm, 2 deg" : "none", 1000 * image.mean(), 1000 * max(image),
                  image.v.size(), 1000 * cartesian.mean(), 1000 * max(cartesian));
    md << row;
    verdict << (scale > 0 ? "with error" : "no error") << ": image " << 1000 * image.mean()
            << " mm, Cartesian " << 1000 * cartesian.mean() << " mm; ";
  }
  md << "\n";
  return verdict.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The pointing interface's studies beside the thesis's"};
  examples::show_defaults(app);
  std::string study = "all", out;
  int trials = 100, people = 5;
  app.add_option("--study", study, "all, accuracy, size, selection or calibration")
      ->check(CLI::IsMember({"all", "accuracy", "size", "selection", "calibration"}));
  app.add_option("--trials", trials, "dialogues per condition (selection), scenes (calibration)")
      ->check(CLI::PositiveNumber);
  app.add_option("--people", people, "simulated people (accuracy, size)")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out, "write the tables to this Markdown file");
  app.add_flag("--verbose", verbose, "print each dialogue's outcome");
  SelectionRows rows;
  app.add_option("--arrangement", rows.arrangement, "selection rows: both, normal or line")
      ->check(CLI::IsMember({"both", "normal", "line"}));
  app.add_option("--feedback", rows.feedback, "selection rows: both, yes or no")
      ->check(CLI::IsMember({"both", "yes", "no"}));
  app.add_option("--first-seed", rows.first_seed, "selection: the first dialogue's seed")
      ->check(CLI::PositiveNumber);
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  std::ostringstream md;
  md << "## Pointing studies (" << study << ", " << trials << " trials, " << people
     << " people)\n\nProduced by `pointing_study --study " << study << " --trials " << trials
     << " --people " << people
     << (rows.arrangement != "both" ? " --arrangement " + rows.arrangement : "")
     << (rows.feedback != "both" ? " --feedback " + rows.feedback : "")
     << (rows.first_seed != 1 ? " --first-seed " + std::to_string(rows.first_seed) : "")
     << "`.\n\n";
  if (study == "all" || study == "accuracy")
    std::printf("accuracy: %s\n", accuracy_study(people, md).c_str());
  if (study == "all" || study == "size") std::printf("size: %s\n", size_study(people, md).c_str());
  if (study == "all" || study == "selection")
    std::printf("selection: %s\n", selection_study(trials, rows, md).c_str());
  if (study == "all" || study == "calibration")
    std::printf("calibration: %s\n", calibration_study(trials, md).c_str());
  std::printf("\n%s", md.str().c_str());
  if (!out.empty()) {
    std::ofstream f(out);
    if (!f) {
      std::fprintf(stderr, "pointing_study: cannot write %s\n", out.c_str());
      return examples::kExitFailure;
    }
    f << md.str();
  }
  return 0;
}
