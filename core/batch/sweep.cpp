#include "core/batch/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <fmt/format.h>

#include "core/vehicle/estimate.hpp"

namespace sightline {

namespace {

constexpr std::uint64_t kMaxSweepRuns = 10'000'000;

std::mutex& clone_mutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void fail(const SweepSpec& spec, const std::string& what) {
  throw ConfigError(fmt::format("{}: {}", spec.source, what));
}

std::string shortest(double v) { return fmt::format("{}", v); }
// A computed grid point at 15 significant digits: 0.3, not the 0.30000000000000004 that
// 0.1 + 2 * 0.1 gives. The value flown is the one written, so the CSV still reads back exactly.
std::string grid_point(double v) { return shortest(std::strtod(fmt::format("{:.15g}", v).c_str(), nullptr)); }

double number(const SweepSpec& spec, const YAML::Node& n, const std::string& key) {
  double v;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
    fail(spec, fmt::format("{}: expected a finite number, got '{}'", key, n.IsScalar() ? n.Scalar() : "?"));
  return v;
}

std::string scalar_value(const SweepSpec& spec, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(spec, fmt::format("{}: each value must be a single number or name", key));
  const std::string& v = n.Scalar();
  if (v.empty() || v.find_first_of(",\"\n\r") != std::string::npos)
    fail(spec, fmt::format("{}: the value '{}' cannot be a CSV field (empty, or with a comma or quote)", key, v));
  return v;
}

SweepAxis parse_axis(const SweepSpec& spec, const std::string& path, const YAML::Node& n) {
  SweepAxis a;
  a.path = path;
  const std::string key = "axes." + path;
  if (n.IsScalar()) {
    a.values.push_back(scalar_value(spec, n, key));
  } else if (n.IsSequence()) {
    for (const YAML::Node& v : n) a.values.push_back(scalar_value(spec, v, key));
    if (a.values.empty()) fail(spec, fmt::format("{}: an empty list of values", key));
  } else if (n.IsMap()) {
    // Random runs draw from the range itself: there a point count means nothing and may be left out.
    const char* form = spec.random ? "[a, b] (or [a, b, n])" : "[a, b, n]";
    if (n.size() != 1 || !(n["linear"] || n["log"]))
      fail(spec, fmt::format("{}: expected a list, {{linear: {}}} or {{log: {}}}", key, form, form));
    const bool log = bool(n["log"]);
    const YAML::Node r = log ? n["log"] : n["linear"];
    const std::string rk = key + (log ? ".log" : ".linear");
    if (!r.IsSequence() || !(r.size() == 3 || (spec.random && r.size() == 2)))
      fail(spec, fmt::format("{}: expected {}", rk, form));
    a.kind = log ? SweepAxis::Kind::Log : SweepAxis::Kind::Linear;
    a.lo = number(spec, r[0], rk + "[0]");
    a.hi = number(spec, r[1], rk + "[1]");
    if (r.size() == 2) {
      if (log && !(a.lo > 0 && a.hi > 0))
        fail(spec, fmt::format("{}: a log range needs a > 0 and b > 0, got [{}, {}]", rk, a.lo, a.hi));
      return a;
    }
    const double count = number(spec, r[2], rk + "[2]");
    if (count < 1 || count != std::floor(count) || count > 1e6)
      fail(spec, fmt::format("{}[2]: the number of points must be a whole number in [1, 1e6], got {}", rk, r[2].Scalar()));
    if (log && !(a.lo > 0 && a.hi > 0))
      fail(spec, fmt::format("{}: a log range needs a > 0 and b > 0, got [{}, {}]", rk, a.lo, a.hi));
    const int m = int(count);
    for (int i = 0; i < m; ++i) {
      const double f = m == 1 ? 0.0 : double(i) / double(m - 1);
      const double v = log ? std::exp(std::log(a.lo) + f * (std::log(a.hi) - std::log(a.lo))) : a.lo + f * (a.hi - a.lo);
      // The ends exactly as written (exp(log(b)) need not be b).
      a.values.push_back(i == 0 ? shortest(a.lo) : i == m - 1 ? shortest(a.hi) : grid_point(v));
    }
  } else {
    fail(spec, fmt::format("{}: no values", key));
  }
  return a;
}

// The base scenario's 3-vector at `path`, for an axis over one of its components when the base
// file does not spell the vector out.
std::optional<Vec3> base_vector(const Scenario& s, const std::string& path) {
  const State x0 = initial_state(s);
  if (path == "vehicle.inertia") return s.vehicle.inertia;
  if (path == "task.target") return s.task.target;
  if (path == "disturbance.wind") return s.disturbance.wind;
  if (path == "disturbance.gust_amplitude") return s.disturbance.gust_amplitude;
  if (path == "estimate.gyro_bias") return s.estimate.gyro_bias;
  if (path == "law_model.inertia") return s.law_model.inertia;
  if (path == "initial.position") return x0.p;
  if (path == "initial.velocity") return x0.v;
  if (path == "initial.omega") return x0.omega;
  return std::nullopt;
}

// Writes `value` at the dotted `path` of `root`, creating maps on the way.
void set_path(const SweepSpec& spec, YAML::Node root, const std::string& axis, const std::string& value,
              const Scenario& base) {
  const std::string path = axis == "law" ? "sim.law" : axis;
  std::vector<std::string> parts;
  std::stringstream in(path);
  for (std::string p; std::getline(in, p, '.');) parts.push_back(p);
  std::optional<int> index;
  std::string& last = parts.back();
  if (const auto open = last.find('['); open != std::string::npos) {
    if (last.back() != ']' || last.size() < open + 3) fail(spec, fmt::format("axes.{}: expected name[0..2]", axis));
    const std::string digits = last.substr(open + 1, last.size() - open - 2);
    if (digits != "0" && digits != "1" && digits != "2")
      fail(spec, fmt::format("axes.{}: a vector component is [0], [1] or [2], got [{}]", axis, digits));
    index = std::stoi(digits);
    last = last.substr(0, open);
  }
  for (const std::string& p : parts)
    if (p.empty()) fail(spec, fmt::format("axes.{}: an empty key in the path", axis));
  YAML::Node n = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = n[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      n[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child.reset(n[parts[i]]);  // reset() rebinds a handle; operator= would overwrite what it refers to
    } else if (!child.IsMap()) {
      fail(spec, fmt::format("axes.{}: '{}' is not a group of keys", axis, parts[i]));
    }
    n.reset(child);
  }
  if (!index) {
    n[last] = value;
    return;
  }
  YAML::Node v = n[last];
  if (!v.IsDefined() || !v.IsSequence()) {
    const std::string vector_path = path.substr(0, path.find('['));
    const std::optional<Vec3> d = base_vector(base, vector_path);
    if (!d) fail(spec, fmt::format("axes.{}: '{}' is not a 3-vector key", axis, vector_path));
    YAML::Node seq(YAML::NodeType::Sequence);
    for (int i = 0; i < 3; ++i) seq.push_back(shortest((*d)(i)));
    n[last] = seq;
    v.reset(n[last]);
  }
  if (v.size() != 3) fail(spec, fmt::format("axes.{}: the base's vector has {} entries, not 3", axis, v.size()));
  v[*index] = value;
}

double uniform01(std::uint64_t seed, std::uint64_t run, std::uint64_t axis) {
  const std::uint64_t x = splitmix64(seed ^ splitmix64(run * 0x100000001B3ull + axis));
  return (double(x >> 11) + 0.5) * 0x1p-53;
}

std::string random_value(const SweepAxis& a, double u) {
  switch (a.kind) {
    case SweepAxis::Kind::List: return a.values[std::min(a.values.size() - 1, std::size_t(u * double(a.values.size())))];
    case SweepAxis::Kind::Linear: return shortest(a.lo + u * (a.hi - a.lo));
    case SweepAxis::Kind::Log: return shortest(std::exp(std::log(a.lo) + u * (std::log(a.hi) - std::log(a.lo))));
  }
  return {};
}

struct BaseScenario {
  YAML::Node root;
  Scenario scenario;
  std::string name;
};

BaseScenario load_base(const SweepSpec& spec) {
  BaseScenario b;
  if (is_builtin_scenario(spec.base)) {
    b.root = YAML::Load(builtin_scenario_yaml(spec.base));
    b.name = spec.base;
  } else {
    std::filesystem::path p = spec.base;
    if (p.is_relative()) p = std::filesystem::path(spec.source).parent_path() / p;
    std::ifstream in(p, std::ios::binary);
    if (!in) fail(spec, fmt::format("base: no built-in scenario or readable file '{}' (built-ins: {})", spec.base,
                                    builtin_scenario_list()));
    std::stringstream text;
    text << in.rdbuf();
    parse_scenario_yaml(text.str(), p.string());  // its own errors first, with its own name
    b.root = YAML::Load(text.str());
    if (b.root.IsNull()) b.root = YAML::Node(YAML::NodeType::Map);
    b.name = p.stem().string();
  }
  b.scenario = parse_scenario_yaml(YAML::Dump(b.root), b.name);
  return b;
}

}  // namespace

std::string builtin_scenario_yaml(const std::string& name) {
  if (name == "orbit") return "{}";
  if (name == "vertical-kick") return "initial: {orbit: {vertical_speed: 0.2}}";
  if (name == "yaw-offset") return "initial: {orbit: {yaw_offset_deg: 10.0, altitude_offset: 0.1}}";
  builtin_scenario(name);  // throws naming the built-ins
  return {};
}

SweepSpec parse_sweep_spec(const std::string& text, const std::string& source) {
  SweepSpec spec;
  spec.source = source;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(spec, fmt::format("not valid YAML: {}", e.what()));
  }
  if (!root.IsMap()) fail(spec, "expected keys base, duration, runs, axes (docs/sweeps.md)");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "base" && k != "duration" && k != "runs" && k != "axes" && k != "threshold")
      fail(spec, fmt::format("unknown key '{}' (base, duration, runs, axes, threshold)", k));
  }
  const YAML::Node base = root["base"];
  if (!base || !base.IsScalar() || base.Scalar().empty())
    fail(spec, fmt::format("base: give a built-in scenario ({}) or a scenario file", builtin_scenario_list()));
  spec.base = base.Scalar();
  if (const YAML::Node d = root["duration"]) {
    spec.duration = number(spec, d, "duration");
    if (!(spec.duration > 0)) fail(spec, fmt::format("duration: must be > 0 s, got {}", d.Scalar()));
  }
  if (const YAML::Node t = root["threshold"]) {
    spec.threshold = number(spec, t, "threshold");
    if (!(spec.threshold > 0)) fail(spec, fmt::format("threshold: must be > 0, got {}", t.Scalar()));
  }
  if (const YAML::Node r = root["runs"]) {
    if (r.IsScalar() && r.Scalar() == "grid") {
      spec.random = false;
    } else if (r.IsMap() && r["random"]) {
      for (const auto& kv : r)
        if (const std::string k = kv.first.as<std::string>(); k != "random" && k != "seed")
          fail(spec, fmt::format("runs: unknown key '{}' (random, seed)", k));
      const double n = number(spec, r["random"], "runs.random");
      if (n < 1 || n != std::floor(n) || n > double(kMaxSweepRuns))
        fail(spec, fmt::format("runs.random: the number of runs must be a whole number in [1, {}], got {}",
                               kMaxSweepRuns, r["random"].Scalar()));
      spec.random = true;
      spec.random_count = std::uint64_t(n);
      if (const YAML::Node s = r["seed"]) {
        if (!s.IsScalar() || !YAML::convert<std::uint64_t>::decode(s, spec.random_seed))
          fail(spec, fmt::format("runs.seed: expected a whole number >= 0, got '{}'", s.IsScalar() ? s.Scalar() : "?"));
      }
    } else {
      fail(spec, "runs: expected 'grid' or {random: N, seed: S}");
    }
  }
  const YAML::Node axes = root["axes"];
  if (!axes || !axes.IsMap() || axes.size() == 0) fail(spec, "axes: give at least one axis (key: values)");
  for (const auto& kv : axes) {
    const std::string path = kv.first.as<std::string>();
    for (const SweepAxis& a : spec.axes)
      if (a.path == path) fail(spec, fmt::format("axes.{}: given twice", path));
    if (path == "sim.law") fail(spec, "axes.sim.law: write it as 'law'");
    spec.axes.push_back(parse_axis(spec, path, kv.second));
  }
  sweep_run_count(spec);  // throws when too many
  return spec;
}

