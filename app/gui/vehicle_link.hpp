// The GUI's one seam to a vehicle: where samples come from and where commands go. Three
// implementations plug in behind it:
//   RunnerLink   (local_link.hpp)  an in-process Runner on its own real-time thread
//   SteppedLink  (local_link.hpp)  a Simulation advanced by a fixed sim time per frame, on the
//                                  GUI thread (headless screenshots: same arguments, same bytes)
//   RemoteLink   (remote_link.hpp) a sim in another process over DDS (--connect)
// All calls are made from the GUI thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/command.hpp"
#include "core/runner.hpp"

namespace sightline::gui {

// What the status line shows about the source.
struct LinkStatus {
  std::string source;          // "local", "stepped", "remote sim0@domain 0"
  bool paused = false;
  double speed = 1.0;
  bool realtime = true;        // false: sim time advances per frame, not with the wall clock
  bool has_timing = false;     // real_time_factor and lateness_p99 are known (in-process Runner)
  double real_time_factor = 0;
  double lateness_p99 = 0;     // s
  std::uint64_t lost = 0;      // samples the GUI's cursor missed
  bool connected = true;
  RegularityLimits limits;
};

class VehicleLink {
 public:
  virtual ~VehicleLink() = default;

  // Once per frame, before reading: lets a stepped link advance its simulation.
  virtual void advance_frame() {}
  // Appends every sample received since the last call to `fresh` (oldest first) and returns
  // the newest sample seen so far, if any.
  virtual std::optional<Sample> poll(std::vector<Sample>& fresh) = 0;
  virtual LinkStatus status() const = 0;

  // Sends one command; returns its id. The acknowledgement (accepted, or why not) is handed
  // out by take_acks(), immediately for local links, when it arrives for a remote one.
  virtual std::uint64_t submit(const CommandBody& body) = 0;
  virtual std::vector<CommandAck> take_acks() = 0;
};

}  // namespace sightline::gui
