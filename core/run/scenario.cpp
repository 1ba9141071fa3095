#include "core/run/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <span>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "core/laws/lee_se3.hpp"

namespace sightline {

double orbit_speed(const VehicleParams& vp, const Task& task) {
  const double height = task.altitude - task.target.z();
  if (!(height > 0))
    throw ConfigError(fmt::format(
        "task.altitude: an orbit needs the altitude above the target (altitude {} <= target z {}): "
        "the thrust must lean toward the target",
        task.altitude, task.target.z()));
  return std::sqrt(vp.gravity * height);
}

State orbit_state(const VehicleParams& vp, const Task& task, const OrbitPlacement& o) {
  const double speed = orbit_speed(vp, task);
  const double th = o.angle_deg * std::numbers::pi / 180.0;
  const double h = task.altitude - task.target.z();
  const Vec3 e_r(std::cos(th), std::sin(th), 0.0), e_th(-std::sin(th), std::cos(th), 0.0);
  const Vec3 rel = o.radius * e_r + h * Vec3::UnitZ();
  const double rho = rel.norm();
  Mat3 R;
  R.col(0) = -rel / rho;                                  // b1 on the target
  R.col(2) = (-h * e_r + o.radius * Vec3::UnitZ()) / rho;  // thrust leans toward the axis
  R.col(1) = R.col(2).cross(R.col(0));                     // = -e_theta, horizontal
  State x;
  x.p = task.target + rel;
  x.v = o.speed_scale * speed * e_th + o.vertical_speed * Vec3::UnitZ();
  x.q = Quat(R);
  x.q.normalize();
  // Omega: the frame turns with the orbit about e3 (Omega1 = b1' omega e3); Omega2, Omega3
  // cancel mu_pitch and mu_yaw for the chosen velocity.
  const double omega_orbit = o.speed_scale * speed / o.radius;
  x.omega = Vec3(R.col(0).z() * omega_orbit, R.col(2).dot(x.v) / rho, -R.col(1).dot(x.v) / rho);
  if (o.yaw_offset_deg != 0.0)
    x.q = (Quat(Eigen::AngleAxisd(o.yaw_offset_deg * std::numbers::pi / 180.0, Vec3::UnitZ())) * x.q).normalized();
  x.p.z() += o.altitude_offset;
  return x;
}

State initial_state(const Scenario& s) {
  if (const auto* o = std::get_if<OrbitPlacement>(&s.initial))
    return orbit_state(s.vehicle, s.task, *o);
  return std::get<State>(s.initial);
}

bool is_builtin_scenario(std::string_view name) {
  for (std::string_view b : kBuiltinScenarios)
    if (b == name) return true;
  return false;
}

std::string builtin_scenario_list() {
  std::string out;
  for (std::string_view b : kBuiltinScenarios) out += (out.empty() ? "" : ", ") + std::string(b);
  return out;
}

Scenario builtin_scenario(const std::string& name) {
  Scenario s;
  s.name = name;
  if (name == "orbit") return s;
  if (name == "vertical-kick") {
    s.initial = OrbitPlacement{.vertical_speed = 0.2};
    return s;
  }
  if (name == "yaw-offset") {
    s.initial = OrbitPlacement{.yaw_offset_deg = 10.0, .altitude_offset = 0.1};
    return s;
  }
  throw ConfigError(fmt::format(
      "scenario: unknown scenario '{}' (built-ins: {}; or a path to a .yaml file)", name,
      builtin_scenario_list()));
}

namespace {

// Walks a YAML document, turning every mistake into a ConfigError naming the key path.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ConfigError(fmt::format("{}: {}: {}", source_, path, what));
  }

