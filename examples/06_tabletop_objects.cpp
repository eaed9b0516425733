// 06_tabletop_objects — objects on a table from a simulated RGB-D frame (thesis §4.3.1.3).
//
// A seeded random tabletop (robots::random_tabletop: a table, the floor, 3-8 boxes,
// cylinders and spheres) is rendered by the simulated Kinect (robots::RgbdSensor, depth
// noise and missing data on), turned into an organised cloud in the sensor frame k, and
// segmented by the fast path (perception::TabletopSegmenter) and, with --reference, by
// the accuracy-tuned reference on PCL (perception::segment_tabletop_pcl) as well. Each
// ground-truth object (its label region where the sensor gives depth) is matched to the
// detected object that overlaps it most (intersection over union); the program
// prints, per object, the overlap, the centroid error against the centroid of the
// object's visible points and the box size, then the spurious detections, and writes the
// colour image with the detected objects outlined and numbered, with a legend, in a report
// folder (--report, checked before the run) whose report.md holds the table of objects.
// --out FILE.png writes the same image there too.
//
// Usage: 06_tabletop_objects [--seed N] [--reference] [--report DIR] [--out FILE.png]
// Exit status: 0, or 1 when the report folder or an image cannot be written.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/perception/cloud.hpp>
#include <vistask/perception/tabletop.hpp>
#include <vistask/report/overlay.hpp>
#include <vistask/robots/rgbd/rgbd_sensor.hpp>
#include <vistask/robots/scenes/tabletop_scene.hpp>

#include "common/cli.hpp"
#include "common/report_folder.hpp"

using namespace vistask;

