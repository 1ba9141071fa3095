// libFuzzer target: raw bytes as they would arrive on sightline/command, through everything a
// sim does with them before a step: CDR deserialisation (the generated type support), the
// conversion to a CommandBody and its validation. Nothing may crash, leak or trip a sanitizer; a
// decoded command must also survive the way back (to_wire, serialise).
//
// Runs in an empty working directory (a ResetNamed resolves YAML files relative to it).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/run/command.hpp"
#include "dds/convert.hpp"
#include "dds/hardened_type.hpp"
#include "sightlinePubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sightline;
  net::Hardened<wire::CommandPubSubType> type;  // what a sim's reader deserialises with
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  wire::Command c;
  if (!type.deserialize(&payload, &c)) return 0;  // malformed: dropped, as the reader would
  std::string problem;
  const auto body = net::from_wire(c, &problem);
  if (!body) return 0;  // unknown kind or law: refused with `problem`
  (void)net::wire_problem(*body, c.target_vehicle());
  for (const double dt : {1e-3, 0.05}) {
    SimSettings sim;
    sim.dt = dt;
    (void)command_problem(*body, sim);
  }
  // The way back: what a sender would put on the wire for this body.
  if (!net::wire_problem(*body, c.target_vehicle())) {
    wire::Command again = net::to_wire(*body, c.command_id(), c.target_vehicle());
    eprosima::fastrtps::rtps::SerializedPayload_t out(type.getSerializedSizeProvider(&again)());
    (void)type.serialize(&again, &out);
  }
  return 0;
}