  void require_map(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) fail(path, "expected a mapping of keys");
  }

  void only_keys(const YAML::Node& n, const std::string& path,
                 std::initializer_list<const char*> allowed) const {
    only_keys(n, path, std::span<const char* const>(allowed.begin(), allowed.size()));
  }

  void only_keys(const YAML::Node& n, const std::string& path,
                 std::span<const char* const> allowed) const {
    require_map(n, path);
    std::set<std::string> ok(allowed.begin(), allowed.end()), seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) fail(path, "keys must be plain names");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) fail(join(path, key), "given twice");
      if (!ok.count(key)) {
        std::string list;
        for (const auto* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(join(path, key), fmt::format("unknown key (allowed here: {})", list));
      }
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, fmt::format("expected a number, got '{}'", n.Scalar()));
    }
    if (!std::isfinite(v)) fail(path, fmt::format("expected a finite number, got '{}'", n.Scalar()));
    return v;
  }

  void read(const YAML::Node& parent, const std::string& path, const char* key, double& out) const {
    if (const YAML::Node n = parent[key]) out = number(n, join(path, key));
  }

  Vec3 vec3(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() != 3) fail(path, "expected a list of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v(i) = number(n[i], fmt::format("{}[{}]", path, i));
    return v;
  }

  void read(const YAML::Node& parent, const std::string& path, const char* key, Vec3& out) const {
    if (const YAML::Node n = parent[key]) out = vec3(n, join(path, key));
  }

 private:
  std::string source_;
};

void positive(const Reader& r, const std::string& path, double v) {
  if (!(v > 0)) r.fail(path, fmt::format("must be positive, got {}", v));
}

Scenario read_scenario(const Reader& r, const YAML::Node& root, const std::string& source_name);

// A YAML event handler that keeps nothing: parse_scenario_yaml counts documents with it.
struct IgnoreEvents final : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

struct BadByte {
  int line, column;
  std::string what;
};

// The first control character (but tab, LF, CR) or malformed UTF-8 (a stray continuation byte,
// a truncated, overlong or surrogate sequence, or one past U+10FFFF), with its position.
std::optional<BadByte> first_non_yaml_byte(const std::string& text) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        return BadByte{line, column, fmt::format("control character 0x{:02x}", c)};
      if (c == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
      ++i;
      continue;
    }
    const int n = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc0 ? 2 : 0;
    std::uint32_t cp = n == 4 ? c & 0x07u : n == 3 ? c & 0x0fu : c & 0x1fu;
    bool ok = n > 0 && c < 0xf5 && i + std::size_t(n) <= text.size();
    for (int k = 1; ok && k < n; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + std::size_t(k)]);
      ok = (cc & 0xc0u) == 0x80u;
      cp = (cp << 6) | (cc & 0x3fu);
    }
    const std::uint32_t min_cp = n == 2 ? 0x80u : n == 3 ? 0x800u : 0x10000u;
    if (!ok || cp < min_cp || cp > 0x10ffffu || (cp >= 0xd800u && cp <= 0xdfffu))
      return BadByte{line, column, fmt::format("byte 0x{:02x} (not UTF-8)", c)};
    i += std::size_t(n);
    ++column;
  }
  return std::nullopt;
}

}  // namespace

Scenario parse_scenario_yaml(const std::string& text, const std::string& source_name) {
  const Reader r(source_name);
  // YAML is UTF-8 text without control characters but tab, LF and CR (spec 5.1, c-printable).
  // yaml-cpp 0.7 refuses neither: a NUL, or a byte that is not UTF-8, inside a comment made
  // LoadAll loop forever, allocating until the process died (both found by
  // tests/fuzz/scenario_yaml_fuzz.cpp). So the text is checked first.
  if (const auto bad = first_non_yaml_byte(text))
    throw ConfigError(fmt::format("{}: line {}, column {}: {} is not allowed in YAML", source_name, bad->line,
                                  bad->column, bad->what));
  // One document. Counted with a bounded number of parser calls, not YAML::LoadAll: on some
  // inputs (a lone ',') yaml-cpp 0.7 returns empty documents forever, and LoadAll collects
  // them until memory runs out (found by the fuzzer too).
  YAML::Node root;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    IgnoreEvents ignore;
    int documents = 0;
    while (documents < 2 && parser.HandleNextDocument(ignore)) ++documents;
    if (documents > 1)
      throw ConfigError(fmt::format("{}: holds more than one YAML document (or text after the document that "
                                    "YAML cannot place); a scenario is one", source_name));
    if (documents == 1) root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(fmt::format("{}: not valid YAML: {}", source_name, e.what()));
  }
  try {
    return read_scenario(r, root, source_name);
  } catch (const YAML::Exception& e) {  // anything the reader did not anticipate
    throw ConfigError(fmt::format("{}: {}", source_name, e.what()));
  }
}

