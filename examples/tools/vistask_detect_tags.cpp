// vistask_detect_tags: detects the AprilTags in a grey image and prints, per tag, its id,
// its 4 corners in pixels, its pose cMt in the camera frame and whether the pose is
// ambiguous (the fronto-parallel flip).
//
//   vistask_detect_tags IMAGE [--family 36h11] [--tag-size 0.053]
//                       [--fx F --fy F --cx U --cy V | --camera-xml FILE --camera-name NAME]
//                       [--decimation N] [--pose-method homography-vvs] [--matrix]
//
// Frames: cMt is the pose of the tag frame t in the camera frame c (p_c = cMt * p_t), with
// t as in vistask/perception/tag_detector.hpp: origin at the tag centre, x right, y up on
// the printed tag, z out of the tag towards the camera; corner 0 is the printed tag's
// bottom-left, then counter-clockwise in the image. It prints t [m] and theta-u [rad], or
// with --matrix the 4x4 matrix.
//
// Intrinsics without --fx/--fy/--cx/--cy or --camera-xml: those of the camera that took
// ViSP's sample image AprilTag/AprilTag.pgm (px 615.1674805, py 615.1675415, u0 312.1889954,
// v0 243.4373779, from ViSP 3.5's testAprilTag.cpp and the vpDetectorAprilTag docs; the
// dataset's ground_truth_pose.txt holds poses only), with --tag-size 0.053 m for it.
//
// Exit code 0 when the detection ran (also with no tag: it prints "no tag"), 1 on a bad
// file or option value, CLI11's code on a bad command line.
#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <visp3/core/vpPoseVector.h>

#include <vistask/core/error.hpp>
#include <vistask/perception/image_io.hpp>
#include <vistask/perception/tag_detector.hpp>

using namespace vistask;
using perception::TagPoseMethod;

int main(int argc, char** argv) {
  CLI::App app{"Detect AprilTags in a grey image and print their corners and poses"};
  std::string image_path;
  app.add_option("IMAGE", image_path, "grey image (PGM, PNG, JPEG, ...)")->required();

  perception::TagDetectorParams params;
  params.tag_size = 0.053;
  const std::map<std::string, TagFamily> families{{"36h11", TagFamily::Tag36h11},
                                                  {"25h9", TagFamily::Tag25h9},
                                                  {"16h5", TagFamily::Tag16h5},
                                                  {"circle21h7", TagFamily::TagCircle21h7},
                                                  {"circle49h12", TagFamily::TagCircle49h12},
                                                  {"custom48h12", TagFamily::TagCustom48h12},
                                                  {"standard41h12", TagFamily::TagStandard41h12},
                                                  {"standard52h13", TagFamily::TagStandard52h13}};
  const std::map<std::string, TagPoseMethod> methods{
      {"homography", TagPoseMethod::Homography},
      {"homography-vvs", TagPoseMethod::HomographyVirtualVs},
      {"dementhon-vvs", TagPoseMethod::DementhonVirtualVs},
      {"lagrange-vvs", TagPoseMethod::LagrangeVirtualVs},
      {"best-residual-vvs", TagPoseMethod::BestResidualVirtualVs},
      {"homography-ortho-iter", TagPoseMethod::HomographyOrthogonalIteration}};
  app.add_option("--family", params.family, "tag family")
      ->transform(CLI::CheckedTransformer(families, CLI::ignore_case))
      ->default_str("36h11");
  app.add_option("--tag-size", params.tag_size, "side of the black square [m]")
      ->capture_default_str();
  app.add_option("--decimation", params.decimation, "quad decimation (>= 1)")
      ->capture_default_str();
  app.add_option("--threads", params.threads, "detector threads (>= 1)")->capture_default_str();
  app.add_option("--pose-method", params.pose_method, "pose estimation method")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case))
      ->default_str("homography-vvs");

  double fx = 615.1674805, fy = 615.1675415, cx = 312.1889954, cy = 243.4373779;
  auto* o_fx = app.add_option("--fx", fx, "focal length along u [px]");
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
  bool print_matrix = false;
  app.add_flag("--matrix", print_matrix, "print cMt as a 4x4 matrix instead of t and theta-u");
  CLI11_PARSE(app, argc, argv);

  try {
    const vpImage<unsigned char> I = perception::read_grey_image(image_path);
    const vpCameraParameters cam =
        o_xml->count() > 0
            ? perception::read_camera_xml(xml_path, camera_name, I.getWidth(), I.getHeight())
            : vpCameraParameters(fx, fy, cx, cy);
    perception::TagDetector detector(params);
    const perception::TagResult result = detector.detect(I, cam);

    std::printf("image %s (%ux%u), intrinsics px %.7g py %.7g u0 %.7g v0 %.7g, tag size %g m\n",
                image_path.c_str(), I.getWidth(), I.getHeight(), cam.get_px(), cam.get_py(),
                cam.get_u0(), cam.get_v0(), params.tag_size);
    if (result.status == perception::DetectStatus::InvalidCamera) {
      std::fprintf(stderr, "vistask_detect_tags: invalid intrinsics\n");
      return 1;
    }
    if (result.status != perception::DetectStatus::Ok) {
      std::printf("no tag\n");
      return 0;
    }
    std::vector<int> ids;
    for (const perception::TagDetection& tag : result.tags) {
      ids.push_back(tag.id);
      std::printf("tag %d\n  corners_px (u, v):", tag.id);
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
    }
    std::sort(ids.begin(), ids.end());
    std::printf("%zu tags, ids:", ids.size());
    for (int id : ids) std::printf(" %d", id);
    std::printf("\n");
  } catch (const vistask::Error& e) {
    std::fprintf(stderr, "vistask_detect_tags: %s\n", e.what());
    return 1;
  }
  return 0;
}
