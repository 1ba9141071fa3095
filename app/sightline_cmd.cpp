// sightline-cmd: sends one command to a Sightline sim over DDS, waits for its acknowledgement
// and prints it.
//   sightline-cmd [--domain N] [--vehicle ID] [--timeout S] SUBCOMMAND
//     gains [--k-z K] [--k-roll K] [--lambda-z L] ... omitted gains keep the value the sim last
//                                                 published (read from sightline/state)
//     task [--altitude Z] [--target X,Y,Z]        same for the omitted half of the task
//     disturbance [--wind X,Y,Z] [--gust X,Y,Z] [--gust-period S]   same for the omitted parts
//     actuators [--model ideal|rotors] [--time-constant S] ...   same for the omitted settings
//     estimate [--position-noise M] [--delay S] ...                same
//     law-model [--mass KG] [--inertia J1,J2,J3]                   same (0: the vehicle's own)
//     vehicle PRESET (paper | crazyflie: restarts the run on that airframe)
//     reset SCENARIO | pause | resume | step [N] | speed X | law NAME | kick ...
// Exit: 0 accepted, 4 refused (the reason is printed), 5 no acknowledgement (or, for a partial
// gains/task/disturbance, no state to fill it from) within --timeout, 2 bad arguments.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "app/sim_options.hpp"
#include "dds/remote_vehicle.hpp"
#include "app/shutdown.hpp"