namespace {

Scenario read_scenario(const Reader& r, const YAML::Node& root, const std::string& source_name) {
  Scenario s;
  s.name = std::filesystem::path(source_name).stem().string();
  if (root.IsNull()) return s;
  r.only_keys(root, "", {"vehicle", "actuators", "estimate", "law_model", "task", "initial", "gains", "sim",
                         "regularity", "disturbance"});

  if (const YAML::Node n = root["vehicle"]) {
    r.only_keys(n, "vehicle", {"preset", "mass", "gravity", "inertia"});
    if (const YAML::Node p = n["preset"]) {  // first: the keys beside it override the preset's values
      if (!p.IsScalar() || !apply_vehicle_preset(s, p.Scalar()))
        r.fail("vehicle.preset", fmt::format("unknown preset '{}' ({})", p.IsScalar() ? p.Scalar() : "?",
                                             vehicle_preset_list()));
    }
    r.read(n, "vehicle", "mass", s.vehicle.mass);
    r.read(n, "vehicle", "gravity", s.vehicle.gravity);
    r.read(n, "vehicle", "inertia", s.vehicle.inertia);
    positive(r, "vehicle.mass", s.vehicle.mass);
    positive(r, "vehicle.gravity", s.vehicle.gravity);
    for (int i = 0; i < 3; ++i) positive(r, fmt::format("vehicle.inertia[{}]", i), s.vehicle.inertia(i));
  }
  if (const YAML::Node n = root["actuators"]) {
    r.only_keys(n, "actuators", {"model", "layout", "arm", "k_thrust", "k_drag", "speed_min", "speed_max",
                                 "time_constant"});
    Actuators& a = s.actuators;
    if (const YAML::Node m = n["model"]) {
      const auto model = m.IsScalar() ? parse_actuator_model(m.Scalar()) : std::nullopt;
      if (!model) r.fail("actuators.model", fmt::format("unknown model '{}' (ideal, rotors)", m.IsScalar() ? m.Scalar() : "?"));
      a.model = *model;
    }
    if (const YAML::Node l = n["layout"]) {
      const auto layout = l.IsScalar() ? parse_layout(l.Scalar()) : std::nullopt;
      if (!layout) r.fail("actuators.layout", fmt::format("unknown layout '{}' (x, plus)", l.IsScalar() ? l.Scalar() : "?"));
      a.layout = *layout;
    }
    r.read(n, "actuators", "arm", a.arm);
    r.read(n, "actuators", "k_thrust", a.k_thrust);
    r.read(n, "actuators", "k_drag", a.k_drag);
    r.read(n, "actuators", "speed_min", a.speed_min);
    r.read(n, "actuators", "speed_max", a.speed_max);
    r.read(n, "actuators", "time_constant", a.time_constant);
  }
  if (const YAML::Node n = root["estimate"]) {
    r.only_keys(n, "estimate", {"seed", "position_noise", "velocity_noise", "attitude_noise", "rate_noise",
                                "gyro_bias", "delay"});
    EstimateModel& e = s.estimate;
    if (const YAML::Node sd = n["seed"]) {
      try {
        e.seed = sd.as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        r.fail("estimate.seed", fmt::format("expected a whole number in [0, 2^64), got '{}'", sd.IsScalar() ? sd.Scalar() : "?"));
      }
    }
    r.read(n, "estimate", "position_noise", e.position_noise);
    r.read(n, "estimate", "velocity_noise", e.velocity_noise);
    r.read(n, "estimate", "attitude_noise", e.attitude_noise);
    r.read(n, "estimate", "rate_noise", e.rate_noise);
    r.read(n, "estimate", "gyro_bias", e.gyro_bias);
    r.read(n, "estimate", "delay", e.delay);
  }
  if (const YAML::Node n = root["law_model"]) {
    r.only_keys(n, "law_model", {"mass", "inertia"});
    r.read(n, "law_model", "mass", s.law_model.mass);
    r.read(n, "law_model", "inertia", s.law_model.inertia);
  }
  if (const YAML::Node n = root["task"]) {
    r.only_keys(n, "task", {"target", "altitude"});
    r.read(n, "task", "target", s.task.target);
    r.read(n, "task", "altitude", s.task.altitude);
  }
  if (const YAML::Node n = root["initial"]) {
    r.only_keys(n, "initial", {"orbit", "position", "velocity", "quaternion", "omega"});
    const bool explicit_state = n["position"] || n["velocity"] || n["quaternion"] || n["omega"];
    if (n["orbit"] && explicit_state)
      r.fail("initial", "give either 'orbit' or an explicit state (position, velocity, quaternion, omega), not both");
    if (const YAML::Node o = n["orbit"]) {
      r.only_keys(o, "initial.orbit", {"radius", "angle_deg", "speed_scale", "vertical_speed",
                                       "yaw_offset_deg", "altitude_offset"});
      OrbitPlacement op;
      r.read(o, "initial.orbit", "radius", op.radius);
      r.read(o, "initial.orbit", "angle_deg", op.angle_deg);
      r.read(o, "initial.orbit", "speed_scale", op.speed_scale);
      r.read(o, "initial.orbit", "vertical_speed", op.vertical_speed);
      r.read(o, "initial.orbit", "yaw_offset_deg", op.yaw_offset_deg);
      r.read(o, "initial.orbit", "altitude_offset", op.altitude_offset);
      positive(r, "initial.orbit.radius", op.radius);
      s.initial = op;
    } else if (explicit_state) {
      State x;
      r.read(n, "initial", "position", x.p);
      r.read(n, "initial", "velocity", x.v);
      r.read(n, "initial", "omega", x.omega);
      if (const YAML::Node q = n["quaternion"]) {
        if (!q.IsSequence() || q.size() != 4) r.fail("initial.quaternion", "expected [w, x, y, z]");
        double c[4];
        for (int i = 0; i < 4; ++i) c[i] = r.number(q[i], fmt::format("initial.quaternion[{}]", i));
        x.q = Quat(c[0], c[1], c[2], c[3]);
        const double norm = x.q.norm();
        if (std::abs(norm - 1.0) > 1e-3)
          r.fail("initial.quaternion", fmt::format("must be a unit quaternion, its norm is {}", norm));
        x.q.normalize();
      }
      s.initial = x;
    }
  }
  if (const YAML::Node n = root["sim"]) {
    r.only_keys(n, "sim", {"dt", "duration", "law", "control_period"});
    r.read(n, "sim", "dt", s.sim.dt);
    r.read(n, "sim", "duration", s.sim.duration);
    r.read(n, "sim", "control_period", s.sim.control_period);
    if (const YAML::Node l = n["law"]) {
      if (!l.IsScalar()) r.fail("sim.law", fmt::format("expected a law name ({})", law_list()));
      const auto law = parse_law(l.Scalar());
      if (!law) r.fail("sim.law", fmt::format("unknown law '{}' ({})", l.Scalar(), law_list()));
      s.sim.law = *law;
    }
  }
  if (const YAML::Node n = root["gains"]) {
    r.require_map(n, "gains");
    std::vector<const char*> keys;
    for (const GainSpec& g : kGainSpecs) keys.push_back(g.key.data());
    r.only_keys(n, "gains", keys);
    for (int i = 0; i < kGainCount; ++i) {
      const GainSpec& g = kGainSpecs[i];
      if (n[g.key.data()]) {
        r.read(n, "gains", g.key.data(), s.gains.*g.field);
        s.gains_given |= 1u << i;
      }
    }
  }
  choose_law(s, s.sim.law);  // gains the file does not give take the law's defaults
  if (const YAML::Node n = root["disturbance"]) {
    r.only_keys(n, "disturbance", {"wind", "gust_amplitude", "gust_period"});
    r.read(n, "disturbance", "wind", s.disturbance.wind);
    r.read(n, "disturbance", "gust_amplitude", s.disturbance.gust_amplitude);
    r.read(n, "disturbance", "gust_period", s.disturbance.gust_period);
  }
  if (const YAML::Node n = root["regularity"]) {
    r.only_keys(n, "regularity", {"min_abs_s3", "min_rho", "max_cond"});
    r.read(n, "regularity", "min_abs_s3", s.limits.min_abs_s3);
    r.read(n, "regularity", "min_rho", s.limits.min_rho);
    r.read(n, "regularity", "max_cond", s.limits.max_cond);
  }
  try {
    validate(s);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", source_name, e.what()));
  }
  return s;
}

}  // namespace

