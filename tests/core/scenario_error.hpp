// The ConfigError text a scenario file produces ("" if it parses): scenario and gain tests
// check that each mistake names its key and value.
#pragma once

#include <string>

#include "core/run/scenario.hpp"

namespace sightline {

inline std::string error_of(const std::string& yaml) {
  try {
    parse_scenario_yaml(yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace sightline
