// Core <-> wire conversions (idl/sightline.idl; generated C++ in sightline::wire).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/command.hpp"
#include "sightline.h"

namespace sightline::net {

void to_wire(const Sample& s, wire::VehicleState& out);  // leaves out.vehicle_id alone
Sample from_wire(const wire::VehicleState& w);

// ResetScenario travels as scenario.name only.
wire::Command to_wire(const CommandBody& body, std::uint64_t id, const std::string& target_vehicle);

// Decodes a received command. On failure returns nullopt and sets *problem. Resolves a reset's
// scenario name with load_scenario() (built-in names, or a YAML file in the working directory;
// names with a path separator are refused: a remote peer does not choose files on this host).
std::optional<CommandBody> from_wire(const wire::Command& c, std::string* problem);

}  // namespace sightline::net