Scenario load_scenario(const std::string& name_or_path) {
  if (is_builtin_scenario(name_or_path)) return builtin_scenario(name_or_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(name_or_path, ec)) {
    if (name_or_path.ends_with(".yaml") || name_or_path.ends_with(".yml"))
      throw ConfigError(fmt::format("scenario: cannot read file '{}'", name_or_path));
    return builtin_scenario(name_or_path);  // throws with the list of built-ins
  }
  std::ifstream in(name_or_path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) throw ConfigError(fmt::format("scenario: cannot read file '{}'", name_or_path));
  return parse_scenario_yaml(text.str(), name_or_path);
}

double control_step(const SimSettings& sim) { return std::max(sim.dt, sim.control_period); }

std::optional<std::string> disturbance_problem(const Disturbance& d, double dt) {
  const auto vec = [](const Vec3& v) { return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z()); };
  if (!d.wind.allFinite()) return fmt::format("disturbance.wind must be finite, got {}", vec(d.wind));
  if (!d.gust_amplitude.allFinite())
    return fmt::format("disturbance.gust_amplitude must be finite, got {}", vec(d.gust_amplitude));
  if (!std::isfinite(d.gust_period) || !(d.gust_period > 0))
    return fmt::format("disturbance.gust_period must be a positive number of seconds, got {}", d.gust_period);
  if (d.gust_period < 10 * dt)
    return fmt::format("disturbance.gust_period = {} s is too short for dt = {} s: RK4 needs at least 10 "
                       "steps per period (gust_period >= {:.6g} s)", d.gust_period, dt, 10 * dt);
  return std::nullopt;
}

