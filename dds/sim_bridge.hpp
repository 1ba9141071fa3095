// SimBridge: the sim side of DDS. A publisher thread drains a SampleRing (its own cursor,
// so the sim never waits) onto sightline/state; a listener validates every Command on
// sightline/command, forwards accepted ones to the Runner, and answers each with a
// CommandAck. Without a Runner (batch runs) or without allow_remote_commands, every
// command is refused with the reason.
#pragma once

#include <cstdint>
#include <memory>

#include "core/runner.hpp"
#include "dds/dds_options.hpp"

namespace sightline::net {

struct BridgeStats {
  std::uint64_t published = 0;
  std::uint64_t lost = 0;  // samples the publisher fell too far behind to send
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_refused = 0;
};

class SimBridge {
 public:
  // `samples` and `runner` must outlive the bridge; runner may be null.
  SimBridge(const SampleRing& samples, Runner* runner, const DdsOptions& options);
  ~SimBridge();  // stops threads, deletes entities, then the participant
  SimBridge(const SimBridge&) = delete;
  SimBridge& operator=(const SimBridge&) = delete;

  // Publish everything already in the ring, then stop the publisher thread.
  void finish();
  BridgeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::net
