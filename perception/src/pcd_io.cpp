#include <vistask/perception/pcd_io.hpp>

#include <algorithm>
#include <exception>
#include <fstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <vistask/core/error.hpp>

#include "pcl_cloud.hpp"

namespace vistask::perception {

namespace {
bool has_field(const pcl::PCLPointCloud2& blob, const std::string& name) {
  return std::any_of(blob.fields.begin(), blob.fields.end(),
                     [&](const pcl::PCLPointField& f) { return f.name == name; });
}
}  // namespace

void write_pcd(const std::string& path, const OrganisedCloud& cloud, PcdFormat format) {
  if (static_cast<std::size_t>(cloud.width) * cloud.height != cloud.points.size())
    throw Error("write_pcd: '" + path + "': the cloud is " + std::to_string(cloud.width) + "x" +
                std::to_string(cloud.height) + " but holds " + std::to_string(cloud.points.size()) +
                " points");
  const pcl::PointCloud<pcl::PointXYZRGB> pc = to_pcl(cloud);
  int status = -1;
  try {
    pcl::PCDWriter writer;
    switch (format) {
      case PcdFormat::Ascii:
        status = writer.writeASCII(path, pc);
        break;
      case PcdFormat::Binary:
        status = writer.writeBinary(path, pc);
        break;
      case PcdFormat::BinaryCompressed:
        status = writer.writeBinaryCompressed(path, pc);
        break;
    }
  } catch (const std::exception& e) {
    throw Error("write_pcd: cannot write '" + path + "': " + e.what());
  }
  if (status != 0) throw Error("write_pcd: cannot write '" + path + "'");
}

OrganisedCloud read_pcd(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file.good()) throw Error("read_pcd: cannot open '" + path + "'");
  const std::uint64_t file_size = static_cast<std::uint64_t>(file.tellg());
  const std::string what = "read_pcd: cannot read '" + path + "' as a PCD file";

  // PCL's reader trusts the header (a garbage or truncated file can crash it): check the
  // header and that the file holds the data it announces before reading the points.
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned data_idx = 0;
  pcl::PCDReader reader;
  try {
    if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_idx) < 0)
      throw Error(what + ": bad header");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(what + ": " + e.what());
  }
  for (const char* f : {"x", "y", "z"})
    if (!has_field(blob, f))
      throw Error("read_pcd: '" + path + "' has no field '" + std::string(f) + "'");
  const std::uint64_t n_points = static_cast<std::uint64_t>(blob.width) * blob.height;
  const std::uint64_t body = static_cast<std::uint64_t>(blob.point_step) * n_points;
  if (blob.point_step == 0) throw Error(what + ": no point size in the header");
  if (data_type == 1 && file_size < data_idx + body)
    throw Error(what + ": the header announces " + std::to_string(n_points) +
                " points, the file is too short for them");
  if (data_type == 2) {
    // Binary compressed: two 32-bit sizes, then the compressed bytes.
    std::uint32_t sizes[2] = {0, 0};
    std::ifstream in(path, std::ios::binary);
    in.seekg(data_idx);
    in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
    if (!in || file_size < data_idx + sizeof(sizes) + sizes[0] || sizes[1] != body)
      throw Error(what + ": truncated or inconsistent compressed data");
  }
  OrganisedCloud empty;
  if (n_points == 0) return empty;

  int status = -1;
  try {
    status = reader.read(path, blob);
  } catch (const std::exception& e) {
    throw Error(what + ": " + e.what());
  }
  if (status < 0) throw Error(what);
  if (static_cast<std::size_t>(blob.width) * blob.height * blob.point_step != blob.data.size())
    throw Error("read_pcd: '" + path + "': the header's " + std::to_string(blob.width) + "x" +
                std::to_string(blob.height) + " points do not match its data");

  pcl::PointCloud<pcl::PointXYZRGB> pc;
  if (has_field(blob, "rgb") || has_field(blob, "rgba")) {
    pcl::fromPCLPointCloud2(blob, pc);
  } else {
    // Without colour: x, y, z only (converting to XYZRGB would warn about the missing field).
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    pc.resize(xyz.size());
    pc.width = xyz.width;
    pc.height = xyz.height;
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      pc[i].x = xyz[i].x;
      pc[i].y = xyz[i].y;
      pc[i].z = xyz[i].z;
      pc[i].r = pc[i].g = pc[i].b = 0;
    }
  }
  return from_pcl(pc);
}

}  // namespace vistask::perception