std::string describe_disturbance(const Disturbance& d) {
  std::string out = fmt::format("[{}, {}, {}] N", d.wind.x(), d.wind.y(), d.wind.z());
  if (!d.gust_amplitude.isZero(0))
    out += fmt::format(" + [{}, {}, {}] N sin(2 pi t / {} s)", d.gust_amplitude.x(), d.gust_amplitude.y(),
                       d.gust_amplitude.z(), d.gust_period);
  return out;
}

std::string vehicle_preset_list() {
  std::string out;
  for (std::string_view p : kVehiclePresets) out += (out.empty() ? "" : ", ") + std::string(p);
  return out;
}

bool apply_vehicle_preset(Scenario& s, std::string_view preset) {
  if (preset == "paper") {
    s.vehicle = VehicleParams{};
    s.actuators = Actuators{};
  } else if (preset == "crazyflie") {
    // Crazyflie 2.0 (RotorPy's crazyflie_params.py and the flightsim it grew from, after
    // Foerster 2015). The motor time constant is RotorPy's since 2026-03 (commit 2499cab, "more
    // realistic tau_m"), from Eschmann et al. 2024, arXiv:2404.07837.
    s.vehicle.mass = 0.03;
    s.vehicle.inertia = Vec3(1.43e-5, 1.43e-5, 2.89e-5);
    s.actuators = Actuators{.model = ActuatorModel::Rotors, .layout = RotorLayout::X, .arm = 0.046,
                            .k_thrust = 2.3e-8, .k_drag = 7.8e-11, .speed_min = 0.0, .speed_max = 2500.0,
                            .time_constant = 0.072};
  } else {
    return false;
  }
  s.vehicle_preset = std::string(preset);
  s.law_model = LawModel{};  // a model error was the old airframe's: the law knows the new one
  return true;
}

