#include <vistask/perception/cloud.hpp>

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vistask/core/error.hpp>

#include "pcl_cloud.hpp"  // perception's private PCL conversions

using namespace vistask::perception;
using ::testing::HasSubstr;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 7x5 depth image: depth 1 + 0.1 u + 0.01 v, missing at (2, 1) and (6, 4); colour (u, v, 9).
void make_images(vpImage<float>& depth, vpImage<vpRGBa>& colour) {
  depth.resize(5, 7);
  colour.resize(5, 7);
  for (unsigned v = 0; v < 5; ++v)
    for (unsigned u = 0; u < 7; ++u) {
      depth[v][u] = 1.0f + 0.1f * u + 0.01f * v;
      colour[v][u] = vpRGBa(static_cast<unsigned char>(u), static_cast<unsigned char>(v), 9, 255);
    }
  depth[1][2] = kNaN;
  depth[4][6] = kNaN;
}

}  // namespace

TEST(CloudFromDepth, KnownPixelsProjectBackThroughTheIntrinsics) {
  vpImage<float> depth;
  vpImage<vpRGBa> colour;
  make_images(depth, colour);
  const vpCameraParameters cam(500.0, 520.0, 3.25, 2.5);
  const OrganisedCloud cloud = cloud_from_depth(depth, colour, cam);
  ASSERT_EQ(cloud.width, 7u);
  ASSERT_EQ(cloud.height, 5u);
  ASSERT_EQ(cloud.points.size(), 35u);
  EXPECT_TRUE(cloud.organised());
  EXPECT_EQ(cloud.valid_count(), 33u);
  ASSERT_TRUE(cloud.intrinsics.has_value());
  for (unsigned v = 0; v < 5; ++v)
    for (unsigned u = 0; u < 7; ++u) {
      const CloudPoint& p = cloud.at(u, v);
      EXPECT_EQ(p.r, u);
      EXPECT_EQ(p.g, v);
      EXPECT_EQ(p.b, 9);
      if (!std::isfinite(depth[v][u])) {
        EXPECT_FALSE(p.valid());
        EXPECT_TRUE(std::isnan(p.x) && std::isnan(p.y) && std::isnan(p.z));
        EXPECT_FALSE(point_at(cloud, static_cast<int>(u), static_cast<int>(v)).has_value());
        continue;
      }
      // The identity: the point projects back to its pixel, at its depth.
      ASSERT_TRUE(p.valid());
      EXPECT_FLOAT_EQ(p.z, depth[v][u]);
      EXPECT_NEAR(cam.get_u0() + cam.get_px() * p.x / p.z, u, 1e-4);
      EXPECT_NEAR(cam.get_v0() + cam.get_py() * p.y / p.z, v, 1e-4);
      const auto q = point_at(cloud, static_cast<int>(u), static_cast<int>(v));
      ASSERT_TRUE(q.has_value());
      EXPECT_FLOAT_EQ(static_cast<float>((*q)[0]), p.x);
      EXPECT_FLOAT_EQ(static_cast<float>((*q)[1]), p.y);
      EXPECT_FLOAT_EQ(static_cast<float>((*q)[2]), p.z);
    }
  // One known pixel by hand: (6, 0) at depth 1.6 -> x = (6 - 3.25) / 500 * 1.6.
  EXPECT_NEAR(cloud.at(6, 0).x, 2.75 / 500.0 * 1.6, 1e-6);
  EXPECT_NEAR(cloud.at(6, 0).y, -2.5 / 520.0 * 1.6, 1e-6);
}

TEST(CloudFromDepth, OutsideTheGridIsNullopt) {
  vpImage<float> depth;
  vpImage<vpRGBa> colour;
  make_images(depth, colour);
  const OrganisedCloud cloud = cloud_from_depth(depth, colour, vpCameraParameters(500, 500, 3, 2));
  EXPECT_FALSE(point_at(cloud, -1, 0).has_value());
  EXPECT_FALSE(point_at(cloud, 0, -1).has_value());
  EXPECT_FALSE(point_at(cloud, 7, 0).has_value());
  EXPECT_FALSE(point_at(cloud, 0, 5).has_value());
  EXPECT_TRUE(point_at(cloud, 6, 3).has_value());
}