SweepSpec load_sweep_spec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot read the sweep spec", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse_sweep_spec(text.str(), path);
}

std::uint64_t sweep_run_count(const SweepSpec& spec) {
  if (spec.random) return spec.random_count;
  std::uint64_t n = 1;
  for (const SweepAxis& a : spec.axes) {
    if (n > kMaxSweepRuns / a.values.size())
      fail(spec, fmt::format("axes: the grid has more than {} runs; use runs: {{random: N}}", kMaxSweepRuns));
    n *= a.values.size();
  }
  return n;
}

namespace {

Scenario run_scenario(const SweepSpec& spec, const BaseScenario& base, std::uint64_t index,
                      const std::vector<std::string>& values) {
  std::string label;
  for (std::size_t k = 0; k < spec.axes.size(); ++k)
    label += fmt::format("{}{} = {}", k ? ", " : "", spec.axes[k].path, values[k]);
  YAML::Node root = YAML::Clone(base.root);
  if (spec.duration > 0) set_path(spec, root, "sim.duration", shortest(spec.duration), base.scenario);
  for (std::size_t k = 0; k < spec.axes.size(); ++k) set_path(spec, root, spec.axes[k].path, values[k], base.scenario);
  try {
    return parse_scenario_yaml(YAML::Dump(root), base.name);
  } catch (const ConfigError& e) {
    fail(spec, fmt::format("run {} ({}): {}", index, label, e.what()));
  }
}

}  // namespace