VehicleParams law_vehicle(const VehicleParams& truth, const LawModel& m) {
  VehicleParams v = truth;
  if (m.mass != 0.0) v.mass = m.mass;
  if (!m.inertia.isZero(0)) v.inertia = m.inertia;
  return v;
}

std::optional<std::string> law_model_problem(const LawModel& m) {
  if (!std::isfinite(m.mass) || m.mass < 0 || (m.mass != 0 && (m.mass < kMinVehicleValue || m.mass > kMaxVehicleValue)))
    return fmt::format("law_model.mass: must be a mass in [{}, {}] kg (or 0: the vehicle's), got {}",
                       kMinVehicleValue, kMaxVehicleValue, m.mass);
  if (!m.inertia.isZero(0))
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(m.inertia(i)) || m.inertia(i) < kMinVehicleValue || m.inertia(i) > kMaxVehicleValue)
        return fmt::format("law_model.inertia[{}]: must be in [{}, {}] kg m^2 (or all three 0: the vehicle's), got {}",
                           i, kMinVehicleValue, kMaxVehicleValue, m.inertia(i));
  return std::nullopt;
}

void choose_law(Scenario& s, LawKind law) {
  s.sim.law = law;
  s.gains = gains_for_law(law, s.gains, s.gains_given);
}

std::optional<std::string> task_problem(const Task& t) {
  if (!t.target.allFinite())
    return fmt::format("task.target must be finite, got [{}, {}, {}]", t.target.x(), t.target.y(), t.target.z());
  if (!std::isfinite(t.altitude)) return fmt::format("task.altitude must be finite, got {}", t.altitude);
  return std::nullopt;
}

