#pragma once
//! \file display/event_script.hpp
//! The scripted front end of the display interface, for studies and CI: an event file
//! read into input events, and fed to the interface as the loop's clock reaches them.
//!
//! The file has one event per line, its time first [s, on the loop's clock, never
//! decreasing], then the event's word and its arguments; '#' starts a comment, blank lines
//! are skipped:
//!
//!   # time  event     arguments
//!   0.5     click     scene 320 240      # view, u, v [px]
//!   1.0     hover     scene 300 200
//!   1.5     joystick  0.8                # magnitude in [0, 1]
//!   2.0     cycle
//!   2.5     confirm
//!   3.0     cancel
//!
//! A malformed line is a configuration error: vistask::Error whose message begins with
//! "<file>:<line>: " and names what is wrong.

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include <vistask/interfaces/display/input_event.hpp>

namespace vistask::interfaces::display {

class DisplayInterface;

//! Reads events from `in`; `name` is the file's name for the messages. Throws
//! vistask::Error on a malformed line.
std::vector<InputEvent> parse_events(std::istream& in, const std::string& name);
//! Reads an event file. Throws vistask::Error when it cannot be opened or has a malformed
//! line.
std::vector<InputEvent> read_event_file(const std::string& path);
//! The line of the file format for an event (parse_events reads it back).
std::string format_event(const InputEvent& event);

class EventScript {
 public:
  explicit EventScript(std::vector<InputEvent> events) : events_(std::move(events)) {}
  //! Posts to `ui` the events due by `now` [s] (time <= now), in order; returns how many.
  std::size_t post_due(DisplayInterface& ui, double now);
  bool finished() const { return next_ >= events_.size(); }
  //! The time of the last event (0 for none).
  double end_time() const { return events_.empty() ? 0.0 : events_.back().time; }
  const std::vector<InputEvent>& events() const { return events_; }

 private:
  std::vector<InputEvent> events_;
  std::size_t next_{0};
};

}  // namespace vistask::interfaces::display