std::vector<std::string> sweep_run_values(const SweepSpec& spec, std::uint64_t index) {
  std::vector<std::string> values(spec.axes.size());
  if (spec.random) {
    for (std::size_t k = 0; k < spec.axes.size(); ++k)
      values[k] = random_value(spec.axes[k], uniform01(spec.random_seed, index, k));
    return values;
  }
  std::uint64_t rest = index;
  for (std::size_t k = spec.axes.size(); k-- > 0;) {
    const std::vector<std::string>& v = spec.axes[k].values;
    values[k] = v[std::size_t(rest % v.size())];
    rest /= v.size();
  }
  return values;
}

namespace {

// A run's scenario without YAML: the base's built Scenario with each axis value written into
// its field, then validate(). Only for keys that read_scenario() reads as one plain number (or
// a law name) with no effect on other keys; a value that does not pass, and every other key,
// takes the YAML path, which is the reference (it also words every error). 0.12 ms -> ~2 us.
using NumberField = void (*)(Scenario&, double);

template <auto Member, auto Field>
void set_number(Scenario& s, double v) {
  (s.*Member).*Field = v;
}
template <auto Member, auto Field, int I>
void set_component(Scenario& s, double v) {
  ((s.*Member).*Field)(I) = v;
}
template <auto Field>
void set_orbit(Scenario& s, double v) {
  std::get<OrbitPlacement>(s.initial).*Field = v;
}
template <auto Field, int I>
void set_state_component(Scenario& s, double v) {
  (std::get<State>(s.initial).*Field)(I) = v;
}

#define SIGHTLINE_VEC3(key, member, field)                                   \
  {key "[0]", &set_component<&Scenario::member, &field, 0>, Placement::Any}, \
  {key "[1]", &set_component<&Scenario::member, &field, 1>, Placement::Any}, \
  {key "[2]", &set_component<&Scenario::member, &field, 2>, Placement::Any}
#define SIGHTLINE_STATE_VEC3(key, field)                               \
  {key "[0]", &set_state_component<&State::field, 0>, Placement::State}, \
  {key "[1]", &set_state_component<&State::field, 1>, Placement::State}, \
  {key "[2]", &set_state_component<&State::field, 2>, Placement::State}

enum class Placement { Any, Orbit, State };  // what the base's initial state must be for the key
struct NumberKey {
  std::string_view path;
  NumberField set;
  Placement needs;
};
// The plain-number keys of read_scenario(), by their dotted paths. Not here (they take the
// YAML path): vehicle.preset (it sets other keys), actuators.model and .layout, estimate.seed
// (an integer), initial.quaternion (normalised), and gains (kGainSpecs, below).
const NumberKey kNumberKeys[] = {
    {"vehicle.mass", &set_number<&Scenario::vehicle, &VehicleParams::mass>, Placement::Any},
    {"vehicle.gravity", &set_number<&Scenario::vehicle, &VehicleParams::gravity>, Placement::Any},
    SIGHTLINE_VEC3("vehicle.inertia", vehicle, VehicleParams::inertia),
    {"actuators.arm", &set_number<&Scenario::actuators, &Actuators::arm>, Placement::Any},
    {"actuators.k_thrust", &set_number<&Scenario::actuators, &Actuators::k_thrust>, Placement::Any},
    {"actuators.k_drag", &set_number<&Scenario::actuators, &Actuators::k_drag>, Placement::Any},
    {"actuators.speed_min", &set_number<&Scenario::actuators, &Actuators::speed_min>, Placement::Any},
    {"actuators.speed_max", &set_number<&Scenario::actuators, &Actuators::speed_max>, Placement::Any},
    {"actuators.time_constant", &set_number<&Scenario::actuators, &Actuators::time_constant>, Placement::Any},
    {"estimate.position_noise", &set_number<&Scenario::estimate, &EstimateModel::position_noise>, Placement::Any},
    {"estimate.velocity_noise", &set_number<&Scenario::estimate, &EstimateModel::velocity_noise>, Placement::Any},
    {"estimate.attitude_noise", &set_number<&Scenario::estimate, &EstimateModel::attitude_noise>, Placement::Any},
    {"estimate.rate_noise", &set_number<&Scenario::estimate, &EstimateModel::rate_noise>, Placement::Any},
    SIGHTLINE_VEC3("estimate.gyro_bias", estimate, EstimateModel::gyro_bias),
    {"estimate.delay", &set_number<&Scenario::estimate, &EstimateModel::delay>, Placement::Any},
    {"law_model.mass", &set_number<&Scenario::law_model, &LawModel::mass>, Placement::Any},
    SIGHTLINE_VEC3("law_model.inertia", law_model, LawModel::inertia),
    SIGHTLINE_VEC3("task.target", task, Task::target),
    {"task.altitude", &set_number<&Scenario::task, &Task::altitude>, Placement::Any},
    {"initial.orbit.radius", &set_orbit<&OrbitPlacement::radius>, Placement::Orbit},
    {"initial.orbit.angle_deg", &set_orbit<&OrbitPlacement::angle_deg>, Placement::Orbit},
    {"initial.orbit.speed_scale", &set_orbit<&OrbitPlacement::speed_scale>, Placement::Orbit},
    {"initial.orbit.vertical_speed", &set_orbit<&OrbitPlacement::vertical_speed>, Placement::Orbit},
    {"initial.orbit.yaw_offset_deg", &set_orbit<&OrbitPlacement::yaw_offset_deg>, Placement::Orbit},
    {"initial.orbit.altitude_offset", &set_orbit<&OrbitPlacement::altitude_offset>, Placement::Orbit},
    SIGHTLINE_STATE_VEC3("initial.position", p),
    SIGHTLINE_STATE_VEC3("initial.velocity", v),
    SIGHTLINE_STATE_VEC3("initial.omega", omega),
    {"sim.dt", &set_number<&Scenario::sim, &SimSettings::dt>, Placement::Any},
    {"sim.duration", &set_number<&Scenario::sim, &SimSettings::duration>, Placement::Any},
    {"sim.control_period", &set_number<&Scenario::sim, &SimSettings::control_period>, Placement::Any},
    SIGHTLINE_VEC3("disturbance.wind", disturbance, Disturbance::wind),
    SIGHTLINE_VEC3("disturbance.gust_amplitude", disturbance, Disturbance::gust_amplitude),
    {"disturbance.gust_period", &set_number<&Scenario::disturbance, &Disturbance::gust_period>, Placement::Any},
    {"regularity.min_abs_s3", &set_number<&Scenario::limits, &RegularityLimits::min_abs_s3>, Placement::Any},
    {"regularity.min_rho", &set_number<&Scenario::limits, &RegularityLimits::min_rho>, Placement::Any},
    {"regularity.max_cond", &set_number<&Scenario::limits, &RegularityLimits::max_cond>, Placement::Any},
};
#undef SIGHTLINE_VEC3
#undef SIGHTLINE_STATE_VEC3

// How one axis is written into a built Scenario: a number field, a gain, the law, or (none of
// them) only through the YAML path.
struct FastAxis {
  NumberField set = nullptr;
  int gain = -1;  // kGainSpecs index
  bool law = false;
  // A list's values, read once as read_scenario() reads them (nullopt: not a number / a law,
  // so the YAML path words the error).
  std::map<std::string, std::optional<double>, std::less<>> numbers;
  std::map<std::string, std::optional<LawKind>, std::less<>> laws;
  bool fast() const { return set || gain >= 0 || law; }
};

FastAxis fast_axis(const SweepAxis& a, const Scenario& base) {
  FastAxis f;
  if (a.path == "law") {
    f.law = true;
    for (const std::string& v : a.values) f.laws.emplace(v, parse_law(v));
    return f;
  }
  for (int i = 0; i < kGainCount; ++i)
    if (a.path == fmt::format("gains.{}", kGainSpecs[i].key)) f.gain = i;
  for (const NumberKey& k : kNumberKeys)
    if (a.path == k.path) {
      const bool orbit = std::holds_alternative<OrbitPlacement>(base.initial);
      if (k.needs == Placement::Any || (k.needs == Placement::Orbit) == orbit) f.set = k.set;
    }
  if (!f.fast()) return f;
  for (const std::string& v : a.values) {
    double d;
    const bool ok = YAML::convert<double>::decode(YAML::Node(v), d) && std::isfinite(d);
    f.numbers.emplace(v, ok ? std::optional<double>(d) : std::nullopt);
  }
  return f;
}

}  // namespace

