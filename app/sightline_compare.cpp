// sightline-compare: one scenario (or several) flown under several laws, side by side.
// Each run is a batch Simulation on this thread; the table is printed when all are done, with a
// progress line on stderr meanwhile.
// Exit: 0 ok (a law leaving the regular set is a result, not an error), 2 bad arguments or scenario.
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "app/sim_options.hpp"
#include "core/batch/comparison.hpp"

namespace {

using namespace sightline;

std::string seconds(double t) { return std::isfinite(t) ? fmt::format("{:.2f}", t) : "never"; }

std::string row(const RunSummary& r, bool markdown, bool rotors = false) {
  const std::string regular =
      r.stayed_regular ? "yes" : fmt::format("no, at {:.2f} s", r.duration);
  const std::vector<std::string> cells = {
      std::string(law_name(r.law)),          regular,
      fmt::format("{:.2e}", r.max_e_pt),     fmt::format("{:.2e}", r.rms_e_pt),
      fmt::format("{:.2e}", r.max_e_z),      fmt::format("{:.2e}", r.rms_e_z),
      seconds(r.settle_time),                fmt::format("{:.3f}", r.min_abs_s3),
      fmt::format("{:.3f}-{:.3f}", r.min_radius, r.max_radius),
      fmt::format("{:.3f}", r.peak_thrust),  fmt::format("{:.3f}", r.peak_torque)};
  std::vector<std::string> all = cells;
  if (rotors) all.push_back(fmt::format("{:.3f}", r.saturated_time));
  std::string out;
  for (const std::string& c : all) out += markdown ? "| " + c + " " : fmt::format("{:>14} ", c);
  return out + (markdown ? "|" : "");
}

std::string header(bool markdown, bool rotors = false) {
  std::vector<const char*> names = {"law", "regular", "max e_pt", "rms e_pt", "max e_z [m]", "rms e_z [m]",
                                    "t to 1e-6 [s]", "min |e3'b3|", "radius [m]", "peak f [N]", "peak |tau|"};
  if (rotors) names.push_back("saturated [s]");
  std::string out, rule;
  for (const char* n : names) {
    if (markdown) {
      out += "| ";
      for (const char* c = n; *c; ++c) out += *c == '|' ? std::string("\\|") : std::string(1, *c);  // a bare '|' ends the cell
      out += " ";
    } else {
      out += fmt::format("{:>14} ", n);
    }
    rule += "|---";
  }
  return markdown ? out + "|\n" + rule + "|" : out;
}

}  // namespace

namespace {
int compare(const std::vector<std::string>& scenarios, const std::vector<LawKind>& kinds, app::ScenarioOptions so,
            bool markdown, bool robustness);
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios;
  std::vector<std::string> laws;
  app::ScenarioOptions so;
  bool markdown = false, robustness = false;
  CLI::App app{
      "sightline-compare: fly one scenario under several laws and print a table of the task\n"
      "errors (max and RMS e_pt, e_z; the time after which both stay below 1e-6), the smallest\n"
      "|e3'b3|, the horizontal radius range, peak thrust and torque, and whether the run stayed\n"
      "regular. Gains not given by the scenario or a flag are each law's defaults.",
      "sightline-compare"};
  app.get_formatter()->column_width(34);
  app.footer(app::exit_status_help(app::kCompareExitCodes));
  app::add_scenario_options(app, so);
  app.remove_option(app.get_option("--law"));
  app.remove_option(app.get_option("--scenario"));
  app.add_option("--scenario", scenarios, "scenario(s) to fly: a built-in name or PATH.yaml (default: orbit)");
  app.add_option("--laws", laws, "laws to compare (default: all: " + law_list() + ")")->delimiter(',');
  app.add_flag("--markdown", markdown, "print Markdown tables (as in docs/cli.md)");
  app.add_flag("--robustness", robustness,
               "after each scenario's table, the same flights on a less ideal vehicle: the law seeing a noisy "
               "state, the Crazyflie preset (rotors, 72 ms motor lag), the law believing the mass 10 % high "
               "(with the time the rotors were saturated)");
  if (auto code = app::parse_or_exit(app, argc, argv)) return *code;
  if (scenarios.empty()) scenarios = {"orbit"};
  std::vector<LawKind> kinds;
  for (const std::string& l : laws) {
    const auto k = parse_law(l);
    if (!k) {
      std::cerr << fmt::format("sightline-compare: --laws: unknown law '{}' ({})\n", l, law_list());
      return app::kExitBadInput;
    }
    kinds.push_back(*k);
  }
  if (kinds.empty()) kinds.assign(std::begin(kAllLaws), std::end(kAllLaws));

  // A closed pipe (`| head`) makes a write fail with EPIPE (fmt::print throws), not SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return compare(scenarios, kinds, so, markdown, robustness);
  } catch (const std::system_error& e) {
    std::cerr << "sightline-compare: the table could not be written: " << e.what() << "\n";
    return app::kExitIoError;
  }
}

namespace {
int compare(const std::vector<std::string>& scenarios, const std::vector<LawKind>& kinds, app::ScenarioOptions so,
            bool markdown, bool robustness) {
  const bool tty = isatty(STDERR_FILENO);
  for (const std::string& name : scenarios) {
    Scenario base;
    try {
      so.scenario = name;
      base = app::resolve_scenario(so);  // flags apply to every scenario
    } catch (const std::exception& e) {
      std::cerr << "sightline-compare: " << e.what() << "\n";
      return app::kExitBadInput;
    }
    // One table: the scenario `flown` under every law; `variant` names a robustness variant.
    const auto table = [&](const Scenario& flown, const std::string& variant) -> bool {
      std::vector<RunSummary> rows;
      for (LawKind k : kinds) {
        try {
          rows.push_back(summarize_run(flown, k, -1, [&](double f) {
            if (tty)
              std::cerr << fmt::format("\r{}{} under {}: {:3.0f} %", name, variant.empty() ? "" : " (" + variant + ")",
                                       law_name(k), 100 * f)
                        << std::flush;
          }));
        } catch (const ConfigError& e) {  // e.g. a gain too stiff for this scenario's dt
          std::cerr << (tty ? "\n" : "") << "sightline-compare: " << law_name(k) << ": " << e.what() << "\n";
          return false;
        }
      }
      if (tty) std::cerr << "\r\033[K";
      const char* bold = markdown ? "**" : "";
      const bool rotors = !variant.empty();
      fmt::print("{}{}, {:g} s, dt {:g} s{}{}{}\n\n{}\n", bold, base.name, base.sim.duration, base.sim.dt,
                 base.disturbance.none() ? "" : ", wind " + describe_disturbance(base.disturbance),
                 variant.empty() ? "" : "; " + variant, bold, header(markdown, rotors));
      for (const RunSummary& r : rows) fmt::print("{}\n", row(r, markdown, rotors));
      std::fputs("\n", stdout);
      return true;
    };
    if (!table(base, "")) return app::kExitBadInput;
    if (robustness)
      for (Robustness r : kAllRobustness) {
        Scenario flown = robustness_variant(base, r);
        try {
          validate(flown);
        } catch (const ConfigError& e) {  // a wind or task this airframe cannot fly
          std::cerr << "sightline-compare: " << describe_robustness(r) << ": " << e.what() << "\n";
          return app::kExitBadInput;
        }
        if (!table(flown, describe_robustness(r))) return app::kExitBadInput;
      }
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "sightline-compare: the table could not be written: " << std::strerror(errno) << "\n";
    return app::kExitIoError;
  }
  return app::kExitOk;
}
}  // namespace
