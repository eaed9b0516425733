#pragma once
//! \file display/display_window.hpp
//! The display interface's window for people: a ViSP vpDisplayX window showing the scene
//! view with its overlays (render_view), optionally a second view beside it (the eye-in-hand
//! "hand" view), and a line of bindings along the bottom. It turns the mouse and the keys
//! into InputEvents stamped with the loop's time; the window holds no clock.
//!
//! Bindings (bindings() lists them; the bottom line and the help panel show them):
//!  - left click: Click at the pixel in the view under the pointer;
//!  - pointer motion: Hover at the pixel (the last position of a poll, when it moved);
//!  - space or Enter: Confirm;
//!  - Escape or right click: Cancel (take-over: the arm stops);
//!  - m or Tab: ModeCycle;
//!  - j: a joystick push: Joystick with magnitude 1 at each poll for push_duration_s (long
//!    enough for the trigger's hold time), then one Joystick with magnitude 0;
//!  - h: the help panel on or off (the window is redrawn at once).
//!
//! Layout of the window [px]: the scene view at (0, 0), the second view at (scene width, 0),
//! the bindings bar below the taller of them (bar_height_px high, the report module's panel
//! colour), the help panel (help_box()) centred on the scene view. A click or hover outside
//! the views (on the bar) is no event.
//!
//! Opening needs an X display: without one the constructor throws vistask::Error naming
//! the display ($DISPLAY). show() and poll() are per-cycle calls and never throw.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visp3/core/vpImage.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/core/vpRect.h>

#include <vistask/interfaces/display/input_event.hpp>
#include <vistask/interfaces/display/view_image.hpp>
#include <vistask/interfaces/display/view_model.hpp>

namespace vistask::interfaces::display {

class DisplayInterface;

//! A second view shown beside the scene view.
struct SecondView {
  std::string name{"hand"};
  unsigned width{0};
  unsigned height{0};
};

struct WindowParams {
  std::string title{"vistask display"};
  //! The window's position on the screen [px]; -1 lets ViSP choose.
  int x{-1};
  int y{-1};
  //! The scene view's size [px].
  unsigned width{640};
  unsigned height{480};
  std::optional<SecondView> second;
  //! How long a press of j holds the joystick at magnitude 1, on the loop's clock [s].
  double push_duration_s{0.5};
  //! The bindings bar's height [px].
  unsigned bar_height_px{22};
  RenderParams render;

  //! Throws vistask::Error naming the bad value (a view of zero size, a push duration not
  //! positive, a second view with the scene's name or no name).
  void validate() const;
};

//! One binding: the input and what it does.
struct Binding {
  std::string input;
  std::string action;
};
//! The window's bindings, in the order they are shown.
const std::vector<Binding>& bindings();

enum class WindowStatus {
  Ok,
  WrongSize,    //!< an image's size is not its view's: nothing shown
  DisplayError  //!< ViSP's display failed (the message in DisplayWindow::last_error())
};
const char* to_string(WindowStatus status);

class DisplayWindow {
 public:
  //! Opens the window. Throws vistask::Error on invalid params, or naming the X display
  //! when it cannot be opened.
  explicit DisplayWindow(WindowParams params = {});
  ~DisplayWindow();
  DisplayWindow(const DisplayWindow&) = delete;
  DisplayWindow& operator=(const DisplayWindow&) = delete;

  //! Shows the view model on the scene image (and the second view's image, when the window
  //! has one; its overlays are those of the second view's name).
  WindowStatus show(const ViewModel& vm, const vpImage<vpRGBa>& scene,
                    const vpImage<vpRGBa>* second = nullptr);

  //! The inputs since the last poll, as events at `time` (the loop's clock) [s].
  std::vector<InputEvent> poll(double time);
  //! The same, each posted to the interface; returns them.
  std::vector<InputEvent> poll(double time, DisplayInterface& ui);

  //! The image last sent to the window (views, bar, help panel).
  const vpImage<vpRGBa>& frame() const { return frame_; }
  //! The window's content read back from the X server (vpDisplayX::getImage copies the
  //! window into its pixmap and reads that); none when the read fails (last_error() says).
  std::optional<vpImage<vpRGBa>> screenshot();

  bool help_shown() const { return help_; }
  //! Where the help panel is drawn in the window's image.
  vpRect help_box() const;
  //! The window's size [px] (width, height).
  unsigned width() const { return frame_.getWidth(); }
  unsigned height() const { return frame_.getHeight(); }
  const WindowParams& params() const { return params_; }
  const std::string& last_error() const { return last_error_; }

 private:
  struct Impl;
  void compose();
  void redraw();
  //! The view and the pixel in it under the window's pixel, if it is on a view.
  std::optional<InputEvent> at_pixel(InputKind kind, double time, const vpImagePoint& p) const;

  WindowParams params_;
  std::unique_ptr<Impl> impl_;
  vpImage<vpRGBa> frame_;
  vpImage<vpRGBa> scene_view_;
  vpImage<vpRGBa> second_view_;
  bool help_{false};
  std::optional<vpImagePoint> last_pointer_;
  std::optional<double> push_until_;
  std::string last_error_;
};

}  // namespace vistask::interfaces::display