TEST(CloudFromDepth, ZeroAndNegativeDepthAreMissing) {
  vpImage<float> depth(2, 2, 1.0f);
  vpImage<vpRGBa> colour(2, 2);
  depth[0][1] = 0.0f;
  depth[1][0] = -1.0f;
  depth[1][1] = std::numeric_limits<float>::infinity();
  const OrganisedCloud cloud = cloud_from_depth(depth, colour, vpCameraParameters(1, 1, 0, 0));
  EXPECT_EQ(cloud.valid_count(), 1u);
}

TEST(CloudFromDepth, ReusesTheCloudAcrossSizes) {
  vpImage<float> depth;
  vpImage<vpRGBa> colour;
  make_images(depth, colour);
  const vpCameraParameters cam(500.0, 500.0, 3.0, 2.0);
  OrganisedCloud cloud;
  cloud_from_depth(vpImage<float>(10, 20, 2.0f), vpImage<vpRGBa>(10, 20), cam, cloud);
  EXPECT_EQ(cloud.points.size(), 200u);
  cloud_from_depth(depth, colour, cam, cloud);
  const OrganisedCloud fresh = cloud_from_depth(depth, colour, cam);
  ASSERT_EQ(cloud.points.size(), fresh.points.size());
  EXPECT_EQ(cloud.width, 7u);
  EXPECT_EQ(cloud.height, 5u);
  for (std::size_t i = 0; i < fresh.points.size(); ++i) {
    if (!fresh.points[i].valid()) {
      EXPECT_FALSE(cloud.points[i].valid());
      continue;
    }
    EXPECT_EQ(cloud.points[i].x, fresh.points[i].x);
    EXPECT_EQ(cloud.points[i].z, fresh.points[i].z);
  }
}

TEST(CloudFromDepth, SizeMismatchNamesBothSizes) {
  try {
    cloud_from_depth(vpImage<float>(4, 6), vpImage<vpRGBa>(4, 5), vpCameraParameters());
    FAIL() << "no error";
  } catch (const vistask::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("5x4"));
    EXPECT_THAT(e.what(), HasSubstr("6x4"));
  }
}

TEST(PclCloud, RoundTripKeepsTheGridTheColoursAndTheMissingPoints) {
  vpImage<float> depth;
  vpImage<vpRGBa> colour;
  make_images(depth, colour);
  const OrganisedCloud cloud = cloud_from_depth(depth, colour, vpCameraParameters(500, 500, 3, 2));
  const pcl::PointCloud<pcl::PointXYZRGB> pc = to_pcl(cloud);
  EXPECT_EQ(pc.width, 7u);
  EXPECT_EQ(pc.height, 5u);
  EXPECT_TRUE(pc.isOrganized());
  EXPECT_FALSE(pc.is_dense);
  EXPECT_TRUE(std::isnan(pc.at(2, 1).x));
  EXPECT_FLOAT_EQ(pc.at(3, 4).z, cloud.at(3, 4).z);
  EXPECT_EQ(pc.at(3, 4).r, 3);
  EXPECT_EQ(pc.at(3, 4).g, 4);

  const OrganisedCloud back = from_pcl(pc);
  EXPECT_EQ(back.width, cloud.width);
  EXPECT_EQ(back.height, cloud.height);
  EXPECT_EQ(back.valid_count(), cloud.valid_count());
  ASSERT_EQ(back.points.size(), cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const CloudPoint &a = cloud.points[i], &b = back.points[i];
    EXPECT_EQ(a.valid(), b.valid()) << i;
    EXPECT_EQ(a.r, b.r);
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.b, b.b);
    if (a.valid()) {
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.z, b.z);
    }
  }
}

TEST(PclCloud, DenseCloudAndPartlyFinitePoints) {
  pcl::PointCloud<pcl::PointXYZRGB> pc(3, 2);
  for (auto& p : pc) {
    p.x = 1.0f;
    p.y = 2.0f;
    p.z = 3.0f;
  }
  pc.at(1, 1).x = kNaN;  // a point with one bad coordinate is missing as a whole
  const OrganisedCloud c = from_pcl(pc);
  EXPECT_EQ(c.valid_count(), 5u);
  EXPECT_TRUE(std::isnan(c.at(1, 1).z));
  OrganisedCloud dense = c;
  dense.at(1, 1) = CloudPoint{0.0f, 0.0f, 1.0f, 0, 0, 0};
  EXPECT_TRUE(to_pcl(dense).is_dense);
}
