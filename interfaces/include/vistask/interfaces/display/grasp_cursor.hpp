#pragma once
//! \file display/grasp_cursor.hpp
//! The grasp cursor of the display interface (thesis §5.2.2.3, Figs 5.3C-D and 5.7B): a ring
//! of spheres around the selected object, X(Θ) = c + r cosΘ â + r sinΘ b̂, in the plane
//! through the object's centre c perpendicular to the supporting plane's normal n, and the
//! four approaches the user chooses from (right, left, top, front), each a gripper pose
//! wMe aimed at c, shown green or red by a reachability test before the user commits.
//!
//! What the thesis gives, and what is fixed here:
//! - its in-plane vector a = {1, 1, (−n_x − n_y)/n_z} is undefined for n_z = 0 (a vertical
//!   plane: a shelf's front, a wall) and ill-conditioned near it, and b = â × n is a unit
//!   vector only for a unit n. Here n is normalised first; a is the thesis's where
//!   |n_z| >= 0.5 (the plane within 60 deg of horizontal, where its third component stays
//!   below 2 sqrt 2 in size), and a = n × z otherwise (a horizontal in-plane direction,
//!   |n × z| >= sqrt(3)/2 there). b̂ = â × n as in the thesis.
//! - the thesis leaves the radius rule, the sphere count, the top-grasp factor and how
//!   right, left and front are picked on the ring unstated; GraspCursorParams states each.
//!   Right, left and front are the user's: the directions of the image's x axis, its
//!   opposite, and towards the viewer, each projected on the plane, on the ring at the
//!   angle Θ where X(Θ) − c points that way (not snapped to a displayed sphere).
//! - how reachability is decided is left unstated (the thesis's system asked MoveIt!).
//!   Here it is a callable the caller builds from the arm's inverse kinematics with its
//!   joint limits (e.g. robots::solve_ik on robots::barrett_wam()); this module never
//!   links the arm.
//!
//! Frames: w is the arm's base frame, in which the target, the ring and the poses are
//! given; k is the scene sensor, whose image the user sees (its pose wMk comes from the
//! calibration by clicks); e is the arm's end-effector frame as its kinematic model
//! defines it (a hand's tool point when the model includes the hand). An approach pose has
//! z_e, the approach axis, pointing at c.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpTranslationVector.h>

#include <vistask/perception/tabletop.hpp>

namespace vistask::interfaces::display {

//! The object a cursor is built on, in w.
struct GraspTarget {
  //! The centre of the object's bounding box [m].
  vpTranslationVector centre_w;
  //! The supporting plane's normal, away from the plane (up for a table); need not be
  //! unit.
  vpTranslationVector normal_w{0.0, 0.0, 1.0};
  //! The largest extent of the object across the plane [m]: the diagonal of its bounding
  //! box's base, so that a circle of this diameter holds its footprint whatever its yaw.
  double width_m{0.0};
  //! The object's extent along the normal [m].
  double height_m{0.0};
};

//! The target of a tabletop object seen by the sensor k: its box centre, its box's z axis
//! (the plane's normal) and its extents, carried into w by the calibration wMk.
GraspTarget grasp_target(const perception::TabletopObject& object, const vpHomogeneousMatrix& wMk);

enum class Approach { Right, Left, Top, Front };
//! "right", "left", "top", "front".
const char* to_string(Approach approach);
//! The approaches in the order the 1D list steps through them (Fig. 5.3C gives right, left
//! and top; front came later, §5.3.3.1).
constexpr std::array<Approach, 4> kApproaches{Approach::Right, Approach::Left, Approach::Top,
                                              Approach::Front};

enum class Reach {
  Unchecked,    //!< no test has been run: neither green nor red, the commit is refused
  Reachable,    //!< green
  Unreachable,  //!< red: the commit is refused
};
//! "unchecked", "reachable", "unreachable".
const char* to_string(Reach reach);
//! The indicator's colour: green (0, 200, 0), red (220, 0, 0), or grey (128, 128, 128)
//! while unchecked.
vpRGBa reach_colour(Reach reach);

//! The values the thesis leaves unstated.
struct GraspCursorParams {
  //! How far the gripper frame e stands outside the object [m]: the side approaches are
  //! on a ring of radius r = width / 2 + standoff, the top one standoff above the box's
  //! top. 0.12 m is the length of a Jaco's or a BarrettHand's open fingers from the palm,
  //! so a hand whose e is its palm holds the object between its fingertips without
  //! touching it: the pre-grasp from which the user finishes the grasp (Fig. 5.3E-F).
  double standoff_m{0.12};
  //! The top approach is at c + n (top_height_factor height + standoff): 0.5 puts it
  //! standoff above the bounding box's top face (c is the box's centre).
  double top_height_factor{0.5};
  //! Spheres drawn on the ring, evenly spaced from Θ = 0: 12, one every 30 deg.
  unsigned ring_spheres{12};

