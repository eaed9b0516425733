// vistask_tabletop_pcd: reads a PCD file and prints the table plane and the objects on it
// (thesis §4.3.1.3): per object its centroid, the size of its bounding box on the plane and
// the point on its top face above the centroid (thesis Fig. 4.7).
//
//   vistask_tabletop_pcd FILE.pcd [--up x,y,z] [--voxel M] [--threshold M] [--min-height M]
//                        [--max-height M] [--tolerance M] [--min-points N] [--reference]
//
// Frames: everything is in the cloud's frame k (the sensor frame for a recorded cloud).
// --up is the expected table normal in k, pointing away from the table (default 0,-1,0: a
// sensor with y down, looking horizontally). The fast path needs an organised cloud;
// --reference runs the accuracy-tuned reference on PCL (segment_tabletop_pcl) instead
// (also used, with a note, for an unorganised file). Lengths in metres.
//
// Exit code 0 when the segmentation ran (whatever it found: the status is printed), 1 on a
// bad file (read_pcd's checks and limits: docs/limits.md), 2 on a bad command line or
// option value. Every failure is one line on stderr; nothing escapes main.
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <vistask/core/error.hpp>
#include <vistask/perception/pcd_io.hpp>
#include <vistask/perception/tabletop.hpp>

#include "vistask_tabletop_pcd.hpp"

using namespace vistask;

namespace {

constexpr int kBadInput = 1;
constexpr int kBadOptions = 2;

int fail(int code, const std::string& what) {
  // One line, whatever the path (a file name may hold a newline) or the message holds.
  std::string line = what;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::fprintf(stderr, "vistask_tabletop_pcd: %s\n", line.c_str());
  return code;
}

int run(int argc, char** argv) {
  CLI::App app{"Segment the table plane and the objects on it in a PCD file"};
  std::string path;
  app.add_option("FILE", path, "PCD file (organised for the fast path)")->required();
  perception::TabletopParams params;
  std::vector<double> up{params.up_k[0], params.up_k[1], params.up_k[2]};
  app.add_option("--up", up, "expected table normal in the cloud's frame")
      ->delimiter(',')
      ->expected(3)
      ->default_str("0,-1,0");
  app.add_option("--voxel", params.voxel_size, "voxel size of the reference [m]")
      ->capture_default_str();
  app.add_option("--threshold", params.plane_threshold, "plane inlier distance [m]")
      ->capture_default_str();
  app.add_option("--min-height", params.min_height, "lowest object point above the plane [m]")
      ->capture_default_str();
  app.add_option("--max-height", params.max_height, "highest object point above the plane [m]")
      ->capture_default_str();
  app.add_option("--base-height", params.base_height,
                 "lowest point an object takes in beside it, above the plane [m]")
      ->capture_default_str();
  app.add_option("--tolerance", params.cluster_tolerance, "cluster neighbour distance [m]")
      ->capture_default_str();
  app.add_option("--min-points", params.min_cluster_points, "smallest object [points]")
      ->capture_default_str();
  bool reference = false;
  app.add_flag("--reference", reference,
               "run the accuracy-tuned PCL reference instead of the fast path");
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(kBadOptions, std::string(e.what()) + " (see --help)");
  }

  try {
    params.up_k = vpTranslationVector(up[0], up[1], up[2]);
    params.validate();
  } catch (const vistask::Error& e) {
    return fail(kBadOptions, e.what());
  }
  try {
    const perception::OrganisedCloud cloud = perception::read_pcd(path);
    std::printf("cloud %s (%ux%u, %zu valid points)\n", path.c_str(), cloud.width, cloud.height,
                cloud.valid_count());
    if (!reference && !cloud.organised()) {
      std::printf("unorganised cloud: PCL's pipeline instead of the fast path\n");
      reference = true;
    }
    std::printf("%s\n", reference ? "PCL reference pipeline" : "fast path");
    const perception::TabletopResult result =
        reference ? perception::segment_tabletop_pcl(cloud, params)
                  : perception::TabletopSegmenter(params).segment(cloud);
    if (result.dropped_points > 0)
      std::printf("%zu point%s left out (beyond %g m or not finite)\n", result.dropped_points,
                  result.dropped_points == 1 ? "" : "s", perception::kMaxTabletopCoordinate);
    if (result.voxel_enlarged)
      std::printf("voxel %g m: %g m would overflow PCL's voxel indices over this cloud\n",
                  result.voxel_size, params.voxel_size);
    std::printf("status %s\n", perception::to_string(result.status).c_str());
    if (result.status == perception::TabletopStatus::EmptyCloud ||
        result.status == perception::TabletopStatus::NoPlane)
      return 0;
    const perception::TablePlane& p = result.plane;
    std::printf("plane: normal (%.4f, %.4f, %.4f), d %.4f m, %zu inliers, hull of %zu points\n",
                p.normal[0], p.normal[1], p.normal[2], p.d, p.inliers, p.hull.size());
    std::printf("%zu objects\n", result.objects.size());
    for (std::size_t k = 0; k < result.objects.size(); ++k) {
      const perception::TabletopObject& o = result.objects[k];
      std::printf("object %zu: %zu points\n", k + 1, o.pixels.size());
      std::printf("  centroid (%.4f, %.4f, %.4f) m\n", o.centroid[0], o.centroid[1], o.centroid[2]);
      std::printf("  size %.3f x %.3f x %.3f m\n", o.extents[0], o.extents[1], o.extents[2]);
      std::printf("  top point (%.4f, %.4f, %.4f) m\n", o.top_point[0], o.top_point[1],
                  o.top_point[2]);
    }
  } catch (const vistask::Error& e) {
    return fail(kBadInput, e.what());
  } catch (const std::bad_alloc&) {
    return fail(kBadInput, "out of memory reading or segmenting '" + path + "'");
  } catch (const std::exception& e) {
    return fail(kBadInput, "'" + path + "': " + e.what());
  }
  return 0;
}

}  // namespace

int vistask_tabletop_pcd(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    return fail(kBadInput, e.what());
  } catch (...) {
    return fail(kBadInput, "unknown error");
  }
}
