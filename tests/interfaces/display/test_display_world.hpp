#pragma once
// The display tests run in example 10's world (examples/common/display_world.hpp).

#include "../../../examples/common/display_world.hpp"

namespace vistask::test {
using examples::DisplayWorld;
using examples::scene_frame;
}  // namespace vistask::test