  //! Throws vistask::Error naming the bad value.
  void validate() const;
};

//! One approach: where the gripper goes, and whether the arm can get there.
struct ApproachPose {
  Approach approach{Approach::Right};
  //! The pre-grasp pose of e in w: origin on the ring (or above the object for Top), z_e
  //! towards c. For the side approaches x_e is n (the fingers close across the plane,
  //! around the object's sides); for Top z_e = −n and x_e is the front direction (the
  //! fingers close along the user's left-right).
  vpHomogeneousMatrix wMe;
  //! The ring angle Θ of the origin [rad] for Right, Left and Front; NaN for Top.
  double theta{0.0};
  Reach reach{Reach::Unchecked};
};

//! The ring and its four approaches.
struct GraspCursor {
  //! c, the unit normal n, the ring's unit in-plane axes â and b̂ = â × n, in w.
  vpTranslationVector centre_w;
  vpTranslationVector normal_w;
  vpTranslationVector a_w;
  vpTranslationVector b_w;
  //! r [m].
  double radius_m{0.0};
  //! How many spheres are drawn on the ring (GraspCursorParams::ring_spheres).
  unsigned ring_spheres{12};
  //! In the order of kApproaches.
  std::array<ApproachPose, 4> approaches;

  //! X(Θ) = c + r cosΘ â + r sinΘ b̂ [m, in w].
  vpTranslationVector ring_point(double theta) const;
  //! `count` points X(2π i / count), i = 0 .. count − 1 (none for 0).
  std::vector<vpTranslationVector> ring(unsigned count) const;
  const ApproachPose& at(Approach approach) const;
  ApproachPose& at(Approach approach);
};

enum class GraspCursorStatus {
  Ok,
  BadTarget,  //!< the centre is not finite, or the width or height not finite and >= 0
  BadNormal,  //!< the normal is not finite or (nearly) zero
  BadView,    //!< wMk is not finite
};
//! "ok", "bad target", "bad normal", "bad view".
const char* to_string(GraspCursorStatus status);

struct GraspCursorResult {
  GraspCursorStatus status{GraspCursorStatus::BadTarget};
  //! Valid when status is Ok; every approach Unchecked.
  GraspCursor cursor;

  bool ok() const { return status == GraspCursorStatus::Ok; }
};

//! The ring's in-plane axis â for a unit normal n (see the file comment).
vpTranslationVector ring_axis(const vpTranslationVector& n_unit);

//! The cursor on `target`, with right, left and front as the user sees them in the image
//! of the sensor at wMk: right is x_k projected on the plane (â when x_k is along n),
//! front is right × n (towards a sensor above the plane). A per-selection call: bad values
//! give a status, never an exception (the params alone throw, on validate()).
GraspCursorResult make_grasp_cursor(const GraspTarget& target, const vpHomogeneousMatrix& wMk,
                                    const GraspCursorParams& params = {});

//! Whether the arm can take e to wMe (in its base frame w) within its joint limits.
using ReachabilityCheck = std::function<bool(const vpHomogeneousMatrix& wMe)>;

//! Runs the check on each approach and marks it Reachable or Unreachable (all Unreachable
//! when `reachable` is empty: no answer is no green). The check must not throw.
void check_reachability(GraspCursor& cursor, const ReachabilityCheck& reachable);

//! The cursor as the user sees it in the sensor's image, for the view model to draw and
//! for hovering (Fig. 5.7: "by placing the mouse cursor over one of the blue dots of the
//! grasping cursor, the system displays a green or red dot").
struct CursorPixels {
  //! The ring's spheres (GraspCursor::ring_spheres of them, from Θ = 0), nullopt
  //! for one behind the sensor.
  std::vector<std::optional<vpImagePoint>> ring;
  //! The approaches' origins, in the order of kApproaches, nullopt behind the sensor.
  std::array<std::optional<vpImagePoint>, 4> approaches;
};

//! Projects the cursor through the sensor's pinhole intrinsics `cam` (no distortion) at
//! pose wMk.
CursorPixels project_cursor(const GraspCursor& cursor, const vpCameraParameters& cam,
                            const vpHomogeneousMatrix& wMk);

//! The approach whose dot is under the pointer: the nearest within radius_px of `pointer`
//! [px], else nullopt. 12 px: twice a drawn dot's 6 px radius, a touch pad's slop.
std::optional<Approach> approach_under(const CursorPixels& pixels, const vpImagePoint& pointer,
                                       double radius_px = 12.0);

enum class CommitStatus {
  Ok,           //!< the approach is reachable: wMe is the pose to go to
  Unreachable,  //!< refused: the indicator is red
  Unchecked,    //!< refused: the arm was never asked
};
//! "ok", "unreachable", "unchecked".
const char* to_string(CommitStatus status);

struct GraspCommit {
  CommitStatus status{CommitStatus::Unchecked};
  //! The approach's pose when status is Ok, identity otherwise.
  vpHomogeneousMatrix wMe;

  bool ok() const { return status == CommitStatus::Ok; }
};

//! The user commits to an approach: only a reachable (green) one is accepted, so the arm
//! never starts towards a pose it cannot reach.
GraspCommit commit(const GraspCursor& cursor, Approach approach);

}  // namespace vistask::interfaces::display
