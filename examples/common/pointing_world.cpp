#include "pointing_world.hpp"

#include "pointing_servo.hpp"

#include <cmath>

#include <vistask/core/random.hpp>

namespace vistask::examples {

namespace {

// A pose moved by a translation of length e_m and a rotation of angle e_rad about random
// axes drawn from rng.
vpHomogeneousMatrix perturbed(const vpHomogeneousMatrix& M, double e_m, double e_rad, Rng& rng) {
  auto axis = [&rng] {
    vpTranslationVector a(rng.normal(), rng.normal(), rng.normal());
    return a / a.frobeniusNorm();
  };
  const vpTranslationVector t = axis() * e_m;
  const vpTranslationVector r = axis() * e_rad;
  const vpHomogeneousMatrix delta(t, vpThetaUVector(r[0], r[1], r[2]));
  return delta * M;
}

}  // namespace

PointingWorld::PointingWorld(const PointingWorldParams& p)
    : scene(robots::make_pointing_scene(p.scene)),
      solids(scene.scene),
      servo(pointing_servo_params(*scene.arm)),
      arm(scene.arm, vpHomogeneousMatrix(), servo.dt),
      noise({p.pixel_noise_px, static_cast<unsigned>(p.seed)}),
      loop(
          arm,
          [this](tasks::Views& v) {
            v = scene.rig.project(arm.wMe(), scene.hand_markers, &noise);
            if (hand)
              hand->follow(solids);
            else
              gripper.follow(solids, arm.wMe());
            return true;
          },
          servo),
      person(scene.wMh, p.person),
      tracker(p.tracker),
      sensor([&p] {
        robots::RgbdSensorParams s;
        s.seed = p.seed;
        return s;
      }()) {
  arm.setPosition(vpRobot::JOINT_STATE, scene.q_home);
  // One error for the whole vision system (the sensor and the rig, calibrated to each
  // other): its pose in the robot's frame.
  Rng rng(derive_seed(p.seed, 17));
  const vpHomogeneousMatrix delta =
      perturbed(vpHomogeneousMatrix(), p.calibration_error_m, p.calibration_error_rad, rng);
  wMk_estimated = delta * scene.wMk;
  for (const robots::Camera& c : scene.rig.cameras())
    rig_estimated.push_back({c.intrinsics, delta * c.pose});
}

Skeleton PointingWorld::skeleton() {
  return tracker.observe(person, loop.time(), scene.wMk);
}

robots::RgbdScene PointingWorld::scene_now() const {
  robots::RgbdScene world = solids;
  person.draw(world, loop.time(), 200);
  return world;
}

perception::OrganisedCloud PointingWorld::cloud() {
  const robots::RgbdFrame f = sensor.render(scene_now(), scene.wMk);
  return perception::cloud_from_depth(f.depth, f.colour, f.intrinsics);
}

robots::RgbdFrame PointingWorld::frame() const {
  robots::RgbdSensor copy = sensor;
  return copy.render(scene_now(), scene.wMk);
}

interfaces::pointing::RobotActions PointingWorld::actions() const {
  interfaces::pointing::ActionParams ap;
  ap.q_home = scene.q_home;
  ap.q_min = scene.arm->q_min();
  ap.q_max = scene.arm->q_max();
  ap.gesture_point_w = scene.gesture_point_w;
  return interfaces::pointing::RobotActions(interfaces::pointing::HandFeatures{}, rig_estimated,
                                            ap);
}

bool PointingWorld::close_gripper() {
  // Whatever the hand closes on: an object, or a container (the pizza's tray).
  std::vector<std::uint16_t> graspable = scene.object_ids;
  graspable.insert(graspable.end(), scene.container_ids.begin(), scene.container_ids.end());
  if (hand) {
    last_held = hand->close(graspable);
    return last_held.has_value();
  }
  const bool held = gripper.close(scene, solids, arm.wMe(), graspable);
  last_held = held ? std::optional<std::uint16_t>(gripper.held()) : std::nullopt;
  return held;
}

void PointingWorld::open_gripper() {
  last_landed = hand ? hand->open() : gripper.open(solids, scene, scene.container_ids);
}

std::uint16_t PointingWorld::held() const {
  return hand ? hand->held() : gripper.held();
}

PersonAgent::PersonAgent(PointingWorld& world, std::vector<Wish> wishes,
                         robots::DecisionParams decisions, int max_pointings)
    : world_(world),
      wishes_(std::move(wishes)),
      decisions_(decisions),
      max_pointings_(max_pointings) {}

void PersonAgent::point(const vpTranslationVector& target_w, double t) {
  target_w_ = target_w;
  world_.person.point_at(target_w, true, t);
  phase_ = Phase::Raised;
  phase_t_ = t;
  if (!results_.empty()) ++results_.back().pointings;
}

void PersonAgent::act(const interfaces::pointing::PickAndPlaceDialogue& dialogue) {
  const double t = world_.loop.time();
  const double move = world_.person.params().transition_s;
  const auto& history = dialogue.history();
  // What the robot showed since the last call: a new question (each entry into "ask",
  // after a loss too, asks again), the object released.
  double released_at = -1.0;
  for (; seen_history_ < history.size(); ++seen_history_) {
    const auto& h = history[seen_history_];
    if (h.to == "ask") last_ask_ = seen_history_ + 1;
    if (h.trigger == "released") released_at = h.time;
  }
  // Finished once the dialogue has ended; a Finish it did not see is made again.
  if (dialogue.finished()) finished_ = true;
  if (released_at >= 0.0 && !results_.empty())
    results_.back().time = released_at - results_.back().time;
  switch (phase_) {
    case Phase::Calibrating:
      if (t >= 1.5) phase_ = Phase::Idle;
      return;
    case Phase::Idle: {
      if (done() || dialogue.state() != "initial") return;
      if (next_ >= wishes_.size()) {
        // Both hands above the head, held, then down.
        world_.person.finish(t);
        phase_ = Phase::Finishing;
        phase_t_ = t;
        return;
      }
      if (!wish_started_) {
        results_.push_back({wishes_[next_], false, 0, 0, 0, 0, 0, t, false});
        wish_started_ = true;
      }
      if (results_.back().pointings >= max_pointings_) {
        ++next_;
        wish_started_ = false;
        return;
      }
      point(world_.scene.top_w(wishes_[next_].object), t);
      return;
    }
    case Phase::Raised:
      // Held for a second with the other hand up, then that hand lowered: SEPO's hit.
      if (t - phase_t_ >= move + 1.0) {
        world_.person.point_at(target_w_, false, t);
        phase_ = Phase::Lowered;
        phase_t_ = t;
      }
      return;
    case Phase::Lowered:
      if (t - phase_t_ >= move + 0.3) {
        world_.person.stand_by(t);
        phase_ = Phase::Waiting;
        phase_t_ = t;
      }
      return;
    case Phase::Finishing:
      if (t - phase_t_ >= move + 1.5) {
        world_.person.stand_by(t);
        phase_ = Phase::Idle;
      }
      return;
    case Phase::Answering:
      // An answer is held for a second once the arm is there, as the pointing is: the
      // recognizer needs its hold time (0.3 s) after the filtered hand crosses the
      // threshold, which it does late in the arm's move; half a second was at the edge.
      if (t - phase_t_ >= move + 1.0) {
        world_.person.stand_by(t);
        phase_ = Phase::Waiting;
        phase_t_ = t;
      }
      return;
    case Phase::Waiting:
      break;
  }
  WishResult& r = results_.back();
  if (dialogue.placed() > placed_seen_) {
    placed_seen_ = dialogue.placed();
    r.picked = world_.last_held.value_or(0);
    r.landed = world_.last_landed.value_or(0);
    r.success = r.picked == r.wish.object && r.landed == r.wish.container;
    r.finished = true;
    ++next_;
    wish_started_ = false;
    phase_ = Phase::Idle;
    return;
  }
  // The person reacts to the state the robot is in once their own gesture is done, so
  // that nothing the robot shows while they gesture is missed.
  const std::string state = dialogue.state();
  if (state == "ask" && last_ask_ != answered_ask_) {
    answered_ask_ = last_ask_;
    // Which object does the robot's finger point at?
    const vpHomogeneousMatrix wMe = world_.arm.wMe();
    const vpTranslationVector tip = world_.scene.hand_point_w("finger_tip", wMe);
    const vpTranslationVector base = world_.scene.hand_point_w("finger_base", wMe);
    std::vector<vpTranslationVector> centres;
    for (std::uint16_t id : world_.scene.object_ids)
      centres.push_back(world_.solids.find(id)->wMo.getTranslationVector());
    const vpTranslationVector intended =
        world_.solids.find(r.wish.object)->wMo.getTranslationVector();
    const robots::PersonAnswer a = decisions_.answer(intended, tip, tip - base, centres);
    r.misreads += a.misread;
    ++r.offers;
    if (a.yes)
      world_.person.yes(t);
    else
      world_.person.no(t);
    phase_ = Phase::Answering;
    phase_t_ = t;
    return;
  }
  // The robot reaching for an object or lifting it: once its hand is over one, the person
  // sees which (no misreading: the hand is right above it) and stops it at the wrong one.
  if (state != "pre_grasp" && state != "grasp" && state != "lift") {
    reach_checked_ = false;
  } else if (!reach_checked_) {
    const vpTranslationVector g = world_.arm.wMe() * world_.scene.grasp_point_e;
    for (std::uint16_t id : world_.scene.object_ids) {
      const vpTranslationVector c = world_.solids.find(id)->wMo.getTranslationVector();
      if (std::hypot(g[0] - c[0], g[1] - c[1]) > kOverObject) continue;
      reach_checked_ = true;
      if (id == r.wish.object) break;
      world_.person.no(t);
      phase_ = Phase::Answering;
      phase_t_ = t;
      return;
    }
  }
  // Waiting for a drop location: point at the container (again, after a miss or a loss).
  if (state == "wait_drop") {
    point(world_.scene.top_w(r.wish.container), t);
    return;
  }
  if (state == "initial") phase_ = Phase::Idle;  // a miss, or nothing taken: point again
}

}  // namespace vistask::examples
