#include <vistask/robots/dynamics/scene_view.hpp>

#include <algorithm>

#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/CapsuleShape.hpp>
#include <dart/dynamics/CylinderShape.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/SphereShape.hpp>

#include <vistask/core/error.hpp>

#include "world_state.hpp"

namespace vistask::robots {

namespace {

// The body of a surface or an object named `name`; nullptr when there is none.
const dart::dynamics::BodyNode* find_body(const DynamicWorld::State& s, const std::string& name) {
  for (const DynamicWorld::State::Object& o : s.objects)
    if (o.name == name) return o.body;
  if (std::find(s.surfaces.begin(), s.surfaces.end(), name) == s.surfaces.end()) return nullptr;
  const dart::dynamics::SkeletonPtr skeleton = s.world->getSkeleton(name);
  return skeleton ? skeleton->getRootBodyNode() : nullptr;
}

const dart::dynamics::BodyNode& body_of(const DynamicWorld& world, const std::string& name,
                                        const std::string& who) {
  const dart::dynamics::BodyNode* body = find_body(*world.state(), name);
  if (body == nullptr)
    throw Error(who + ": the world has no surface or object named '" + name + "'");
  return *body;
}

vpHomogeneousMatrix pose_of(const DynamicWorld& world, const std::string& name) {
  return to_visp(find_body(*world.state(), name)->getWorldTransform());
}

}  // namespace

std::vector<SolidBinding> collision_solids(const DynamicWorld& world, const std::string& body,
                                           std::uint16_t first_id, const vpRGBa& colour) {
  const std::string who = "collision_solids of '" + body + "'";
  const dart::dynamics::BodyNode& node = body_of(world, body, who);
  if (first_id == 0) throw Error(who + ": first_id 0 is reserved for 'nothing'");
  namespace dd = dart::dynamics;
  std::vector<SolidBinding> out;
  for (const dd::ShapeNode* shape_node : node.getShapeNodesWith<dd::CollisionAspect>()) {
    const dd::Shape* shape = shape_node->getShape().get();
    SceneSolid s;
    s.colour = colour;
    s.wMo = to_visp(shape_node->getRelativeTransform());
    if (const auto* box = dynamic_cast<const dd::BoxShape*>(shape)) {
      const Eigen::Vector3d& e = box->getSize();
      s.shape = Shape::Box;
      s.size = {{e[0], e[1], e[2]}};
    } else if (const auto* sphere = dynamic_cast<const dd::SphereShape*>(shape)) {
      s.shape = Shape::Sphere;
      s.size = {{2.0 * sphere->getRadius(), 0.0, 0.0}};
    } else if (const auto* cylinder = dynamic_cast<const dd::CylinderShape*>(shape)) {
      s.shape = Shape::Cylinder;
      s.size = {{2.0 * cylinder->getRadius(), 0.0, cylinder->getHeight()}};
    } else if (const auto* capsule = dynamic_cast<const dd::CapsuleShape*>(shape)) {
      // DART's height is the cylindrical part's; the scene's capsule length has both caps.
      s.shape = Shape::Capsule;
      s.size = {
          {2.0 * capsule->getRadius(), 0.0, capsule->getHeight() + 2.0 * capsule->getRadius()}};
    } else {
      throw Error(who + ": a shape of type " + shape->getType() + " has no scene solid");
    }
    const unsigned id = first_id + out.size();
    if (id > 65535)
      throw Error(who + ": its solids from id " + std::to_string(first_id) + " pass id 65535");
    s.id = static_cast<std::uint16_t>(id);
    out.push_back({body, s});
  }
  return out;
}

SceneView::SceneView(DynamicWorld world) : world_(std::move(world)) {}

void SceneView::add(const SolidBinding& b) {
  const std::string who = "SceneView: solid " + std::to_string(b.solid.id) + " on '" + b.body + "'";
  body_of(world_, b.body, who);
  for (const SolidBinding& other : solids_)
    if (other.solid.id == b.solid.id)
      throw Error(who + ": id " + std::to_string(b.solid.id) + " is already bound (on '" +
                  other.body + "')");
  RgbdScene one;
  one.solids.push_back(b.solid);
  try {
    one.validate();
  } catch (const Error& e) {
    // "RgbdScene: solid 0 (id 3, box): ..." names the pose wMo; here it is oMs.
    std::string what = e.what();
    const std::size_t colon = what.find("): ");
    what = colon == std::string::npos ? what : what.substr(colon + 3);
    const std::size_t wmo = what.find("wMo");
    if (wmo != std::string::npos) what.replace(wmo, 3, "its pose in the body's frame");
    throw Error(who + ": " + what);
  }
  solids_.push_back(b);
}

void SceneView::add(const std::vector<SolidBinding>& bindings) {
  for (const SolidBinding& b : bindings) add(b);
}

void SceneView::add(const TagBinding& b) {
  const std::string who = "SceneView: tag " + to_string(b.tag.family) + " id " +
                          std::to_string(b.tag.id) + " on '" + b.body + "'";
  body_of(world_, b.body, who);
  if (b.tag.attachment != Attachment::World)
    throw Error(who + ": its attachment must be World (its pose is in the body's frame)");
  try {
    b.tag.validate();
  } catch (const Error& e) {
    throw Error(who + ": " + e.what());
  }
  for (const TagBinding& other : tags_)
    if (other.tag.family == b.tag.family && other.tag.id == b.tag.id)
      throw Error(who + ": that tag is already bound (on '" + other.body + "')");
  tags_.push_back(b);
}

void SceneView::add(const DotBinding& b) {
  const std::string who = "SceneView: dot \"" + b.dot.name + "\" on '" + b.body + "'";
  body_of(world_, b.body, who);
  if (b.dot.attachment != Attachment::World)
    throw Error(who + ": its attachment must be World (its centre is in the body's frame)");
  try {
    b.dot.validate();
  } catch (const Error& e) {
    throw Error(who + ": " + e.what());
  }
  for (const DotBinding& other : dots_)
    if (other.dot.name == b.dot.name)
      throw Error(who + ": a dot of that name is already bound (on '" + other.body + "')");
  dots_.push_back(b);
}

std::uint16_t SceneView::add_body(const std::string& body, std::uint16_t first_id,
                                  const vpRGBa& colour) {
  const std::vector<SolidBinding> solids = collision_solids(world_, body, first_id, colour);
  add(solids);
  return static_cast<std::uint16_t>(first_id + solids.size());
}

void SceneView::update(RgbdScene& scene) const {
  for (const SolidBinding& b : solids_) {
    SceneSolid s = b.solid;
    s.wMo = pose_of(world_, b.body) * b.solid.wMo;
    const auto at = std::find_if(scene.solids.begin(), scene.solids.end(),
                                 [&](const SceneSolid& x) { return x.id == s.id; });
    if (at == scene.solids.end())
      scene.solids.push_back(s);
    else
      *at = s;
  }
}

void SceneView::update(CameraScene& camera) const {
  for (const TagBinding& b : tags_) {
    TagMarker t = b.tag;
    t.pose = pose_of(world_, b.body) * b.tag.pose;
    const auto at = std::find_if(camera.tags.begin(), camera.tags.end(), [&](const TagMarker& x) {
      return x.family == t.family && x.id == t.id;
    });
    if (at == camera.tags.end())
      camera.tags.push_back(t);
    else
      *at = t;
  }
  for (const DotBinding& b : dots_) {
    const vpHomogeneousMatrix fMo = pose_of(world_, b.body);
    DotMarker d = b.dot;
    d.center = fMo * b.dot.center;
    d.normal = fMo.getRotationMatrix() * b.dot.normal;
    const auto at = std::find_if(camera.dots.begin(), camera.dots.end(),
                                 [&](const DotMarker& x) { return x.name == d.name; });
    if (at == camera.dots.end())
      camera.dots.push_back(d);
    else
      *at = d;
  }
}

void SceneView::update(RgbdScene& scene, CameraScene& camera) const {
  update(scene);
  update(camera);
}

}  // namespace vistask::robots
