// libFuzzer target: bytes as a scenario file, through the YAML reader and validation; a scenario
// that is accepted is flown for up to 200 steps under its law. Nothing may crash or trip a
// sanitizer, a refusal is a ConfigError (naming the key), and an accepted scenario never puts a
// non-finite value into the state (a step that would is refused instead).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/run/scenario.hpp"
#include "core/run/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sightline;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scenario s;
  try {
    s = parse_scenario_yaml(text, "fuzz.yaml");
  } catch (const ConfigError&) {
    return 0;  // refused, with a message
  }
  Simulation sim(s);  // validated by the parser: must not throw
  for (int i = 0; i < 200 && sim.steps() < sim.total_steps(); ++i) {
    if (!sim.step()) break;  // left the regular set, or a step would have been non-finite
    const State& x = sim.state();
    if (!(x.p.allFinite() && x.v.allFinite() && x.q.coeffs().allFinite() && x.omega.allFinite()))
      std::abort();  // the state must stay finite: a finding
  }
  return 0;
}
