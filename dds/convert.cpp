#include "dds/convert.hpp"

#include <algorithm>
#include <exception>

#include <fmt/format.h>

namespace sightline::net {
namespace {

wire::Vector3 vec(const Vec3& v) {
  wire::Vector3 w;
  w.x(v.x());
  w.y(v.y());
  w.z(v.z());
  return w;
}
Vec3 vec(const wire::Vector3& w) { return {w.x(), w.y(), w.z()}; }

wire::Gains gains(const Gains& g) {
  wire::Gains w;
  w.k_z(g.k_z);
  w.k_yaw(g.k_yaw);
  w.k_pitch(g.k_pitch);
  w.k_roll(g.k_roll);
  w.lambda_z(g.lambda_z);
  w.lambda_yaw(g.lambda_yaw);
  w.lambda_pitch(g.lambda_pitch);
  w.lambda_roll(g.lambda_roll);
  w.k_position(g.k_position);
  w.k_velocity(g.k_velocity);
  w.k_attitude(g.k_attitude);
  w.k_rate(g.k_rate);
  w.observer_bandwidth(g.observer_bandwidth);
  w.radius_bandwidth(g.radius_bandwidth);
  w.momentum_rate(g.momentum_rate);
  return w;
}
Gains gains(const wire::Gains& w) {
  return {w.k_z(),          w.k_yaw(),       w.k_pitch(),    w.k_roll(),
          w.lambda_z(),     w.lambda_yaw(),  w.lambda_pitch(), w.lambda_roll(),
          w.k_position(),   w.k_velocity(),  w.k_attitude(), w.k_rate(),
          w.observer_bandwidth(), w.radius_bandwidth(), w.momentum_rate()};
}

wire::Disturbance disturbance(const Disturbance& d) {
  wire::Disturbance w;
  w.wind(vec(d.wind));
  w.gust_amplitude(vec(d.gust_amplitude));
  w.gust_period(d.gust_period);
  return w;
}
Disturbance disturbance(const wire::Disturbance& w) {
  return {vec(w.wind()), vec(w.gust_amplitude()), w.gust_period()};
}

wire::Task task(const Task& t) {
  wire::Task w;
  w.target(vec(t.target));
  w.altitude(t.altitude);
  return w;
}
Task task(const wire::Task& w) { return {vec(w.target()), w.altitude()}; }

// One row per law, both directions read from it.
constexpr std::pair<LawKind, wire::ControlLaw> kLaws[] = {
    {LawKind::Vnhc, wire::LAW_VNHC},
    {LawKind::VnhcGeneric, wire::LAW_VNHC_GENERIC},
    {LawKind::VnhcLevel, wire::LAW_VNHC_LEVEL},
    {LawKind::VnhcLevelGeneric, wire::LAW_VNHC_LEVEL_GENERIC},
    {LawKind::VnhcAttract, wire::LAW_VNHC_ATTRACT},
    {LawKind::LeeSe3, wire::LAW_LEE_SE3},
    {LawKind::VnhcStation, wire::LAW_VNHC_STATION},
};
static_assert(std::size(kLaws) == std::size(kAllLaws));
wire::ControlLaw law(LawKind k) {
  for (const auto& [ours, theirs] : kLaws)
    if (ours == k) return theirs;
  return wire::LAW_VNHC;
}
std::optional<LawKind> law(wire::ControlLaw k) {
  for (const auto& [ours, theirs] : kLaws)
    if (theirs == k) return ours;
  return std::nullopt;
}

wire::RegularityLimits limits(const RegularityLimits& l) {
  wire::RegularityLimits w;
  w.min_abs_s3(l.min_abs_s3);
  w.min_rho(l.min_rho);
  w.max_cond(l.max_cond);
  return w;
}
RegularityLimits limits(const wire::RegularityLimits& w) { return {w.min_abs_s3(), w.min_rho(), w.max_cond()}; }

wire::SampleKind kind(SampleKind k) {
  switch (k) {
    case SampleKind::Start: return wire::SAMPLE_START;
    case SampleKind::Step: return wire::SAMPLE_STEP;
    case SampleKind::Update: return wire::SAMPLE_UPDATE;
  }
  return wire::SAMPLE_UPDATE;
}
std::optional<SampleKind> kind(wire::SampleKind k) {
  switch (k) {
    case wire::SAMPLE_START: return SampleKind::Start;
    case wire::SAMPLE_STEP: return SampleKind::Step;
    case wire::SAMPLE_UPDATE: return SampleKind::Update;
  }
  return std::nullopt;
}

constexpr std::pair<ActuatorModel, wire::ActuatorModel> kActuatorModels[] = {
    {ActuatorModel::Ideal, wire::ACTUATORS_IDEAL}, {ActuatorModel::Rotors, wire::ACTUATORS_ROTORS}};
constexpr std::pair<RotorLayout, wire::RotorLayout> kLayouts[] = {{RotorLayout::X, wire::ROTORS_X},
                                                                   {RotorLayout::Plus, wire::ROTORS_PLUS}};
template <class Ours, class Theirs, std::size_t N>
Theirs to_theirs(const std::pair<Ours, Theirs> (&table)[N], Ours k) {
  for (const auto& [ours, theirs] : table)
    if (ours == k) return theirs;
  return table[0].second;
}
template <class Ours, class Theirs, std::size_t N>
std::optional<Ours> to_ours(const std::pair<Ours, Theirs> (&table)[N], Theirs k) {
  for (const auto& [ours, theirs] : table)
    if (theirs == k) return ours;
  return std::nullopt;
}

wire::Actuators actuators(const Actuators& a) {
  wire::Actuators w;
  w.model(to_theirs(kActuatorModels, a.model));
  w.layout(to_theirs(kLayouts, a.layout));
  w.arm(a.arm);
  w.k_thrust(a.k_thrust);
  w.k_drag(a.k_drag);
  w.speed_min(a.speed_min);
  w.speed_max(a.speed_max);
  w.time_constant(a.time_constant);
  return w;
}
// nullopt (and the problem) for an enumerator this build does not know.
std::optional<Actuators> actuators(const wire::Actuators& w, std::string* problem) {
  const auto model = to_ours(kActuatorModels, w.model());
  const auto layout = to_ours(kLayouts, w.layout());
  if (!model || !layout) {
    *problem = !model ? fmt::format("unknown actuator model {}", static_cast<std::uint32_t>(w.model()))
                      : fmt::format("unknown rotor layout {}", static_cast<std::uint32_t>(w.layout()));
    return std::nullopt;
  }
  return Actuators{*model, *layout, w.arm(), w.k_thrust(), w.k_drag(), w.speed_min(), w.speed_max(), w.time_constant()};
}

wire::Estimate estimate(const EstimateModel& e) {
  wire::Estimate w;
  w.seed(e.seed);
  w.position_noise(e.position_noise);
  w.velocity_noise(e.velocity_noise);
  w.attitude_noise(e.attitude_noise);
  w.rate_noise(e.rate_noise);
  w.gyro_bias(vec(e.gyro_bias));
  w.delay(e.delay);
  return w;
}
EstimateModel estimate(const wire::Estimate& w) {
  return {w.seed(), w.position_noise(), w.velocity_noise(), w.attitude_noise(), w.rate_noise(),
          vec(w.gyro_bias()), w.delay()};
}

wire::LawModel law_model(double mass, const Vec3& inertia) {
  wire::LawModel w;
  w.mass(mass);
  w.inertia(vec(inertia));
  return w;
}

wire::Quaternion quat(const Quat& q) {
  wire::Quaternion w;
  w.w(q.w());
  w.x(q.x());
  w.y(q.y());
  w.z(q.z());
  return w;
}
// Not normalized: the values are the sender's, bit for bit (CSV rows compare exactly).
Quat quat(const wire::Quaternion& w) { return Quat(w.w(), w.x(), w.y(), w.z()); }

std::string_view preset_named(const std::string& name) {
  for (std::string_view p : kVehiclePresets)
    if (p == name) return p;
  return "";
}

}  // namespace

std::string clip_for_wire(const std::string& s) {
  if (s.size() <= kMaxWireString) return s;
  std::size_t n = kMaxWireString - 3;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;  // not inside a UTF-8 character
  return s.substr(0, n) + "...";
}

void to_wire(const Sample& s, wire::VehicleState& w) {
  w.seq(s.seq);
  w.t(s.t);
  w.position(vec(s.x.p));
  w.velocity(vec(s.x.v));
  w.attitude(quat(s.x.q));
  w.body_rates(vec(s.x.omega));
  w.thrust(s.u.f);
  w.torque(vec(s.u.tau));
  w.e_pt(s.m.e_pt);
  w.e_z(s.m.e_z);
  w.mu_z(s.m.mu_z);
  w.mu_yaw(s.m.mu_yaw);
  w.mu_pitch(s.m.mu_pitch);
  w.rho(s.m.rho);
  w.s3(s.m.s3);
  w.cond(s.m.cond);
  w.regularity(s.regularity);
  w.law(law(s.law));
  w.gains(gains(s.gains));
  w.task(task(s.task));
  w.kind(kind(s.kind));
  w.limits(limits(s.limits));
  w.paused(s.paused);
  w.speed(s.speed);
  w.last_command_id(s.last_command_id);
  w.stamp_ns(s.stamp_ns);
  w.real_time_factor(s.real_time_factor);
  w.lateness_p99(s.lateness_p99);
  w.disturbance(disturbance(s.disturbance));
  w.wind_estimate(vec(s.wind_estimate));
  w.law_limits(s.law_limits);
  static_assert(kMaxLawState == 16, "idl/sightline.idl bounds VehicleState.law_state to 16 values");
  const int n = law_spec(s.law).state_size;
  w.law_state().assign(s.law_state.data(), s.law_state.data() + n);  // capacity kept: no allocation
  for (int i = 0; i < 4; ++i) w.rotor_thrust()[std::size_t(i)] = s.rotor_thrust(i);
  w.saturated(s.saturated);
  w.seen_position(vec(s.seen.p));
  w.seen_attitude(quat(s.seen.q));
  w.vehicle_preset().assign(s.vehicle_preset.begin(), s.vehicle_preset.end());  // short: no allocation
  w.vehicle_mass(s.vehicle.mass);
  w.vehicle_inertia(vec(s.vehicle.inertia));
  w.actuators(actuators(s.actuators));
  w.estimate(estimate(s.estimate));
  w.law_model(law_model(s.law_mass, s.law_inertia));
}

std::optional<Sample> from_wire(const wire::VehicleState& w, std::string* problem) {
  const std::optional<LawKind> l = law(w.law());
  const std::optional<SampleKind> k = kind(w.kind());
  if (!l || !k) {
    *problem = !l ? fmt::format("unknown law {}", static_cast<std::uint32_t>(w.law()))
                  : fmt::format("unknown sample kind {}", static_cast<std::uint32_t>(w.kind()));
    return std::nullopt;
  }
  const std::optional<Actuators> a = actuators(w.actuators(), problem);
  if (!a) return std::nullopt;
  Sample s;
  s.seq = w.seq();
  s.t = w.t();
  s.x.p = vec(w.position());
  s.x.v = vec(w.velocity());
  s.x.q = quat(w.attitude());
  s.x.omega = vec(w.body_rates());
  s.u.f = w.thrust();
  s.u.tau = vec(w.torque());
  s.m.e_pt = w.e_pt();
  s.m.e_z = w.e_z();
  s.m.mu_z = w.mu_z();
  s.m.mu_yaw = w.mu_yaw();
  s.m.mu_pitch = w.mu_pitch();
  s.m.rho = w.rho();
  s.m.s3 = w.s3();
  s.m.cond = w.cond();
  s.regularity = w.regularity();
  s.law = *l;
  s.gains = gains(w.gains());
  s.task = task(w.task());
  s.kind = *k;
  s.limits = limits(w.limits());
  s.paused = w.paused();
  s.speed = w.speed();
  s.last_command_id = w.last_command_id();
  s.stamp_ns = w.stamp_ns();
  s.real_time_factor = w.real_time_factor();
  s.lateness_p99 = w.lateness_p99();
  s.disturbance = disturbance(w.disturbance());
  s.wind_estimate = vec(w.wind_estimate());
  s.law_limits = w.law_limits();
  const std::size_t n = std::min<std::size_t>(w.law_state().size(), kMaxLawState);
  for (std::size_t i = 0; i < n; ++i) s.law_state(Eigen::Index(i)) = w.law_state()[i];
  for (int i = 0; i < 4; ++i) s.rotor_thrust(i) = w.rotor_thrust()[std::size_t(i)];
  s.saturated = w.saturated();
  s.seen.p = vec(w.seen_position());
  s.seen.q = quat(w.seen_attitude());
  s.vehicle_preset = preset_named(w.vehicle_preset());
  s.vehicle.mass = w.vehicle_mass();
  s.vehicle.inertia = vec(w.vehicle_inertia());
  s.actuators = *a;
  s.estimate = estimate(w.estimate());
  s.law_mass = w.law_model().mass();
  s.law_inertia = vec(w.law_model().inertia());
  return s;
}

std::optional<std::string> wire_problem(const CommandBody& body, const std::string& target_vehicle) {
  if (target_vehicle.size() > kMaxWireString)
    return fmt::format("vehicle id is {} characters long; at most {} travel over DDS", target_vehicle.size(), kMaxWireString);
  if (std::holds_alternative<ResetScenario>(body))
    return "reset: an in-process scenario does not travel over DDS; name a built-in or a YAML file on the sim's side";
  if (const auto* v = std::get_if<SetVehiclePreset>(&body); v && v->preset.size() > kMaxWireString)
    return fmt::format("set-vehicle: preset name is {} characters long; at most {} travel over DDS", v->preset.size(), kMaxWireString);
  if (const auto* r = std::get_if<ResetNamed>(&body); r && r->name.size() > kMaxWireString)
    return fmt::format("reset: scenario name is {} characters long; at most {} travel over DDS", r->name.size(), kMaxWireString);
  return std::nullopt;
}

wire::Command to_wire(const CommandBody& body, std::uint64_t id, const std::string& target_vehicle) {
  wire::Command c;
  c.command_id(id);
  c.target_vehicle(target_vehicle);
  struct Visitor {
    wire::Command& c;
    void operator()(const SetGains& b) {
      c.kind(wire::CMD_SET_GAINS);
      c.gains(gains(b.gains));
    }
    void operator()(const SetTask& b) {
      c.kind(wire::CMD_SET_TASK);
      c.task(task(b.task));
    }
    void operator()(const ResetScenario&) {}  // does not travel (wire_problem)
    void operator()(const ResetNamed& b) {
      c.kind(wire::CMD_RESET_SCENARIO);
      c.scenario(b.name);
    }
    void operator()(const SetLaw& b) {
      c.kind(wire::CMD_SET_LAW);
      c.law(law(b.law));
    }
    void operator()(const Pause&) { c.kind(wire::CMD_PAUSE); }
    void operator()(const Resume&) { c.kind(wire::CMD_RESUME); }
    void operator()(const StepOnce& b) {
      c.kind(wire::CMD_STEP);
      c.step_count(b.count);
    }
    void operator()(const SetSpeed& b) {
      c.kind(wire::CMD_SPEED);
      c.speed(b.speed);
    }
    void operator()(const ApplyKick& b) {
      c.kind(wire::CMD_KICK);
      c.kick_delta_v(vec(b.kick.delta_v));
      c.kick_delta_angle(vec(b.kick.delta_angle));
    }
    void operator()(const SetDisturbance& b) {
      c.kind(wire::CMD_SET_DISTURBANCE);
      c.disturbance(disturbance(b.disturbance));
    }
    void operator()(const SetActuators& b) {
      c.kind(wire::CMD_SET_ACTUATORS);
      c.actuators(actuators(b.actuators));
    }
    void operator()(const SetEstimate& b) {
      c.kind(wire::CMD_SET_ESTIMATE);
      c.estimate(estimate(b.estimate));
    }
    void operator()(const SetLawModel& b) {
      c.kind(wire::CMD_SET_LAW_MODEL);
      c.law_model(law_model(b.model.mass, b.model.inertia));
    }
    void operator()(const SetVehiclePreset& b) {
      c.kind(wire::CMD_SET_VEHICLE);
      c.vehicle_preset(b.preset);
    }
  };
  std::visit(Visitor{c}, body);
  return c;
}

std::optional<CommandBody> from_wire(const wire::Command& c, std::string* problem) {
  switch (c.kind()) {
    case wire::CMD_SET_GAINS: return SetGains{gains(c.gains())};
    case wire::CMD_SET_TASK: return SetTask{task(c.task())};
    case wire::CMD_RESET_SCENARIO: return ResetNamed{c.scenario()};
    case wire::CMD_PAUSE: return Pause{};
    case wire::CMD_RESUME: return Resume{};
    case wire::CMD_STEP: return StepOnce{c.step_count()};
    case wire::CMD_SPEED: return SetSpeed{c.speed()};
    case wire::CMD_SET_LAW: {
      if (auto l = law(c.law())) return SetLaw{*l};
      *problem = fmt::format("set-law: unknown law {}", static_cast<std::uint32_t>(c.law()));
      return std::nullopt;
    }
    case wire::CMD_KICK: return ApplyKick{Kick{vec(c.kick_delta_v()), vec(c.kick_delta_angle())}};
    case wire::CMD_SET_DISTURBANCE: return SetDisturbance{disturbance(c.disturbance())};
    case wire::CMD_SET_ACTUATORS: {
      if (auto a = actuators(c.actuators(), problem)) return SetActuators{*a};
      *problem = "set-actuators: " + *problem;
      return std::nullopt;
    }
    case wire::CMD_SET_ESTIMATE: return SetEstimate{estimate(c.estimate())};
    case wire::CMD_SET_LAW_MODEL: return SetLawModel{LawModel{c.law_model().mass(), vec(c.law_model().inertia())}};
    case wire::CMD_SET_VEHICLE: return SetVehiclePreset{c.vehicle_preset()};
  }
  *problem = fmt::format("unknown command kind {}", static_cast<std::uint32_t>(c.kind()));
  return std::nullopt;
}

}  // namespace sightline::net
