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
  explicit RemoteVehicle(const DdsOptions& options);  // options.vehicle_id: the one to follow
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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::net
