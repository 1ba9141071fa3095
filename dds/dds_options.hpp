// Settings shared by every Sightline DDS participant.
#pragma once

#include <string>

namespace sightline::net {

struct DdsOptions {
  int domain = 0;
  std::string vehicle_id = "sim0";    // key of sightline/state; commands must name it
  bool allow_remote_commands = false; // sim side: without it every command is refused
  std::string qos_file;               // empty: the profile file shipped with Sightline
  unsigned publish_every = 1;         // sim side: publish every N-th step's sample
};

}  // namespace sightline::net