struct SweepBuilder::Base : BaseScenario {
  std::vector<FastAxis> fast;
  bool all_fast = false;
};

SweepBuilder::SweepBuilder(const SweepSpec& spec) : spec_(spec) {
  auto b = std::make_shared<Base>(Base{load_base(spec), {}, true});
  for (const SweepAxis& a : spec.axes) {
    b->fast.push_back(fast_axis(a, b->scenario));
    b->all_fast = b->all_fast && b->fast.back().fast();
  }
  base_ = std::move(b);
}

std::optional<Scenario> SweepBuilder::fast_scenario(const std::vector<std::string>& values) const {
  if (!base_->all_fast || values.size() != spec_.axes.size()) return std::nullopt;
  Scenario s = base_->scenario;
  if (spec_.duration > 0) s.sim.duration = spec_.duration;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const FastAxis& f = base_->fast[k];
    const SweepAxis& a = spec_.axes[k];
    if (f.law) {
      const auto it = f.laws.find(values[k]);
      const std::optional<LawKind> law = it != f.laws.end() ? it->second : parse_law(values[k]);
      if (!law) return std::nullopt;
      s.sim.law = *law;
      continue;
    }
    std::optional<double> v;
    if (a.kind == SweepAxis::Kind::List) {
      const auto it = f.numbers.find(values[k]);
      if (it == f.numbers.end()) return std::nullopt;
      v = it->second;
    } else {  // a drawn or computed point, written in shortest round-trip form
      char* end = nullptr;
      const double d = std::strtod(values[k].c_str(), &end);
      if (end && *end == '\0' && std::isfinite(d)) v = d;
    }
    if (!v) return std::nullopt;
    if (f.gain >= 0) {
      s.gains.*kGainSpecs[f.gain].field = *v;
      s.gains_given |= 1u << f.gain;
    } else {
      f.set(s, *v);
    }
  }
  choose_law(s, s.sim.law);  // as read_scenario(): gains not given follow the (new) law
  try {
    validate(s);
  } catch (const ConfigError&) {
    return std::nullopt;  // the YAML path words it
  }
  return s;
}

