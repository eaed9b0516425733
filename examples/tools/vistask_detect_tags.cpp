// vistask_detect_tags: detects the AprilTags in a grey image and prints, per tag, its id,
// its 4 corners in pixels, its pose cMt in the camera frame, whether the pose is ambiguous
// (the fronto-parallel flip), and how well it was decoded (hamming distance, decision
// margin).
//
//   vistask_detect_tags IMAGE --tag-size M [--tag-size-id ID=M ...]
//                       (--fx F --fy F --cx U --cy V | --camera-xml FILE --camera-name NAME)
//                       [--family 36h11] [--decimation N] [--pose-method planar]
//                       [--no-refine] [--matrix]
//   vistask_detect_tags IMAGE --sample-camera
//
// Frames: cMt is the pose of the tag frame t in the camera frame c (p_c = cMt * p_t), with
// t as in vistask/perception/tag_detector.hpp: origin at the tag centre, x right, y up on
// the printed tag, z out of the tag towards the camera; corner 0 is the printed tag's
// bottom-left, then counter-clockwise in the image. It prints t [m] and theta-u [rad], or
// with --matrix the 4x4 matrix.
//
// The intrinsics and the tag size are required: a pose from another camera's intrinsics or
// another tag's size looks plausible and is wrong. --sample-camera stands for those of the
// camera that took ViSP's sample image AprilTag/AprilTag.pgm (px 615.1674805,
// py 615.1675415, u0 312.1889954, v0 243.4373779, from ViSP 3.5's testAprilTag.cpp and the
// vpDetectorAprilTag docs; the dataset's ground_truth_pose.txt holds poses only), with
// tags of 0.053 m unless --tag-size says otherwise. --tag-size-id gives one id its own size
// (ViSP's tutorial-apriltag-detector-live: tags of several sizes in one scene); its pose is
// re-estimated from the same corners.
//
// Images: binary PGM or PPM, PNG or JPEG, within the limits of docs/limits.md
// (sides up to 32767 px, 2^26 pixels, files up to 256 MiB).
//
// Exit status 0 when the detection ran (also with no tag: it prints "no tag"); 1 on a bad
// input (an image or camera file that cannot be read, an image too small or too large for
// the detector); 2 on a bad command line or option value (a focal length that is not
// positive, a tag size that is not positive, ...). Every error is one line on stderr that
// names the file or the option; the tool ends by no signal and no exception.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <visp3/core/vpPoseVector.h>

#include "tag_decode_quality.hpp"
#include "vistask_detect_tags.hpp"

#include <vistask/core/error.hpp>
#include <vistask/perception/image_io.hpp>
#include <vistask/perception/tag_detector.hpp>

using namespace vistask;
using perception::TagPoseMethod;

namespace {

constexpr int kBadInput = 1;
constexpr int kBadOption = 2;

// Prints one line on stderr: control characters (a newline in a path or in a library's
// message) are shown as '?'.
int fail(int status, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  std::fprintf(stderr, "vistask_detect_tags: %s\n", line.c_str());
  return status;
}

// A bad option value: the error names the option.
struct OptionError {
  std::string message;
};

void require(bool ok, const std::string& option, double value, const char* what) {
  if (!ok) throw OptionError{option + " = " + format_value(value) + " " + what};
}

// "ID=M" of --tag-size-id.
std::pair<int, double> parse_id_size(const std::string& s) {
  const OptionError bad{"--tag-size-id '" + s + "' is not ID=M (an id >= 0, a size in m)"};
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) throw bad;
  try {
    std::size_t id_end = 0, size_end = 0;
    const int id = std::stoi(s.substr(0, eq), &id_end);
    const double size = std::stod(s.substr(eq + 1), &size_end);
    if (id_end != eq || size_end != s.size() - eq - 1 || id < 0) throw bad;
    return {id, size};
  } catch (const std::logic_error&) {  // std::invalid_argument, std::out_of_range
    throw bad;
  }
}

