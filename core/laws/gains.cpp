#include "core/laws/gains.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace sightline {

std::string_view unit_text(GainUnit u) { return u == GainUnit::PerSecond ? "1/s" : "1/s^2"; }

std::string cli_flag(const GainSpec& g) {
  std::string f = "--" + std::string(g.key);
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

const GainSpec* find_gain(std::string_view key) {
  for (const GainSpec& g : kGainSpecs)
    if (g.key == key) return &g;
  return nullptr;
}

std::string describe_gains(LawKind law, const Gains& g) {
  std::string out;
  for (const GainSpec& s : kGainSpecs)
    if (law_uses(law, s)) out += fmt::format("{}{} {}", out.empty() ? "" : " ", s.key, g.*s.field);
  return out;
}

bool law_uses(LawKind law, const GainSpec& g) {
  const std::string_view keys = law_spec(law).gains;
  for (std::size_t at = 0; at < keys.size();) {
    const std::size_t end = std::min(keys.find(' ', at), keys.size());
    if (keys.substr(at, end - at) == g.key) return true;
    at = end + 1;
  }
  return false;
}

Gains default_gains(LawKind law) { return law_spec(law).defaults(); }

Gains gains_for_law(LawKind law, const Gains& g, GainMask given) {
  Gains out = default_gains(law);
  for (int i = 0; i < kGainCount; ++i)
    if (given & (1u << i)) out.*kGainSpecs[i].field = g.*kGainSpecs[i].field;
  return out;
}

double max_gain(const GainSpec& g, double step) {
  const double rate = kMaxGainTimesDt / step;
  return g.unit == GainUnit::PerSecond ? rate : rate * rate;
}

std::optional<std::string> gains_problem(const Gains& g, double step, LawKind law) {
  for (const GainSpec& s : kGainSpecs) {
    const double k = g.*s.field;
    if (!std::isfinite(k)) return fmt::format("gains.{} must be a finite number, got {}", s.key, k);
    if (k < 0)
      return fmt::format("gains.{} must be >= 0 (a negative gain makes its error grow), got {}", s.key, k);
  }
  for (const GainSpec& s : kGainSpecs) {
    const double k = g.*s.field;
    if (law_uses(law, s) && k > max_gain(s, step))
      return fmt::format("gains.{} = {} is too stiff for a control step of {} s (dt, or the control "
                         "period in sampled-data mode) under {}: {} must be <= {} ({} <= {:.6g} {})",
                         s.key, k, step, law_name(law), s.unit == GainUnit::PerSecond ? "k*step" : "sqrt(k)*step",
                         kMaxGainTimesDt, s.key, max_gain(s, step), unit_text(s.unit));
  }
  return std::nullopt;
}

}  // namespace sightline