Scenario SweepBuilder::yaml_scenario(std::uint64_t index, const std::vector<std::string>& values) const {
  // yaml-cpp nodes share state even when only read: each call works on its own deep copy, made
  // under a lock.
  YAML::Node root;
  {
    std::lock_guard lock(clone_mutex());
    root = YAML::Clone(base_->root);
  }
  BaseScenario own{root, base_->scenario, base_->name};
  return run_scenario(spec_, own, index, values);
}

Scenario SweepBuilder::scenario(std::uint64_t index, const std::vector<std::string>& values) const {
  if (std::optional<Scenario> s = fast_scenario(values)) return std::move(*s);
  return yaml_scenario(index, values);
}

std::vector<SweepRun> build_sweep_runs(const SweepSpec& spec, std::uint64_t only_shard, std::uint64_t shards) {
  const SweepBuilder builder(spec);
  const std::uint64_t total = sweep_run_count(spec);
  std::vector<SweepRun> runs;
  runs.reserve(std::size_t(total / shards + 1));
  for (std::uint64_t i = only_shard; i < total; i += shards) {
    SweepRun run;
    run.values = sweep_run_values(spec, i);
    run.scenario = builder.scenario(i, run.values);
    runs.push_back(std::move(run));
  }
  return runs;
}

Scenario sweep_scenario(const SweepSpec& spec, const std::vector<std::string>& values) {
  if (values.size() != spec.axes.size())
    fail(spec, fmt::format("a run needs {} axis values, got {}", spec.axes.size(), values.size()));
  return SweepBuilder(spec).scenario(0, values);
}