namespace {

const char* shape_name(robots::Shape s) {
  switch (s) {
    case robots::Shape::Plane:
      return "plane";
    case robots::Shape::Box:
      return "box";
    case robots::Shape::Cylinder:
      return "cylinder";
    case robots::Shape::Sphere:
      return "sphere";
    case robots::Shape::Capsule:
      return "capsule";
  }
  return "?";
}

// Ground truth of one object as the sensor sees it: its label region where the sensor
// gives depth, and the centroid of the cloud's points there.
struct Truth {
  std::vector<std::uint32_t> pixels;
  vpTranslationVector centroid;
  std::size_t valid{0};
};

std::map<std::uint16_t, Truth> ground_truth(const robots::RgbdFrame& frame,
                                            const perception::OrganisedCloud& cloud) {
  std::map<std::uint16_t, Truth> out;
  for (unsigned v = 0; v < frame.height(); ++v) {
    for (unsigned u = 0; u < frame.width(); ++u) {
      const perception::CloudPoint& p = cloud.at(u, v);
      if (!p.valid()) continue;
      Truth& t = out[frame.label[v][u]];
      t.pixels.push_back(v * frame.width() + u);
      t.centroid[0] += p.x, t.centroid[1] += p.y, t.centroid[2] += p.z;
      ++t.valid;
    }
  }
  for (auto& [id, t] : out)
    if (t.valid > 0) t.centroid /= static_cast<double>(t.valid);
  return out;
}

double iou(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  std::vector<std::uint32_t> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  return static_cast<double>(common.size()) /
         static_cast<double>(a.size() + b.size() - common.size());
}

// Pixels of a region that have a 4-neighbour outside it.
void outline(vpImage<vpRGBa>& I, const std::vector<std::uint32_t>& pixels, const vpColor& colour) {
  const unsigned W = I.getWidth(), H = I.getHeight();
  std::vector<char> in(static_cast<std::size_t>(W) * H, 0);
  for (const auto k : pixels) in[k] = 1;
  for (const auto k : pixels) {
    const unsigned u = k % W, v = k / W;
    const bool edge = u == 0 || v == 0 || u + 1 == W || v + 1 == H || !in[k - 1] || !in[k + 1] ||
                      !in[k - W] || !in[k + W];
    if (edge) I[v][u] = vpRGBa(colour.R, colour.G, colour.B);
  }
}

struct Match {
  int matched{0}, expected{0}, spurious{0};
  double worst_centroid_mm{0.0};
  //! The table's rows, for the report page.
  std::vector<std::vector<std::string>> rows;
};

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

Match match(const char* name, const perception::TabletopResult& result,
            const robots::TabletopScene& scene, const std::map<std::uint16_t, Truth>& truth) {
  Match rep;
  std::printf("\n%s: %s, plane n = (%.3f, %.3f, %.3f), d = %.3f m, %zu inliers, %zu objects\n",
              name, perception::to_string(result.status).c_str(), result.plane.normal[0],
              result.plane.normal[1], result.plane.normal[2], result.plane.d, result.plane.inliers,
              result.objects.size());
  std::printf("  %-3s %-8s %-22s %7s %6s %7s %-22s\n", "id", "shape", "size [cm]", "pixels", "IoU",
              "dc[mm]", "box extents [cm]");
  std::vector<char> used(result.objects.size(), 0);
  for (const std::uint16_t id : scene.object_ids) {
    const robots::SceneSolid* solid = scene.scene.find(id);
    const auto it = truth.find(id);
    const std::size_t seen = it == truth.end() ? 0 : it->second.valid;
    std::printf("  %-3u %-8s %5.1f x %5.1f x %5.1f  %7zu", id, shape_name(solid->shape),
                100 * solid->size[0], 100 * solid->size[1], 100 * solid->size[2], seen);
    std::vector<std::string> row{
        std::to_string(id), shape_name(solid->shape),
        fmt("%.1f x %.1f x %.1f", 100 * solid->size[0], 100 * solid->size[1], 100 * solid->size[2]),
        std::to_string(seen)};
    if (seen == 0) {
      std::printf("  not in view\n");
      row.insert(row.end(), {"-", "-", "not in view"});
      rep.rows.push_back(row);
      continue;
    }
    int best = -1;
    double best_iou = 0.0;
    for (std::size_t k = 0; k < result.objects.size(); ++k) {
      const double o = iou(result.objects[k].pixels, it->second.pixels);
      if (o > best_iou) best_iou = o, best = static_cast<int>(k);
    }
    // The acceptance bar's objects: at least 4 cm across and 200 visible points.
    const double across = std::min(
        solid->size[0], solid->shape == robots::Shape::Box ? solid->size[1] : solid->size[0]);
    const bool counted = across >= 0.04 && seen >= 200;
    rep.expected += counted;
    if (best < 0 || best_iou < 0.5) {
      std::printf(" %6.2f   missed%s\n", best_iou,
                  counted ? "" : " (below the bar: small or hidden)");
      row.insert(row.end(), {fmt("%.2f", best_iou), "-", "missed"});
      rep.rows.push_back(row);
      continue;
    }
    used[static_cast<std::size_t>(best)] = 1;
    const perception::TabletopObject& o = result.objects[static_cast<std::size_t>(best)];
    const double dc = 1e3 * (o.centroid - it->second.centroid).frobeniusNorm();
    if (counted && best_iou >= 0.8) {
      ++rep.matched;
      rep.worst_centroid_mm = std::max(rep.worst_centroid_mm, dc);
    }
    std::printf(" %6.2f %7.1f  %5.1f x %5.1f x %5.1f   #%d\n", best_iou, dc, 100 * o.extents[0],
                100 * o.extents[1], 100 * o.extents[2], best + 1);
    row.insert(row.end(), {fmt("%.2f", best_iou), fmt("%.1f", dc), "#" + std::to_string(best + 1)});
    rep.rows.push_back(row);
  }
  for (std::size_t k = 0; k < result.objects.size(); ++k) {
    if (used[k]) continue;
    ++rep.spurious;
    const auto& c = result.objects[k].centroid;
    std::printf("  spurious #%zu: %zu pixels at (%.3f, %.3f, %.3f) m\n", k + 1,
                result.objects[k].pixels.size(), c[0], c[1], c[2]);
  }
  std::printf(
      "  %d of %d objects (>= 4 cm, >= 200 points) found with IoU >= 0.8, worst centroid error "
      "%.1f mm, "
      "%d spurious\n",
      rep.matched, rep.expected, rep.worst_centroid_mm, rep.spurious);
  return rep;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Objects on a table from a simulated RGB-D frame"};
  examples::show_defaults(app);
  unsigned seed = 1;
  bool reference = false;
  std::string out, report_dir = "report_06_tabletop_objects";
  app.add_option("--seed", seed, "seed of the random tabletop and of the depth noise");
  app.add_flag("--reference", reference, "also run the accuracy-tuned reference on PCL");
  app.add_option("--report", report_dir, "report folder");
  app.add_option("--out", out, "a copy of the report's image with the detected objects outlined");
  if (const auto rc = examples::parse_command_line(app, argc, argv)) return *rc;
  auto rep = examples::open_report("06_tabletop_objects", report_dir,
                                   "06_tabletop_objects: objects on a table from an RGB-D frame");
  if (!rep) return 1;

  const robots::TabletopScene scene = robots::random_tabletop(seed);
  robots::RgbdSensorParams sp;
  sp.seed = seed;
  robots::RgbdSensor sensor(sp);
  const robots::RgbdFrame frame = sensor.render(scene.scene, scene.wMk);
  const perception::OrganisedCloud cloud =
      perception::cloud_from_depth(frame.depth, frame.colour, frame.intrinsics);
  const vpTranslationVector k_T = scene.wMk.getTranslationVector();
  std::printf(
      "tabletop seed %u: %zu objects, sensor %.2f m above the floor, %zu of %u pixels with depth\n",
      seed, scene.object_ids.size(), k_T[2], cloud.valid_count(), frame.width() * frame.height());

  perception::TabletopParams params;
  const vpTranslationVector z_w(0.0, 0.0, 1.0);
  params.up_k = scene.wMk.getRotationMatrix().t() * z_w;  // kRw z_w
  // The generator leaves 2 cm between objects, which the default tolerance (2 cm) can merge;
  // 1.5 cm is what the acceptance test (tests/perception/test_tabletop.cpp) uses.
  params.cluster_tolerance = 0.015;
  const auto truth = ground_truth(frame, cloud);

  perception::TabletopSegmenter segmenter(params);
  const perception::TabletopResult fast = segmenter.segment(cloud);
  const Match fast_match = match("fast path", fast, scene, truth);
  std::optional<Match> ref_match;
  if (reference) {
    const perception::TabletopResult ref = perception::segment_tabletop_pcl(cloud, params);
    ref_match = match("PCL reference", ref, scene, truth);
  }

  vpImage<vpRGBa> I = frame.colour;
  const vpColor palette[] = {vpColor::red,  vpColor::green,  vpColor::blue,   vpColor::yellow,
                             vpColor::cyan, vpColor::purple, vpColor::orange, vpColor::white};
  std::vector<report::LegendEntry> legend;
  for (std::size_t k = 0; k < fast.objects.size(); ++k) {
    const vpColor& colour = palette[k % 8];
    outline(I, fast.objects[k].pixels, colour);
    const auto& c = fast.objects[k].top_point;
    if (c[2] > 0) {
      const double u = frame.intrinsics.get_u0() + frame.intrinsics.get_px() * c[0] / c[2];
      const double v = frame.intrinsics.get_v0() + frame.intrinsics.get_py() * c[1] / c[2];
      report::draw_mark(I, report::Mark::Cross, vpImagePoint(v, u), colour, 10, 2);
      report::draw_text(I, "#" + std::to_string(k + 1), vpImagePoint(v - 22, u + 6), colour);
    }
    legend.push_back({report::Mark::Square, colour,
                      "#" + std::to_string(k + 1) + ": " +
                          std::to_string(fast.objects[k].pixels.size()) + " pixels"});
  }
  legend.push_back({report::Mark::Cross, vpColor::white, "top point"});
  // The legend in the corner that hides the fewest of the objects' pixels.
  const std::string title = "fast path's objects (outline)";
  report::Corner corner = report::Corner::TopLeft;
  std::size_t fewest = static_cast<std::size_t>(-1);
  for (report::Corner c : {report::Corner::TopLeft, report::Corner::TopRight,
                           report::Corner::BottomLeft, report::Corner::BottomRight}) {
    const vpRect box = report::legend_box(I, legend, title, c);
    std::size_t hidden = 0;
    for (const auto& o : fast.objects)
      for (const auto k : o.pixels)
        hidden += box.isInside(vpImagePoint(k / I.getWidth(), k % I.getWidth()));
    if (hidden < fewest) fewest = hidden, corner = c;
  }
  report::draw_legend(I, legend, title, corner);

  try {
    char text[400];
    std::snprintf(text, sizeof text,
                  "fast path: %d of %d objects (>= 4 cm, >= 200 points) found with IoU >= 0.8, "
                  "worst centroid error %.1f mm, %d spurious",
                  fast_match.matched, fast_match.expected, fast_match.worst_centroid_mm,
                  fast_match.spurious);
    rep->result(text);
    std::snprintf(text, sizeof text,
                  "A seeded random tabletop (seed %u) seen by the simulated Kinect, segmented by "
                  "the fast path%s. Each ground-truth object is matched to the detection that "
                  "overlaps it most (IoU); dc is the centroid error against its visible points.",
                  seed, reference ? " and by the accuracy-tuned PCL reference" : "");
    rep->paragraph(text);
    const std::vector<std::string> header{"id",  "shape",   "size [cm]", "pixels",
                                          "IoU", "dc [mm]", "detection"};
    rep->heading("Fast path");
    rep->table(header, fast_match.rows);
    if (ref_match) {
      rep->heading("PCL reference");
      rep->table(header, ref_match->rows);
    }
    rep->heading("Image");
    rep->image("objects.png", I,
               "the sensor's colour image with the fast path's objects outlined and numbered, "
               "crosses at their top points");
    if (!out.empty()) {
      report::write_image(I, out);
      std::printf("\nimage: %s (fast path's objects outlined, crosses at their top points)\n",
                  out.c_str());
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "06_tabletop_objects: %s\n", e.what());
    return 1;
  }
  return examples::finish_report("06_tabletop_objects", *rep) ? 0 : 1;
}