int main(int argc, char** argv) {
  using namespace sightline;
  CLI::App app{"sightline-cmd: send one command to a Sightline sim over DDS and print its acknowledgement"};
  app.footer(app::exit_status_help(app::kCmdExitCodes));
  app.require_subcommand(1, 1);
  net::DdsOptions dds;
  double timeout = 5.0;
  app::add_dds_flags(app, dds, "vehicle_id of the sim to command");
  app.add_option("--timeout", timeout, "seconds to wait for the acknowledgement")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  std::array<std::optional<double>, kGainCount> gain_values;
  std::optional<double> altitude, gust_period;
  std::vector<double> wind_force, gust;
  std::vector<double> target;
  std::string scenario, law;
  std::uint32_t steps = 1;
  double speed = 1.0;
  auto* gains = app.add_subcommand("gains", "set gains (omitted ones: keep current); docs/laws.md says which law uses which");
  for (int i = 0; i < kGainCount; ++i)
    gains->add_option(cli_flag(kGainSpecs[i]), gain_values[i], app::gain_help(kGainSpecs[i]));
  auto* wind = app.add_subcommand("disturbance", "set the force the law does not see (omitted parts: keep current)");
  wind->add_option("--wind", wind_force, "constant wind force X,Y,Z [N] (world)")->delimiter(',')->expected(3);
  wind->add_option("--gust", gust, "gust amplitude X,Y,Z [N]: adds gust * sin(2 pi t / T)")->delimiter(',')->expected(3);
  wind->add_option("--gust-period", gust_period, "gust period T [s], at least 10 dt");
  auto* task = app.add_subcommand("task", "set the pointing-altitude task (omitted half: keep current)");
  task->add_option("--altitude", altitude, "altitude z0 [m]");
  task->add_option("--target", target, "target position X,Y,Z [m] (world)")->delimiter(',')->expected(3);
  auto* reset = app.add_subcommand("reset", "reset to a scenario (built-in name, or a YAML file in the sim's directory)");
  reset->add_option("scenario", scenario, builtin_scenario_list() + " | FILE.yaml (relative to the sim's directory)")
      ->required();
  auto* pause = app.add_subcommand("pause", "pause the sim");
  auto* resume = app.add_subcommand("resume", "resume the sim");
  auto* step = app.add_subcommand("step", "while paused: advance N steps");
  step->add_option("count", steps, "number of steps")->capture_default_str();
  auto* speedc = app.add_subcommand("speed", "set the real-time multiplier");
  speedc->add_option("factor", speed, "speed multiplier")->required();
  auto* lawc = app.add_subcommand("law", "switch the control law");
  lawc->add_option("name", law, law_list())->required();
  std::vector<double> kick_dv, kick_angle;
  auto* kick = app.add_subcommand("kick", "perturb the flying vehicle off the manifold (watch the residuals recover)");
  kick->add_option("--dv", kick_dv, "velocity change DX,DY,DZ [m/s] (world)")->delimiter(',')->expected(3);
  kick->add_option("--angle", kick_angle, "attitude nudge: rotation vector RX,RY,RZ [rad] (body)")
      ->delimiter(',')
      ->expected(3);
  // A real vehicle.
  std::optional<std::string> act_model, act_layout;
  std::optional<double> act_arm, act_k_thrust, act_k_drag, act_speed_min, act_speed_max, act_tau;
  auto* act = app.add_subcommand("actuators", "set the rotors (omitted settings: keep current); docs/formats.md, 'Scenario files'");
  act->add_option("--model", act_model, "ideal (the command is delivered exactly) | rotors");
  act->add_option("--layout", act_layout, "x | plus");
  act->add_option("--arm", act_arm, "centre to rotor axis [m], > 0");
  act->add_option("--k-thrust", act_k_thrust, "rotor thrust k w^2 [N/(rad/s)^2], > 0");
  act->add_option("--k-drag", act_k_drag, "rotor drag torque k w^2 [N m/(rad/s)^2], > 0");
  act->add_option("--speed-min", act_speed_min, "rotor speed floor [rad/s], >= 0");
  act->add_option("--speed-max", act_speed_max, "rotor speed limit [rad/s]; four rotors at it must lift m g");
  act->add_option("--time-constant", act_tau, "first-order motor lag [s]; 0: none, else >= 2 dt");
  std::optional<std::uint64_t> est_seed;
  std::optional<double> est_p, est_v, est_att, est_rate, est_delay;
  std::vector<double> est_bias;
  auto* est = app.add_subcommand("estimate", "set what the law sees: noise, gyro bias, delay (omitted: keep current)");
  est->add_option("--seed", est_seed, "noise seed (the same seed gives the same run)");
  est->add_option("--position-noise", est_p, "standard deviation per axis [m], >= 0");
  est->add_option("--velocity-noise", est_v, "[m/s], >= 0");
  est->add_option("--attitude-noise", est_att, "per axis of a small body rotation [rad], 0 to 0.5");
  est->add_option("--rate-noise", est_rate, "body rates [rad/s], >= 0");
  est->add_option("--gyro-bias", est_bias, "added to the body rates X,Y,Z [rad/s]")->delimiter(',')->expected(3);
  est->add_option("--delay", est_delay, "[s], a whole number of steps dt");
  std::optional<double> model_mass;
  std::vector<double> model_inertia;
  auto* model = app.add_subcommand("law-model", "set what the law believes the vehicle is (omitted: keep current)");
  model->add_option("--mass", model_mass, "[kg]; 0: the vehicle's own");
  model->add_option("--inertia", model_inertia, "J1,J2,J3 [kg m^2]; 0,0,0: the vehicle's own")->delimiter(',')->expected(3);
  std::string preset;
  auto* vehicle = app.add_subcommand("vehicle", "fly another airframe (restarts the run; law and gains kept)");
  vehicle->add_option("preset", preset, vehicle_preset_list())->required();
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
  if (const std::string p = net::prepare_security(dds); !p.empty()) {
    std::cerr << "sightline-cmd: " << p << "\n";
    return app::kExitBadInput;
  }

  const auto given_gains = std::count_if(gain_values.begin(), gain_values.end(), [](const auto& v) { return v.has_value(); });
  if (*gains && given_gains == 0) {
    std::cerr << "sightline-cmd: gains: give at least one gain (--k-z, --k-roll, --lambda-z, --k-position, ...)\n";
    return app::kExitBadInput;
  }
  if (*wind && wind_force.empty() && gust.empty() && !gust_period) {
    std::cerr << "sightline-cmd: disturbance: give --wind, --gust and/or --gust-period\n";
    return app::kExitBadInput;
  }
  if (*task && !altitude && target.empty()) {
    std::cerr << "sightline-cmd: task: give --altitude and/or --target\n";
    return app::kExitBadInput;
  }
  if (*kick && kick_dv.empty() && kick_angle.empty()) {
    std::cerr << "sightline-cmd: kick: give --dv and/or --angle\n";
    return app::kExitBadInput;
  }
  if (*act && !act_model && !act_layout && !act_arm && !act_k_thrust && !act_k_drag && !act_speed_min &&
      !act_speed_max && !act_tau) {
    std::cerr << "sightline-cmd: actuators: give at least one setting (--model, --time-constant, ...)\n";
    return app::kExitBadInput;
  }
  std::optional<ActuatorModel> model_kind;
  std::optional<RotorLayout> layout_kind;
  if (act_model && !(model_kind = parse_actuator_model(*act_model))) {
    std::cerr << fmt::format("sightline-cmd: actuators: --model: unknown model '{}' (ideal, rotors)\n", *act_model);
    return app::kExitBadInput;
  }
  if (act_layout && !(layout_kind = parse_layout(*act_layout))) {
    std::cerr << fmt::format("sightline-cmd: actuators: --layout: unknown layout '{}' (x, plus)\n", *act_layout);
    return app::kExitBadInput;
  }
  if (*est && !est_seed && !est_p && !est_v && !est_att && !est_rate && est_bias.empty() && !est_delay) {
    std::cerr << "sightline-cmd: estimate: give at least one setting (--position-noise, --delay, ...)\n";
    return app::kExitBadInput;
  }
  if (*model && !model_mass && model_inertia.empty()) {
    std::cerr << "sightline-cmd: law-model: give --mass and/or --inertia\n";
    return app::kExitBadInput;
  }
  std::optional<LawKind> law_kind;
  if (*lawc && !(law_kind = parse_law(law))) {
    std::cerr << fmt::format("sightline-cmd: law: unknown law '{}' ({})\n", law, law_list());
    return app::kExitBadInput;
  }

  app::install_shutdown_signals();
  const auto wait = std::chrono::milliseconds(std::llround(timeout * 1000));
  try {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    const auto remaining = [&] {
      return std::max(std::chrono::milliseconds(1), std::chrono::duration_cast<std::chrono::milliseconds>(
                                                         deadline - std::chrono::steady_clock::now()));
    };
    // Waits for the sim's command reader and ack writer (starting over with a fresh
    // participant every 1.5 s if discovery stalls, see docs/dds.md "Known issues").
    net::RemoteVehicle remote(dds);
    remote.wait_command_channel(remaining());
    CommandBody body;
    const bool partial = (*gains && given_gains < kGainCount) || (*task && (!altitude || target.empty())) ||
                         (*wind && (wind_force.empty() || gust.empty() || !gust_period)) || *act || *est ||
                         (*model && (!model_mass || model_inertia.empty()));
    std::optional<Sample> current;
    if (partial && !(current = remote.settled_latest(remaining()))) {
      std::cerr << fmt::format(
          "sightline-cmd: no state from '{}' on domain {} within {} s to fill the omitted values; "
          "give all of them\n",
          dds.vehicle_id, dds.domain, timeout);
      return app::kExitNoAck;
    }
    if (*gains) {
      Gains g = current ? current->gains : Gains{};
      for (int i = 0; i < kGainCount; ++i)
        if (gain_values[i]) g.*kGainSpecs[i].field = *gain_values[i];
      body = SetGains{g};
    } else if (*wind) {
      Disturbance d = current ? current->disturbance : Disturbance{};
      if (!wind_force.empty()) d.wind = Vec3(wind_force[0], wind_force[1], wind_force[2]);
      if (!gust.empty()) d.gust_amplitude = Vec3(gust[0], gust[1], gust[2]);
      if (gust_period) d.gust_period = *gust_period;
      body = SetDisturbance{d};
    } else if (*task) {
      Task t = current ? current->task : Task{};
      if (altitude) t.altitude = *altitude;
      if (!target.empty()) t.target = Vec3(target[0], target[1], target[2]);
      body = SetTask{t};
    } else if (*act) {
      Actuators a = current->actuators;
      if (model_kind) a.model = *model_kind;
      if (layout_kind) a.layout = *layout_kind;
      for (const auto& [given, field] : {std::pair{&act_arm, &a.arm}, {&act_k_thrust, &a.k_thrust},
                                         {&act_k_drag, &a.k_drag}, {&act_speed_min, &a.speed_min},
                                         {&act_speed_max, &a.speed_max}, {&act_tau, &a.time_constant}})
        if (*given) *field = **given;
      body = SetActuators{a};
    } else if (*est) {
      EstimateModel e = current->estimate;
      if (est_seed) e.seed = *est_seed;
      for (const auto& [given, field] : {std::pair{&est_p, &e.position_noise}, {&est_v, &e.velocity_noise},
                                         {&est_att, &e.attitude_noise}, {&est_rate, &e.rate_noise},
                                         {&est_delay, &e.delay}})
        if (*given) *field = **given;
      if (!est_bias.empty()) e.gyro_bias = Vec3(est_bias[0], est_bias[1], est_bias[2]);
      body = SetEstimate{e};
    } else if (*model) {
      LawModel m;  // the omitted half: what the law believes now (0 where that is the truth)
      if (current) {
        m.mass = current->law_mass == current->vehicle.mass ? 0.0 : current->law_mass;
        m.inertia = current->law_inertia == current->vehicle.inertia ? Vec3::Zero() : current->law_inertia;
      }
      if (model_mass) m.mass = *model_mass;
      if (!model_inertia.empty()) m.inertia = Vec3(model_inertia[0], model_inertia[1], model_inertia[2]);
      body = SetLawModel{m};
    } else if (*vehicle) {
      body = SetVehiclePreset{preset};
    } else if (*reset) {
      body = ResetNamed{scenario};  // the sim resolves the name
    } else if (*pause) {
      body = Pause{};
    } else if (*resume) {
      body = Resume{};
    } else if (*step) {
      body = StepOnce{steps};
    } else if (*speedc) {
      body = SetSpeed{speed};
    } else if (*lawc) {
      body = SetLaw{*law_kind};
    } else if (*kick) {
      Kick k;
      if (!kick_dv.empty()) k.delta_v = Vec3(kick_dv[0], kick_dv[1], kick_dv[2]);
      if (!kick_angle.empty()) k.delta_angle = Vec3(kick_angle[0], kick_angle[1], kick_angle[2]);
      body = ApplyKick{k};
    }

    const std::optional<CommandAck> ack = remote.send_and_wait(body, remaining());
    if (!ack) {
      std::cerr << fmt::format("sightline-cmd: {}: no acknowledgement from '{}' on domain {} within {} s\n",
                               command_name(body), dds.vehicle_id, dds.domain, timeout);
      return app::kExitNoAck;
    }
    if (ack->accepted) {
      fmt::print("accepted: {} (command {})\n", command_name(body), ack->id);
      return app::kExitOk;
    }
    fmt::print("refused: {} (command {}): {}\n", command_name(body), ack->id, ack->reason);
    return app::kExitRefused;
  } catch (const std::exception& e) {
    std::cerr << "sightline-cmd: " << e.what() << "\n";
    return app::kExitIoError;
  }
}