std::string resolved_spec_yaml(const std::string& text, const SweepSpec& spec) {
  YAML::Node root = YAML::Load(text);
  if (!is_builtin_scenario(spec.base)) {
    std::filesystem::path p = spec.base;
    if (p.is_relative()) p = std::filesystem::path(spec.source).parent_path() / p;
    root["base"] = std::filesystem::absolute(p).lexically_normal().string();
  }
  return "# The spec this sweep flew (base as an absolute path); sightline --sweep reads it.\n" + YAML::Dump(root) + "\n";
}

std::string sweep_csv_header(const SweepSpec& spec) {
  std::string h;
  for (const SweepAxis& a : spec.axes) h += a.path + ",";
  for (const char* m : kSweepMetricColumns) h.append(m).append(",");
  h.pop_back();
  return h;
}

std::string sweep_csv_row(const std::vector<std::string>& values, const RunSummary& r) {
  // Never a NaN or an infinity in the file: a figure that has none is an empty field.
  const auto num = [](double v) { return std::isfinite(v) ? shortest(v) : std::string(); };
  std::string row;
  for (const std::string& v : values) row += v + ",";
  row += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}", r.stayed_regular ? 1 : 0,
                     r.stayed_regular ? "" : num(r.duration), regularity_monitor_names(r.exit_flags),
                     num(r.max_e_pt), num(r.rms_e_pt), num(r.max_e_z), num(r.rms_e_z), num(r.settle_time),
                     num(r.min_abs_s3), num(r.min_radius), num(r.max_radius), num(r.peak_thrust),
                     num(r.peak_torque), num(r.saturated_time));
  return row;
}

