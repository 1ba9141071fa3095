// Core <-> wire conversions (idl/sightline.idl; generated C++ in sightline::wire).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/run/command.hpp"
#include "core/run/sample.hpp"
#include "sightline.h"

namespace sightline::net {

// Fast DDS 2.9 drops a received sample whose (unbounded) string exceeds this many characters
// before any listener sees it (idl/sightline.idl): senders must stay within it.
inline constexpr std::size_t kMaxWireString = 255;
// `s` cut to kMaxWireString bytes (at a UTF-8 character boundary), marked with "..." if cut.
std::string clip_for_wire(const std::string& s);

void to_wire(const Sample& s, wire::VehicleState& out);  // leaves out.vehicle_id alone
// Decodes a received state; nullopt (and *problem) if it holds a value this build does not
// know (an unknown law or sample kind), instead of silently showing something else.
std::optional<Sample> from_wire(const wire::VehicleState& w, std::string* problem);

// Why `body` cannot travel to `target_vehicle` (a string over kMaxWireString, or an in-process
// ResetScenario, which does not travel: send ResetNamed); nullopt if it can.
std::optional<std::string> wire_problem(const CommandBody& body, const std::string& target_vehicle);
// Requires !wire_problem(body, target_vehicle).
wire::Command to_wire(const CommandBody& body, std::uint64_t id, const std::string& target_vehicle);

// Decodes a received command. On failure returns nullopt and sets *problem. A reset arrives as
// ResetNamed; the Session resolves and validates it (resolve_named_reset).
std::optional<CommandBody> from_wire(const wire::Command& c, std::string* problem);

}  // namespace sightline::net
