// The GUI's one seam to a vehicle: where samples come from and where commands go. Three
// implementations plug in behind it:
//   RunnerLink   (local_link.hpp)  an in-process Runner on its own real-time thread
//   SteppedLink  (local_link.hpp)  a Session advanced by a fixed sim time per frame, on the
//                                  GUI thread (headless screenshots: same arguments, same bytes)
//   RemoteLink   (remote_link.hpp) a sim in another process over DDS (--connect)
// Samples carry the session's status (paused, speed, settings, last command), so every link
// shows the sim's own truth. All calls are made from the GUI thread.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/run/command.hpp"
#include "core/run/sample.hpp"

namespace sightline::gui {

// What the status line shows about the source itself (the sim's status is in each Sample).
struct LinkStatus {
  std::string source;          // "local", "stepped", "remote sim0 @ domain 0"
  bool stepped = false;        // sim time advances per frame, not with the wall clock
  std::uint64_t lost = 0;      // samples the GUI's cursor missed
  bool connected = true;       // remote: a sim's state writer is matched
  std::uint64_t undecodable = 0;  // remote: states this build could not decode
  std::string problem;            // remote: why the last one could not be decoded
  std::string secured_as;         // remote over DDS Security: the certificate's subject ("" unsecured)
  // remote: the followed sim went silent while running (killed, or its host gone) for
  // `silent_for` seconds, or its writer left (it exited; or, paused, its lease ended).
  bool sim_lost = false;
  double silent_for = 0;
  std::string lost_reason;  // "no sample for 1.5 s", "its sim left the domain"
};

// Another vehicle on the same DDS domain (--connect): drawn in the 3D view, pickable.
struct FleetEntry {
  std::string vehicle_id;
  Sample latest;
  std::vector<TrailPoint> recent;  // its samples since the last fleet() call, oldest first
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

  // Sends one command; returns its id. The acknowledgement (applied, or why not) is handed out
  // by take_acks() once the sim has applied or refused it.
  virtual std::uint64_t submit(const CommandBody& body) = 0;
  virtual std::vector<CommandAck> take_acks() = 0;

  // Remote only. Every vehicle heard on the domain, the followed one included, sorted by id;
  // each with the samples heard since the last call (once per frame: they are handed out once).
  virtual std::vector<FleetEntry> fleet() { return {}; }
  virtual std::string followed() const { return {}; }
  // Follow (plot and command) another vehicle from now on: poll() then returns its samples only.
  virtual void follow(const std::string& /*vehicle_id*/) {}
};

}  // namespace sightline::gui