void validate(const Scenario& s) {
  const auto bad = [](const std::string& m) { throw ConfigError(m); };
  if (!(s.vehicle.mass > 0) || !std::isfinite(s.vehicle.mass)) bad(fmt::format("vehicle.mass: must be positive, got {}", s.vehicle.mass));
  if (!(s.vehicle.gravity > 0) || !std::isfinite(s.vehicle.gravity)) bad(fmt::format("vehicle.gravity: must be positive, got {}", s.vehicle.gravity));
  for (int i = 0; i < 3; ++i)
    if (!(s.vehicle.inertia(i) > 0) || !std::isfinite(s.vehicle.inertia(i)))
      bad(fmt::format("vehicle.inertia[{}]: must be positive, got {}", i, s.vehicle.inertia(i)));
  // Far outside these, products such as m g / s3 or J Omega^2 overflow within a step.
  const auto in_range = [&](const std::string& key, double v) {
    if (v < kMinVehicleValue || v > kMaxVehicleValue)
      bad(fmt::format("{}: {} is outside the supported range [{}, {}]", key, v, kMinVehicleValue, kMaxVehicleValue));
  };
  in_range("vehicle.mass", s.vehicle.mass);
  in_range("vehicle.gravity", s.vehicle.gravity);
  for (int i = 0; i < 3; ++i) in_range(fmt::format("vehicle.inertia[{}]", i), s.vehicle.inertia(i));
  if (!(s.sim.dt > 0) || !std::isfinite(s.sim.dt)) bad(fmt::format("sim.dt: must be positive, got {}", s.sim.dt));
  if (s.sim.dt > 0.1) bad(fmt::format("sim.dt: {} s is too coarse for this model (at most 0.1)", s.sim.dt));
  if (!(s.sim.duration >= 0) || !std::isfinite(s.sim.duration)) bad(fmt::format("sim.duration: must be >= 0, got {}", s.sim.duration));
  if (s.sim.duration / s.sim.dt > 1e10) bad(fmt::format("sim.duration: {} s at dt = {} is more than 1e10 steps", s.sim.duration, s.sim.dt));
  if (!(s.sim.control_period >= 0) || !std::isfinite(s.sim.control_period))
    bad(fmt::format("sim.control_period: must be >= 0 (0: law at every RK stage), got {}", s.sim.control_period));
  if (s.sim.control_period > 0) {
    const double n = s.sim.control_period / s.sim.dt;
    if (n < 1 - 1e-9 || n > 1e9 || std::abs(n - std::round(n)) > 1e-9 * n)
      bad(fmt::format("sim.control_period: {} must be a whole number (1 to 1e9) of steps dt = {} "
                      "(it is {} steps)", s.sim.control_period, s.sim.dt, n));
  }
  if (auto p = gains_problem(s.gains, control_step(s.sim), s.sim.law)) bad(*p);
  if (auto p = task_problem(s.task)) bad(*p);
  if (auto p = disturbance_problem(s.disturbance, s.sim.dt)) bad(*p);
  if (auto p = actuators_problem(s.actuators, s.vehicle.mass * s.vehicle.gravity)) bad(*p);
  if (s.actuators.model == ActuatorModel::Rotors && s.actuators.time_constant > 0 &&
      s.actuators.time_constant < 2 * s.sim.dt)
    bad(fmt::format("actuators.time_constant: {} s is too short for dt = {} s: RK4 needs it at least 2 dt "
                    "(or 0: no lag)", s.actuators.time_constant, s.sim.dt));
  if (auto p = estimate_problem(s.estimate, s.sim.dt)) bad(*p);
  if (auto p = law_model_problem(s.law_model)) bad(*p);
  if (!(s.limits.min_abs_s3 >= 0 && s.limits.min_abs_s3 < 1)) bad(fmt::format("regularity.min_abs_s3: must be in [0, 1), got {}", s.limits.min_abs_s3));
  if (!(s.limits.min_rho >= 0) || !std::isfinite(s.limits.min_rho)) bad(fmt::format("regularity.min_rho: must be >= 0, got {}", s.limits.min_rho));
  if (!(s.limits.max_cond >= 1)) bad(fmt::format("regularity.max_cond: must be >= 1, got {}", s.limits.max_cond));
  const auto* orbit = std::get_if<OrbitPlacement>(&s.initial);
  if (orbit) {
    if (!(orbit->radius > 0)) bad(fmt::format("initial.orbit.radius: must be positive, got {}", orbit->radius));
    orbit_speed(s.vehicle, s.task);  // throws if the altitude is not above the target
  }
  // The run must start inside the regular set, with finite inputs.
  const char* what = orbit ? "initial.orbit" : "initial (position, velocity, quaternion, omega)";
  const State x = initial_state(s);
  if (!(x.p.allFinite() && x.v.allFinite() && x.q.coeffs().allFinite() && x.omega.allFinite()))
    bad(fmt::format("{}: gives a non-finite initial state (values too large?)", what));
  const KinematicState<double> k = to_kinematic(x);
  const Metrics m = evaluate_metrics(k, s.vehicle, s.task);
  if (const std::uint32_t flags = regularity_flags(m, s.limits))
    bad(fmt::format("{}: the initial state is outside the regular set: {}", what,
                    describe_regularity(flags, m, s.limits)));
  const Inputs u = compute_inputs(s.sim.law, k, {law_vehicle(s.vehicle, s.law_model), s.task, s.gains,
                                                  orbit_reference_through(x, s.task)});
  if (!(std::isfinite(u.f) && u.tau.allFinite()))
    bad(fmt::format("{}: the inputs of {} at the initial state are not finite (f = {}): the state is "
                    "singular for this law (lee-se3 right above the target, where the line of sight "
                    "is along the thrust), or the vehicle's magnitudes overflow", what,
                    law_name(s.sim.law), u.f));
}

}  // namespace sightline
