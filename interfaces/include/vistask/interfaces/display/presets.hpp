#pragma once
//! \file display/presets.hpp
//! Preset poses with image icons (thesis §5.4.1, Fig. 5.15): "When a robot pose is stored,
//! the camera also stores an image of that position in the current environment. To recall
//! a pose, the user enters recall mode and scrolls through the image icons until the
//! desired one is found. The icons are shown as a small inset in the main video screen."
//! A preset keeps the arm's joints and end-effector pose with a thumbnail of the scene
//! image at save time; PresetRecall is the recall mode (next, previous, select, cancel),
//! and its inset is a value the view model draws. Presets are saved to and loaded from a
//! directory, one text file and one PNG per preset.
//!
//! The thesis leaves the stored image, the inset's size and place and the list's limit
//! unstated; PresetParams states each. Recall starts at the preset saved last: pilot user
//! 2's "last position" button ("remember where it was picked up from to return it to
//! exactly where it was"). Recalling only selects: moving the arm there is the caller's,
//! on the user's confirmation.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>

namespace vistask::interfaces::display {

struct PresetParams {
  //! Thumbnail width [px]; its height keeps the scene image's aspect, round(width h / w)
  //! (120 for a 640 x 480 image). 160 px is a quarter of a Kinect's 640 px image: the inset
  //! hides a sixteenth of the scene and its objects stay recognisable.
  unsigned thumbnail_width{160};
  //! At most this many presets: 12. The thesis shows 3 (near the face, where the cup was
  //! picked, above the teddy bear); beyond a dozen, scrolling one icon at a time with a
  //! single trigger is slower than the motion it saves.
  std::size_t max_presets{12};
  //! The inset's corner: bottom-left of the scene image, this far from both edges [px]
  //! (the mode label holds the top right, §5.2.2.1).
  unsigned inset_margin_px{10};
  //! Longest preset name [characters].
  std::size_t max_name_length{64};

  //! Throws vistask::Error naming the bad value (a thumbnail narrower than 8 px or wider
  //! than 1024 px, no presets allowed).
  void validate() const;
};

//! One stored pose.
struct Preset {
  //! What the user calls it ("near the face"): one line of printable characters.
  std::string name;
  //! The arm's joint positions at save time [rad].
  vpColVector q;
  //! The end-effector pose in the arm's base frame at save time.
  vpHomogeneousMatrix wMe;
  //! The scene image at save time, downscaled to PresetParams::thumbnail_width.
  vpImage<vpRGBa> thumbnail;
};

//! The scene image downscaled to `width` px wide, its height keeping the aspect (at least
//! 1 px), each thumbnail pixel the mean of the scene pixels it covers (area averaging, so
//! thin features fade rather than alias). Throws vistask::Error on an empty image or a
//! width of 0 or above the image's.
vpImage<vpRGBa> make_thumbnail(const vpImage<vpRGBa>& scene, unsigned width);

enum class PresetSaveStatus {
  Saved,
  Full,      //!< max_presets are stored already: remove one first
  BadName,   //!< empty, too long, or not one line of printable characters
  BadPose,   //!< q empty or not finite, or wMe not a finite rigid transform
  BadImage,  //!< the scene image is narrower than the thumbnail
};
//! "saved", "full", "bad name", "bad pose", "bad image".
const char* to_string(PresetSaveStatus status);

//! The presets, in the order they were saved.
class PresetStore {
 public:
  //! Throws vistask::Error on invalid params.
  explicit PresetStore(PresetParams params = {});

  //! Stores the pose (joints q, end-effector pose wMe) with a thumbnail of `scene`, the
  //! scene image the user sees now. A per-use call: bad input gets a status.
  PresetSaveStatus save(const std::string& name, const vpColVector& q,
                        const vpHomogeneousMatrix& wMe, const vpImage<vpRGBa>& scene);
  //! Removes preset i; false when there is none.
  bool remove(std::size_t i);

  const std::vector<Preset>& presets() const { return presets_; }
  std::size_t size() const { return presets_.size(); }
  bool empty() const { return presets_.empty(); }
  const PresetParams& params() const { return params_; }

  //! Writes the presets to `directory` (created if missing): preset_00.txt and
  //! preset_00.png, preset_01..., replacing the preset files already there. A preset
  //! file holds, one per line: "vistask-preset 1", "name <name>", "q <n> <n values>",
  //! "wMe <the 12 values of its first three rows>", "thumbnail <file name>". Numbers are
  //! written with 17 significant digits, so a load gives them back exactly. Throws
  //! vistask::Error naming the file that cannot be written.
  void save_to(const std::string& directory) const;
  //! The presets of `directory`, preset_00.txt onwards, in order, with `params`. Throws
  //! vistask::Error naming the file and its line when a file is malformed: not a preset
  //! file, a line missing or out of order, a number that is not finite, a count that does
  //! not match, a rotation that is not one, a name the store refuses, more than
  //! max_presets, a thumbnail that is missing, not a PNG, not thumbnail_width wide or
  //! unreadable. Files are read only up to 64 KiB (text) and 16 MiB (PNG).
  static PresetStore load_from(const std::string& directory, PresetParams params = {});

 private:
  PresetParams params_;
  std::vector<Preset> presets_;
};

//! What the view model draws while recalling: the current preset's thumbnail at a place
//! in the scene image, with its label.
struct PresetInset {
  vpImage<vpRGBa> thumbnail;
  //! Where the thumbnail's top-left pixel goes in the scene image [px].
  vpImagePoint top_left;
  //! Which preset, of how many.
  std::size_t index{0};
  std::size_t count{0};
  //! "2/3 near the face".
  std::string label;
};

enum class RecallStatus {
  Ok,
  NoPresets,  //!< nothing to recall: the mode is not entered
  NotActive,  //!< the recall mode is not on
};
//! "ok", "no presets", "not active".
const char* to_string(RecallStatus status);

//! The recall mode: scrolls through the presets' icons and selects one. It holds only its
//! place; the store is passed to each call (a preset removed meanwhile is handled: the
//! place is clamped, and an emptied store leaves the mode).
class PresetRecall {
 public:
  //! Enters the mode at the preset saved last.
  RecallStatus enter(const PresetStore& store);
  //! The next (previous) preset, wrapping around.
  RecallStatus next(const PresetStore& store);
  RecallStatus previous(const PresetStore& store);
  //! Leaves the mode with the current preset chosen (nullopt when not active).
  std::optional<std::size_t> select(const PresetStore& store);
  //! Leaves the mode with nothing chosen.
  void cancel() { active_ = false; }

  bool active() const { return active_; }
  std::size_t index() const { return index_; }

  //! The inset to draw over a scene image of image_width x image_height px: the current
  //! thumbnail at the bottom-left corner, inset_margin_px from the edges (clamped into the
  //! image). nullopt when not active.
  std::optional<PresetInset> inset(const PresetStore& store, unsigned image_width,
                                   unsigned image_height) const;

 private:
  //! False when the store emptied under the mode.
  bool sync(const PresetStore& store);

  bool active_{false};
  std::size_t index_{0};
};

}  // namespace vistask::interfaces::display