std::string merge_sweep_shards(const std::vector<std::string>& paths) {
  if (paths.empty()) throw ConfigError("merge: give the shards' CSV files");
  std::string header;
  std::uint64_t total = 0;
  std::map<std::uint64_t, std::string> rows;
  std::map<std::uint64_t, std::string> seen_in;
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(fmt::format("merge: cannot read '{}'", path));
    std::string line;
    if (!std::getline(in, line) || !line.starts_with(kShardColumns))
      throw ConfigError(fmt::format("{}: line 1: not a shard of sightline-sweep (its header starts with '{}')", path,
                                    kShardColumns));
    const std::string h = line.substr(std::string_view(kShardColumns).size());
    if (header.empty()) header = h;
    if (h != header) throw ConfigError(fmt::format("{}: line 1: another sweep's columns than {}'s", path, paths.front()));
    for (int n = 2; std::getline(in, line); ++n) {
      const std::size_t a = line.find(','), b = a == std::string::npos ? a : line.find(',', a + 1);
      std::uint64_t run = 0, runs = 0;
      try {
        if (b == std::string::npos) throw std::invalid_argument("fields");
        std::size_t used = 0;
        run = std::stoull(line.substr(0, a), &used);
        if (used != a) throw std::invalid_argument("run");
        runs = std::stoull(line.substr(a + 1, b - a - 1), &used);
        if (used != b - a - 1) throw std::invalid_argument("runs");
      } catch (const std::exception&) {
        throw ConfigError(fmt::format("{}: line {}: expected run,runs,... (whole numbers)", path, n));
      }
      if (total == 0) total = runs;
      if (runs != total || run >= total)
        throw ConfigError(fmt::format("{}: line {}: run {} of {}, where the first shard has {} runs", path, n, run,
                                      runs, total));
      if (!rows.emplace(run, line.substr(b + 1)).second)
        throw ConfigError(fmt::format("{}: line {}: run {} is also in {}", path, n, run, seen_in[run]));
      seen_in[run] = path;
    }
  }
  if (rows.size() != total) {
    std::uint64_t missing = 0;
    while (rows.count(missing)) ++missing;
    throw ConfigError(fmt::format("merge: {} of {} runs are missing (the first: run {}); is a shard left out?",
                                  total - rows.size(), total, missing));
  }
  std::string out = header + "\n";
  for (const auto& [run, row] : rows) out += row + "\n";
  return out;
}

}  // namespace sightline
