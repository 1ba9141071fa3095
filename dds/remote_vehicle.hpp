// RemoteVehicle: the client side of DDS, for sightline-echo, sightline-cmd and the GUI's
// --connect mode. Received sightline/state samples arrive in a SampleRing (the listener
// thread is its single writer); commands go out on sightline/command and their acks come
// back on sightline/command_ack. Over the wire, ResetScenario carries scenario.name only;
// the receiving sim resolves it with load_scenario().
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>

#include "core/command.hpp"
#include "core/sample_ring.hpp"
#include "dds/dds_options.hpp"

namespace sightline::net {

class RemoteVehicle {
 public:
  // options.vehicle_id: the one to follow (empty: every vehicle's samples go into the ring).
  // Throws std::runtime_error if the participant cannot be created.
  explicit RemoteVehicle(const DdsOptions& options);
  ~RemoteVehicle();
  RemoteVehicle(const RemoteVehicle&) = delete;
  RemoteVehicle& operator=(const RemoteVehicle&) = delete;

  const SampleRing& samples() const;
  bool state_writer_matched() const;

  // Asynchronous: returns the command id; the ack shows up in poll_ack().
  std::uint64_t send(const CommandBody& body);
  std::optional<CommandAck> poll_ack();
  // Blocking convenience for the CLI: nullopt if no ack arrived within `timeout`.
  std::optional<CommandAck> send_and_wait(const CommandBody& body, std::chrono::milliseconds timeout);

  // Additions (issue 3).
  // send_and_wait(), in detail: waits (within `timeout`) until a sim's command reader and ack
  // writer are matched, sends, and resends the same command id every 250 ms until the target
  // sim answers (a sim applies an id once and answers repeats again). A refusal from a sim
  // that is not the target ("unknown vehicle") is returned once every matched sim refused,
  // or at the deadline if nothing better came.
  bool command_channel_ready() const;  // a command reader and an ack writer are matched
  bool wait_command_channel(std::chrono::milliseconds timeout);
  // The newest received sample of the followed vehicle (what sightline-cmd fills gains from).
  std::optional<Sample> latest() const;
  bool wait_for_state(std::chrono::milliseconds timeout) const;
  std::uint64_t received() const;  // samples of the followed vehicle received so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::net
