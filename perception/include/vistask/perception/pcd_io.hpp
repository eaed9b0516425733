#pragma once
//! \file pcd_io.hpp
//! Read and write organised clouds as PCD files (PCL's format, through pcl::io), so that
//! recorded clouds can be segmented offline. The file keeps the cloud's width and height;
//! intrinsics are not stored in PCD files and come back unset.

#include <string>

#include <vistask/perception/cloud.hpp>

namespace vistask::perception {

//! PCD data encodings.
enum class PcdFormat {
  Ascii,             //!< text, one point per line
  Binary,            //!< raw little-endian records
  BinaryCompressed,  //!< LZF-compressed, field by field
};

//! Writes x, y, z (NaN where missing) and rgb, with the cloud's width and height. Throws
//! vistask::Error naming the file if it cannot be written or if the cloud's width x height
//! is not its number of points.
void write_pcd(const std::string& path, const OrganisedCloud& cloud,
               PcdFormat format = PcdFormat::Binary);

//! Reads a PCD file with at least x, y and z fields (rgb or rgba optional: grey 0 without
//! them). Throws vistask::Error naming the file if it is missing, malformed, or lacks x, y
//! or z.
OrganisedCloud read_pcd(const std::string& path);

}  // namespace vistask::perception
