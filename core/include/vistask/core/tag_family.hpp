#pragma once
//! \file tag_family.hpp
//! AprilTag families, shared by the renderer (robots) and the detector (perception).

#include <string>

namespace vistask {

//! AprilTag families (vpDetectorAprilTag::vpAprilTagFamily, without the deprecated ones).
//! The detector takes every family ViSP was built with (perception::is_available); the
//! renderer draws the three square families whose layout robots::tag_layout gives.
enum class TagFamily {
  Tag36h11,          //!< 10x10 cells, black square 8x8 (587 ids); the recommended family
  Tag25h9,           //!< 9x9 cells, black square 7x7 (35 ids)
  Tag16h5,           //!< 8x8 cells, black square 6x6 (30 ids)
  TagCircle21h7,     //!< circular layout
  TagCircle49h12,    //!< circular layout (ViSP: only when built with the big families)
  TagCustom48h12,    //!< (idem)
  TagStandard41h12,  //!< (idem)
  TagStandard52h13,  //!< (idem)
};

//! The family's name as libapriltag spells it ("tag36h11", "tagStandard41h12"), or
//! "TagFamily(n)" for a value outside the enumeration.
inline std::string to_string(TagFamily family) {
  switch (family) {
    case TagFamily::Tag36h11:
      return "tag36h11";
    case TagFamily::Tag25h9:
      return "tag25h9";
    case TagFamily::Tag16h5:
      return "tag16h5";
    case TagFamily::TagCircle21h7:
      return "tagCircle21h7";
    case TagFamily::TagCircle49h12:
      return "tagCircle49h12";
    case TagFamily::TagCustom48h12:
      return "tagCustom48h12";
    case TagFamily::TagStandard41h12:
      return "tagStandard41h12";
    case TagFamily::TagStandard52h13:
      return "tagStandard52h13";
  }
  return "TagFamily(" + std::to_string(static_cast<int>(family)) + ")";
}

}  // namespace vistask
