#pragma once
//! \file dynamics/scene_view.hpp
//! What the renderers see of a DynamicWorld: solids of the RGB-D sensor's scene
//! (RgbdScene) and the dots and tags of a camera's scene (what ImageRenderer draws) bound
//! to the world's bodies, each with its pose in its body's frame o. SceneView::update
//! writes them at the bodies' current poses: a drawer shows at its opening, a jar lid and a
//! turntable at their angles, a free box where it lies, slides or is held by a gripper's
//! weld. The arm and its tool are not drawn.
//!
//! Frames: the world's base frame f is the renderers' world frame w (the scene's wMo, a
//! camera's wMc, a sensor's wMk are poses in f).

#include <cstdint>
#include <string>
#include <vector>

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpRGBa.h>

#include <vistask/robots/cameras/render_scene.hpp>
#include <vistask/robots/dynamics/dynamic_world.hpp>
#include <vistask/robots/rgbd/rgbd_scene.hpp>

namespace vistask::robots {

//! What an ImageRenderer draws besides its background plane: the dots and the tags of
//! ImageRenderer::render.
struct CameraScene {
  std::vector<DotMarker> dots;
  std::vector<TagMarker> tags;
};

//! A solid on a body of the world (a surface or an object, by name): `solid.wMo` holds the
//! solid's pose in the body's frame o (oMs); update() writes fMo * oMs there.
struct SolidBinding {
  std::string body;
  SceneSolid solid;
};

//! A tag on a body: `tag.pose` holds oMt, the tag frame in the body's frame (attachment
//! World); update() writes fMo * oMt there.
struct TagBinding {
  std::string body;
  TagMarker tag;
};

//! A dot on a body: `dot.center` and `dot.normal` are in the body's frame (attachment
//! World); update() writes them in f.
struct DotBinding {
  std::string body;
  DotMarker dot;
};

//! The solids of a body's collision shapes as DynamicWorld built them, one per shape in
//! their order (a drawer: its box, then its handle bar; a plane: the 2 cm slab under its
//! face), with ids first_id, first_id + 1, ... and `colour`. DART's boxes, spheres,
//! cylinders and capsules become Shape::Box, Sphere, Cylinder and Capsule of the same
//! extents. Throws vistask::Error naming an unknown body, a first_id of 0, or ids that would
//! pass 65535.
std::vector<SolidBinding> collision_solids(const DynamicWorld& world, const std::string& body,
                                           std::uint16_t first_id,
                                           const vpRGBa& colour = vpRGBa(200, 200, 200, 255));

//! A set of bindings on one world (a handle: copies of the world share it). The bindings are
//! checked as they are added; update() then never fails.
class SceneView {
 public:
  explicit SceneView(DynamicWorld world);

  //! Adds a binding. Throws vistask::Error naming the body and the bad value: a body that
  //! is neither a surface nor an object of the world; a solid id of 0 or already bound; a
  //! size that is not finite and > 0 where the shape uses it, a capsule shorter than its
  //! diameter, or a pose in o that is not a rigid transform (RgbdScene::validate's checks);
  //! a tag or dot that its validate() refuses, or attached to the end-effector; a tag
  //! (family and id) or a dot name already bound.
  void add(const SolidBinding& binding);
  void add(const std::vector<SolidBinding>& bindings);
  void add(const TagBinding& binding);
  void add(const DotBinding& binding);
  //! Binds a body's collision solids (collision_solids) and returns the id after the last.
  std::uint16_t add_body(const std::string& body, std::uint16_t first_id,
                         const vpRGBa& colour = vpRGBa(200, 200, 200, 255));

  //! Writes the bound solids into `scene` (the solid of the same id replaced, or appended)
  //! and the bound tags and dots into `camera` (the tag of the same family and id, the dot
  //! of the same name, replaced, or appended), at the bodies' current poses. The other
  //! solids, tags and dots are left as they are. Never throws.
  void update(RgbdScene& scene, CameraScene& camera) const;
  void update(RgbdScene& scene) const;
  void update(CameraScene& camera) const;

  const DynamicWorld& world() const { return world_; }
  const std::vector<SolidBinding>& solids() const { return solids_; }
  const std::vector<TagBinding>& tags() const { return tags_; }
  const std::vector<DotBinding>& dots() const { return dots_; }

 private:
  DynamicWorld world_;
  std::vector<SolidBinding> solids_;
  std::vector<TagBinding> tags_;
  std::vector<DotBinding> dots_;
};

}  // namespace vistask::robots