int run(int argc, char** argv) {
  CLI::App app{"Detect AprilTags in a grey image and print their corners and poses"};
  std::string image_path;
  app.add_option("IMAGE", image_path, "grey image (binary PGM or PPM, PNG, JPEG)")->required();

  perception::TagDetectorParams params;
  params.tag_size = 0.0;  // required, or --sample-camera
  const std::map<std::string, TagFamily> families{{"36h11", TagFamily::Tag36h11},
                                                  {"25h9", TagFamily::Tag25h9},
                                                  {"16h5", TagFamily::Tag16h5},
                                                  {"circle21h7", TagFamily::TagCircle21h7},
                                                  {"circle49h12", TagFamily::TagCircle49h12},
                                                  {"custom48h12", TagFamily::TagCustom48h12},
                                                  {"standard41h12", TagFamily::TagStandard41h12},
                                                  {"standard52h13", TagFamily::TagStandard52h13}};
  const std::map<std::string, TagPoseMethod> methods{
      {"planar", TagPoseMethod::PlanarGaussNewton},
      {"homography", TagPoseMethod::Homography},
      {"homography-vvs", TagPoseMethod::HomographyVirtualVs},
      {"dementhon-vvs", TagPoseMethod::DementhonVirtualVs},
      {"lagrange-vvs", TagPoseMethod::LagrangeVirtualVs},
      {"best-residual-vvs", TagPoseMethod::BestResidualVirtualVs},
      {"homography-ortho-iter", TagPoseMethod::HomographyOrthogonalIteration}};
  app.add_option("--family", params.family, "tag family")
      ->transform(CLI::CheckedTransformer(families, CLI::ignore_case))
      ->default_str("36h11");
  auto* o_size = app.add_option("--tag-size", params.tag_size,
                                "side of the black square [m] (required, but for --sample-camera: "
                                "0.053)");
  std::vector<std::string> sizes_by_id;
  app.add_option("--tag-size-id", sizes_by_id,
                 "ID=M: the side of tag ID's black square [m], where it differs from --tag-size "
                 "(repeatable)")
      ->take_all()
      ->allow_extra_args(false);
  bool no_refine = false;
  app.add_flag("--no-refine", no_refine,
               "keep the detector's corners (no refinement from the square's edges)");
  app.add_option("--decimation", params.decimation, "quad decimation (1 to 4096)")
      ->capture_default_str();
  app.add_option("--threads", params.threads, "detector threads (1 to 256)")->capture_default_str();
  app.add_option("--pose-method", params.pose_method, "pose estimation method")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case))
      ->default_str("planar");

  double fx = 0, fy = 0, cx = 0, cy = 0;
  auto* o_fx = app.add_option("--fx", fx, "focal length along u [px] (with --fy --cx --cy)");
  auto* o_fy = app.add_option("--fy", fy, "focal length along v [px]");
  auto* o_cx = app.add_option("--cx", cx, "principal point u [px]");
  auto* o_cy = app.add_option("--cy", cy, "principal point v [px]");
  for (auto* a : {o_fx, o_fy, o_cx, o_cy})
    for (auto* b : {o_fx, o_fy, o_cx, o_cy})
      if (a != b) a->needs(b);
  std::string xml_path, camera_name;
  auto* o_xml =
      app.add_option("--camera-xml", xml_path, "ViSP camera XML file (vpXmlParserCamera)");
  auto* o_name = app.add_option("--camera-name", camera_name, "camera name in --camera-xml");
  o_xml->needs(o_name);
  o_name->needs(o_xml);
  for (auto* o : {o_fx, o_fy, o_cx, o_cy}) o_xml->excludes(o);
  bool sample_camera = false;
  auto* o_sample = app.add_flag("--sample-camera", sample_camera,
                                "the intrinsics (and, without --tag-size, the 0.053 m tags) of "
                                "ViSP's sample image AprilTag/AprilTag.pgm");
  for (auto* o : {o_fx, o_fy, o_cx, o_cy, o_xml}) o_sample->excludes(o);
  bool print_matrix = false;
  app.add_flag("--matrix", print_matrix, "print cMt as a 4x4 matrix instead of t and theta-u");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    return fail(kBadOption, std::string(e.what()) + " (see --help)");
  }

  // Option values, checked here so that the error names the option (ViSP would throw a
  // vpException on a zero focal length, and TagDetectorParams names its own fields).
  std::map<int, double> size_of_id;
  try {
    if (sample_camera) {
      fx = 615.1674805, fy = 615.1675415, cx = 312.1889954, cy = 243.4373779;
      if (o_size->count() == 0) params.tag_size = 0.053;
    }
    if (o_fx->count() > 0) {
      require(std::isfinite(fx) && fx > 0, "--fx", fx, "is not a positive focal length [px]");
      require(std::isfinite(fy) && fy > 0, "--fy", fy, "is not a positive focal length [px]");
      require(std::isfinite(cx), "--cx", cx, "is not a finite principal point [px]");
      require(std::isfinite(cy), "--cy", cy, "is not a finite principal point [px]");
    }
    if (o_size->count() > 0 || sample_camera)
      require(std::isfinite(params.tag_size) && params.tag_size > 0, "--tag-size", params.tag_size,
              "is not a positive length [m]");
    for (const std::string& s : sizes_by_id) {
      const auto [id, size] = parse_id_size(s);
      require(std::isfinite(size) && size > 0, "--tag-size-id " + std::to_string(id), size,
              "is not a positive length [m]");
      size_of_id[id] = size;
    }
    params.refine_corners = !no_refine;
    require(params.decimation >= 1 && params.decimation <= perception::kMaxTagDecimation,
            "--decimation", params.decimation,
            ("is not in 1.." + format_value(perception::kMaxTagDecimation)).c_str());
    require(params.threads >= 1 && params.threads <= perception::kMaxTagThreads, "--threads",
            params.threads, ("is not in 1.." + std::to_string(perception::kMaxTagThreads)).c_str());
    const bool have_intrinsics = sample_camera || o_xml->count() > 0 || o_fx->count() > 0;
    if (!have_intrinsics)
      throw OptionError{
          "the intrinsics are required: --fx --fy --cx --cy, or --camera-xml FILE --camera-name "
          "NAME, or --sample-camera"};
    if (o_size->count() == 0 && !sample_camera)
      throw OptionError{"--tag-size is required (the side of the black square [m])"};
    params.validate();
  } catch (const OptionError& e) {
    return fail(kBadOption, e.message);
  } catch (const vistask::Error& e) {
    return fail(kBadOption, std::string("options: ") + e.what());
  }

  {
    vpImage<unsigned char> I;
    vpCameraParameters cam;
    try {
      I = perception::read_grey_image(image_path);
      cam = o_xml->count() > 0
                ? perception::read_camera_xml(xml_path, camera_name, I.getWidth(), I.getHeight())
                : vpCameraParameters(fx, fy, cx, cy);
    } catch (const vistask::Error& e) {
      return fail(kBadInput, e.what());
    }
    // Built once the input is known to be good: building a detector takes about 0.2 s.
    perception::TagDetector detector(params);
    const perception::TagResult result = detector.detect(I, cam);

    switch (result.status) {
      case perception::DetectStatus::Ok:
      case perception::DetectStatus::NoTag:
        break;
      case perception::DetectStatus::ImageTooSmall:
        return fail(kBadInput, "'" + image_path + "' (" + std::to_string(I.getWidth()) + "x" +
                                   std::to_string(I.getHeight()) +
                                   ") is too small for detection at decimation " +
                                   format_value(params.decimation) + ": at least " +
                                   std::to_string(perception::kMinTagImageSidePx) +
                                   " px in width and height once decimated");
      case perception::DetectStatus::ImageTooLarge:
        return fail(kBadInput,
                    "'" + image_path + "' (" + std::to_string(I.getWidth()) + "x" +
                        std::to_string(I.getHeight()) + ") is too large for detection: at most " +
                        std::to_string(perception::kMaxTagImageSidePx) + " px in width and height");
      case perception::DetectStatus::InvalidCamera:
        return fail(kBadInput, "invalid intrinsics px " + format_value(cam.get_px()) + " py " +
                                   format_value(cam.get_py()) + " u0 " +
                                   format_value(cam.get_u0()) + " v0 " +
                                   format_value(cam.get_v0()));
      case perception::DetectStatus::EmptyImage:
        return fail(kBadInput, "'" + image_path + "' holds an empty image");
    }

    std::printf("image %s (%ux%u), intrinsics px %.7g py %.7g u0 %.7g v0 %.7g, tag size %g m",
                image_path.c_str(), I.getWidth(), I.getHeight(), cam.get_px(), cam.get_py(),
                cam.get_u0(), cam.get_v0(), params.tag_size);
    for (const auto& [id, size] : size_of_id) std::printf(", id %d: %g m", id, size);
    std::printf("%s\n", params.refine_corners ? "" : ", corners not refined");
    if (result.status != perception::DetectStatus::Ok) {
      std::printf("no tag\n");
      return 0;
    }
    const std::vector<tools::DecodeQuality> qualities =
        tools::decode_quality(I, params.family, params.decimation, params.threads);
    std::vector<int> ids;
    for (perception::TagDetection tag : result.tags) {
      ids.push_back(tag.id);
      double size = params.tag_size;
      if (const auto it = size_of_id.find(tag.id); it != size_of_id.end()) {
        // The same corners seen as a tag of another size: the pose scales with the size
        // (a plane square's projection does not see the scale); refined from there by VVS.
        size = it->second;
        vpHomogeneousMatrix guess = tag.cMt;
        guess.insert(tag.cMt.getTranslationVector() * (size / params.tag_size));
        if (const auto p = perception::tag_pose_from_corners(tag.corners_px, cam, size, guess)) {
          tag.cMt = p->cMt;
          tag.residual = p->residual;
        } else {
          tag.cMt = guess;
        }
      }
      std::printf("tag %d (%g m)\n  corners_px (u, v):", tag.id, size);
      for (const vpImagePoint& p : tag.corners_px)
        std::printf(" (%.2f, %.2f)", p.get_u(), p.get_v());
      std::printf("\n");
      if (print_matrix) {
        std::printf("  cMt:\n");
        for (unsigned r = 0; r < 4; ++r)
          std::printf("    % .6f % .6f % .6f % .6f\n", tag.cMt[r][0], tag.cMt[r][1], tag.cMt[r][2],
                      tag.cMt[r][3]);
      } else {
        const vpPoseVector p(tag.cMt);
        std::printf("  cMt: t = (%.4f, %.4f, %.4f) m, theta_u = (%.4f, %.4f, %.4f) rad\n", p[0],
                    p[1], p[2], p[3], p[4], p[5]);
      }
      std::printf("  residual %.3g, ambiguous %s\n", tag.residual, tag.ambiguous ? "yes" : "no");
      const double side_px = vpImagePoint::distance(tag.corners_px[0], tag.corners_px[2]);
      if (const auto q = tools::match_quality(qualities, tag.id, tag.corners_px, 0.25 * side_px))
        std::printf("  hamming %d, decision margin %.1f\n", q->hamming, q->decision_margin);
      else
        std::printf("  hamming -, decision margin -\n");
    }
    std::sort(ids.begin(), ids.end());
    std::printf("%zu tags, ids:", ids.size());
    for (int id : ids) std::printf(" %d", id);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int vistask_detect_tags(int argc, char** argv) {
  // Whatever escapes (std::bad_alloc, a library's exception): one line and status 1, never
  // std::terminate.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    return fail(kBadInput, std::string("unexpected error: ") + e.what());
  } catch (...) {
    return fail(kBadInput, "unexpected error");
  }
}
