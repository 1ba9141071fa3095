// sightline-sim as a user runs it: exit codes, messages, and the CSV contract.
#include <gtest/gtest.h>

#include <cctype>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/run/csv.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

fs::path temp_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("sightline-cli-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// Removes this process's temporary folder when the tests are done (none is left behind).
struct TempDirCleanup : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
  }
};
[[maybe_unused]] auto* const cleanup = ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

Result run(const std::string& binary, const std::string& args) {
  const fs::path out = temp_dir() / "stdout", err = temp_dir() / "stderr";
  const std::string cmd = binary + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

Result run_sim(const std::string& args) { return run(SIGHTLINE_SIM_BIN, args); }

std::vector<std::vector<double>> read_csv(const fs::path& p, std::string* header = nullptr) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  if (header) *header = line;
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

TEST(SimCli, OrbitCsvFollowsTheContract) {
  const fs::path csv = temp_dir() / "orbit.csv";
  const Result r = run_sim("--duration 1 --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::string header;
  const auto rows = read_csv(csv, &header);
  // DESIGN.md's literal, not the code's constant.
  EXPECT_EQ(header, "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,f,tau1,tau2,tau3,e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3,wind_est_x,wind_est_y,wind_est_z,rotor1,rotor2,rotor3,rotor4,saturated");
  ASSERT_EQ(rows.size(), 1001u);
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 33u);
    for (double v : row) ASSERT_TRUE(std::isfinite(v));
  }
  EXPECT_EQ(rows.front()[0], 0.0);
  EXPECT_DOUBLE_EQ(rows.back()[0], 1.0);
  EXPECT_NEAR(rows.front()[3], 0.58, 1e-15);  // z
  EXPECT_LT(rows.back()[18], 1e-10);          // e_pt
  EXPECT_NE(r.out.find("max e_pt"), std::string::npos) << "summary: " << r.out;
}

TEST(SimCli, CsvEveryKeepsFirstAndLastRow) {
  const fs::path csv = temp_dir() / "every.csv";
  const Result r = run_sim("--duration 0.105 --csv-every 10 -q --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 12u);  // t = 0, 0.01, ..., 0.1 and the final 0.105
  EXPECT_NEAR(rows[1][0], 0.01, 1e-15);
  EXPECT_NEAR(rows.back()[0], 0.105, 1e-15);
}

TEST(SimCli, CsvToStdoutKeepsTheSummaryOnStderr) {
  const Result r = run_sim("--duration 0.01 --csv -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, sightline::kCsvHeader.size()), sightline::kCsvHeader);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 12);
  EXPECT_NE(r.err.find("max e_pt"), std::string::npos);
}

TEST(SimCli, GenericLawGivesTheSameRowsToRoundOff) {
  const fs::path a = temp_dir() / "a.csv", b = temp_dir() / "b.csv";
  ASSERT_EQ(run_sim("--scenario vertical-kick --k-z 5 --k-yaw 1 --duration 1 -q --csv " + a.string()).code, 0);
  ASSERT_EQ(run_sim("--scenario vertical-kick --k-z 5 --k-yaw 1 --duration 1 -q --law vnhc-generic --csv " + b.string()).code, 0);
  const auto ra = read_csv(a), rb = read_csv(b);
  ASSERT_EQ(ra.size(), rb.size());
  double worst = 0;
  for (std::size_t i = 0; i < ra.size(); ++i)
    for (std::size_t j = 0; j < 18; ++j) worst = std::max(worst, std::abs(ra[i][j] - rb[i][j]));
  EXPECT_LT(worst, 1e-9);
}

TEST(SimCli, LeavingTheRegularSetExits3WithACompleteCsv) {
  const fs::path csv = temp_dir() / "collision.csv";
  const Result r = run_sim(std::string("--scenario ") + SIGHTLINE_SOURCE_DIR + "/scenarios/collision.yaml -q --csv " + csv.string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("rho"), std::string::npos) << r.err;
  const auto rows = read_csv(csv);
  ASSERT_GT(rows.size(), 900u);
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 33u);
    for (double v : row) ASSERT_TRUE(std::isfinite(v));
  }
  // Rows are contiguous steps up to the violation, which is the last row.
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_NEAR(rows[i][0] - rows[i - 1][0], 1e-3, 1e-12);
  EXPECT_LT(rows.back()[23], 0.05);
  EXPECT_GE(rows[rows.size() - 2][23], 0.05);
}

struct BadArgs {
  const char* args;
  const char* must_mention;
};

class SimCliBadArgs : public ::testing::TestWithParam<BadArgs> {};

TEST_P(SimCliBadArgs, Exit2NamingTheProblem) {
  const Result r = run_sim(GetParam().args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().must_mention), std::string::npos) << "stderr: " << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimCliBadArgs,
    ::testing::Values(BadArgs{"--dt 0", "sim.dt"}, BadArgs{"--dt -1", "-1"}, BadArgs{"--dt abc", "--dt"},
                      BadArgs{"--dt nan", "--dt"}, BadArgs{"--duration -5", "sim.duration"},
                      BadArgs{"--k-z -1", "k_z"}, BadArgs{"--k-yaw inf", "--k-yaw"},
                      BadArgs{"--k-pitch 1e6", "too stiff"}, BadArgs{"--law pid", "pid"},
                      BadArgs{"--scenario nowhere", "nowhere"}, BadArgs{"--scenario /no/such.yaml", "/no/such.yaml"},
                      BadArgs{"--csv-every 0", "--csv-every"}, BadArgs{"--bogus", "--bogus"},
                      BadArgs{"--csv /no/such/dir/x.csv", "/no/such/dir/x.csv"},
                      BadArgs{"--control-period 0.00001", "control_period"},
                      BadArgs{"--control-period 0.0015", "whole number"},
                      BadArgs{"--realtime --speed nan", "--speed"},
                      BadArgs{"--k-z 500 --control-period 0.05", "too stiff"}),
    [](const auto& info) {
      std::string name = std::to_string(info.index) + "_";
      for (char ch : std::string(info.param.args)) name += std::isalnum((unsigned char)ch) ? ch : '_';
      return name.substr(0, 48);
    });

TEST(SimCli, HelpExplainsEveryFlag) {
  const Result r = run_sim("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* flag : {"--scenario", "--law", "--k-z", "--k-yaw", "--k-pitch", "--dt", "--duration",
                           "--csv", "--csv-every", "--realtime", "--control-period", "Exit status"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

TEST(SimCli, AWriteFailureMidRunExits1) {
  const Result r = run_sim("-q --csv /dev/full");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
}

TEST(SimCli, RealtimeZeroDurationWritesOnlyTheInitialState) {
  const Result r = run_sim("--realtime --duration 0 -q --csv -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2);  // header + t = 0
}

// At 200x the CSV thread drains 2e5 samples/s while the sim never waits for it: no row may be
// lost (readers give way to the writer, whose staging area absorbs a preempted reader).
TEST(SimCli, FastRealtimeRunLosesNoRow) {
  const fs::path csv = temp_dir() / "fast.csv";
  const Result r = run_sim("--realtime --speed 200 --duration 15 -q --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 15001u);
  for (std::size_t i = 0; i < rows.size(); ++i) ASSERT_NEAR(rows[i][0], double(i) * 1e-3, 1e-9);
}

// Every status sample in the ring (a command applied) is not a row: rows are Start and Step only.
TEST(SimCli, BatchCsvEqualsRealtimeCsv) {
  const fs::path a = temp_dir() / "batch.csv", b = temp_dir() / "paced.csv";
  ASSERT_EQ(run_sim("--scenario vertical-kick --k-z 5 --duration 0.5 -q --csv " + a.string()).code, 0);
  ASSERT_EQ(run_sim("--scenario vertical-kick --k-z 5 --duration 0.5 --realtime --speed 20 -q --csv " + b.string()).code, 0);
  const auto ra = read_csv(a), rb = read_csv(b);
  ASSERT_EQ(ra.size(), 501u);
  EXPECT_EQ(ra, rb) << "one driver: the same rows whatever the pacing";
}

TEST(SimCli, RealtimeRunWritesEveryRow) {
  const fs::path csv = temp_dir() / "rt.csv";
  const Result r = run_sim("--realtime --speed 10 --duration 1 -q --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 1001u);
  for (std::size_t i = 0; i < rows.size(); ++i) ASSERT_NEAR(rows[i][0], double(i) * 1e-3, 1e-12);
}


// --- the flight laws from the command line ----------------------------------------------------

Result run_compare(const std::string& args) { return run(SIGHTLINE_COMPARE_BIN, args); }

std::string line_with(const std::string& text, const std::string& start) {
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    const auto first = line.find_first_not_of(' ');
    if (first != std::string::npos && line.compare(first, start.size(), start) == 0) return line;
  }
  return "";
}

TEST(SimCli, ANewLawFliesWithItsDefaultGains) {
  const Result r = run_sim("--scenario vertical-kick --law vnhc-level --duration 600");  // the acceptance run
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("law vnhc-level  dt 0.001 s  gains k_z 5 k_yaw 5 k_pitch 5 k_roll 5 lambda_roll 5"),
            std::string::npos) << r.out;
  // The paper's law, same scenario: exit 3 at 2.071 s (DESIGN.md Sec. 2a).
  const Result paper = run_sim("--scenario vertical-kick --duration 20");
  EXPECT_EQ(paper.code, 3);
  EXPECT_NE(paper.err.find("left the regular set at t = 2.07"), std::string::npos) << paper.err;
}

TEST(SimCli, GainAndWindFlagsAreValidatedByName) {
  Result r = run_sim("--law lee-se3 --k-position -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--k-position: gains.k_position must be >= 0"), std::string::npos) << r.err;
  r = run_sim("--law vnhc-attract --lambda-yaw 600");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("gains.lambda_yaw = 600 is too stiff"), std::string::npos) << r.err;
  r = run_sim("--wind 0.3,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--wind"), std::string::npos) << r.err;
  r = run_sim("--gust-period 0.005");  // less than 10 dt
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("disturbance.gust_period = 0.005 s is too short"), std::string::npos) << r.err;
  r = run_sim("--wind 0.3,0,0 --duration 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wind [0.3, 0, 0] N"), std::string::npos) << r.out;
}

TEST(SimCli, TheCrazyflieWritesItsRotorsAndBadRotorsExit2NamingTheKey) {
  const fs::path yaml = temp_dir() / "cf.yaml", csv = temp_dir() / "cf.csv";
  std::ofstream(yaml) << "vehicle: {preset: crazyflie}\n"
                         "initial: {orbit: {vertical_speed: -2.0}}\n"  // falling: more thrust than four rotors
                         "sim: {law: lee-se3, duration: 3}\n";
  Result r = run_sim("--scenario " + yaml.string() + " --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rotors saturated in"), std::string::npos) << r.out;
  const std::vector<std::vector<double>> rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 3001u);
  const double t_max = 2.3e-8 * 2500.0 * 2500.0;
  int saturated = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 33u);
    for (int i = 28; i < 32; ++i) {
      EXPECT_GE(row[std::size_t(i)], 0.0);
      EXPECT_LE(row[std::size_t(i)], t_max * (1 + 1e-12));
    }
    EXPECT_TRUE(row[32] == 0.0 || row[32] == 1.0);
    saturated += row[32] == 1.0;
  }
  EXPECT_GT(saturated, 0);
  EXPECT_EQ(rows.back()[32], 0.0) << "off the limit again by the end";

  std::ofstream(yaml) << "vehicle: {preset: crazyflie}\nactuators: {time_constant: -0.01}\n";
  r = run_sim("--scenario " + yaml.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("actuators.time_constant"), std::string::npos) << r.err;
  std::ofstream(yaml) << "estimate: {delay: 0.0015}\n";
  r = run_sim("--scenario " + yaml.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("estimate.delay"), std::string::npos) << r.err;
}

TEST(CompareCli, TabulatesEachLawOnTheScenario) {
  const Result r = run_compare("--scenario vertical-kick --laws vnhc,vnhc-attract,lee-se3 --duration 10");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(line_with(r.out, "vnhc ").find("no, at 2.07 s"), std::string::npos) << r.out;
  const std::string attract = line_with(r.out, "vnhc-attract");
  EXPECT_NE(attract.find(" yes "), std::string::npos) << r.out;
  // Column 7 is the time to 1e-6: a recovery (> 1 s), within the 6 s.
  std::stringstream cells(attract);
  std::string cell;
  for (int i = 0; i < 7; ++i) cells >> cell;
  const double settle = std::strtod(cell.c_str(), nullptr);
  EXPECT_GT(settle, 1.0) << attract;
  EXPECT_LT(settle, 6.0) << attract;
  EXPECT_NE(line_with(r.out, "vnhc ").find(" never "), std::string::npos) << r.out;
  EXPECT_NE(line_with(r.out, "lee-se3").find(" yes "), std::string::npos) << r.out;
  EXPECT_EQ(line_with(r.out, "vnhc-level"), "");  // only the laws asked for
}

TEST(CompareCli, MarkdownEscapesTheBarsAndBadInputExits2) {
  const Result md = run_compare("--duration 0.1 --laws vnhc --markdown");
  ASSERT_EQ(md.code, 0) << md.err;
  EXPECT_NE(md.out.find("| min \\|e3'b3\\| |"), std::string::npos) << md.out;
  EXPECT_NE(md.out.find("**orbit, 0.1 s, dt 0.001 s**"), std::string::npos) << md.out;
  Result r = run_compare("--laws vnhc,pid");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown law 'pid'"), std::string::npos) << r.err;
  r = run_compare("--scenario no-such-scenario");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown scenario 'no-such-scenario'"), std::string::npos) << r.err;
}

// The robustness block: the scenario's table, then noise, the Crazyflie and a 10 % mass error,
// each with the time the rotors were saturated.
TEST(CompareCli, TheRobustnessBlockFliesEachLawOnALessIdealVehicle) {
  const Result r = run_compare("--scenario vertical-kick --duration 8 --laws vnhc-attract,vnhc-station,vnhc-level --robustness");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> titles;
  std::istringstream lines(r.out);
  std::map<std::string, std::vector<std::string>> rows;  // "title|law" -> cells
  std::string line, title;
  while (std::getline(lines, line)) {
    std::istringstream cells(line);
    std::vector<std::string> c;
    for (std::string cell; cells >> cell;) c.push_back(cell);
    if (line.rfind("vertical-kick", 0) == 0) {
      titles.push_back(title = line);
    } else if (!c.empty() && sightline::parse_law(c[0])) {
      rows[title + "|" + c[0]] = c;
    }
  }
  ASSERT_EQ(titles.size(), 4u) << r.out;
  EXPECT_NE(titles[1].find("noise"), std::string::npos);
  EXPECT_NE(titles[2].find("Crazyflie"), std::string::npos);
  EXPECT_NE(titles[3].find("10 %"), std::string::npos);
  const auto cell = [&](int table, const char* law, int from_end) {
    const std::vector<std::string>& c = rows.at(titles[std::size_t(table)] + "|" + law);
    return std::stod(c[c.size() - 1 - std::size_t(from_end)]);
  };
  // The mass error: vnhc-station's observer absorbs it (e_z settles as without it); vnhc-attract
  // keeps an offset (rms e_z; columns from the end: saturated, |tau|, f, radius, |s3|, t, rms e_z).
  EXPECT_LT(cell(3, "vnhc-station", 6), 1.5 * cell(0, "vnhc-station", 5)) << r.out;
  EXPECT_GT(cell(3, "vnhc-attract", 6), 1e-2) << r.out;
  // On the Crazyflie vnhc-station's 40/s observer takes the 72 ms motor lag for a force and
  // saturates the rotors (docs/laws.md); the ideal vehicle has none to saturate.
  EXPECT_GT(cell(2, "vnhc-station", 0), 1.0) << r.out;
  EXPECT_EQ(cell(3, "vnhc-station", 0), 0.0) << r.out;
}

}  // namespace

// Bug: `sightline-sim --csv - | head -1` died of SIGPIPE (shell status 141, no message); the
// README (its first session) and docs/cli.md, "Exit codes", promise exit 1 for a closed pipe,
// with the reason.
TEST(SimCli, AClosedPipeExitsOneWithTheReason) {
  const fs::path err = temp_dir() / "pipe_stderr", rc = temp_dir() / "pipe_rc";
  const std::string cmd = std::string("bash -c '") + SIGHTLINE_SIM_BIN + " --duration 5 -q --csv - 2>" + err.string() +
                          " | head -1 >/dev/null; echo ${PIPESTATUS[0]} >" + rc.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(std::stoi(slurp(rc)), 1);
  EXPECT_NE(slurp(err).find("Broken pipe"), std::string::npos) << slurp(err);
}

// An unopenable --csv path is a bad argument: exit 2, the message names the flag and the path.
TEST(SimCli, AnUnopenableCsvPathExitsTwoNamingIt) {
  const Result r = run_sim("--duration 0.01 --csv /nonexistent-dir/x.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--csv: cannot open '/nonexistent-dir/x.csv'"), std::string::npos) << r.err;
}

// sightline-sweep as a user runs it: the documented example, shards merged back byte for byte,
// a bad spec, an interrupted sweep.
namespace {

Result run_sweep(const std::string& args) { return run(SIGHTLINE_SWEEP_BIN, args); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

fs::path write_spec(const std::string& name, const std::string& yaml) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << yaml;
  return p;
}

}  // namespace

TEST(SweepCli, TheDocumentedExampleWritesARowPerRun) {
  const fs::path out = temp_dir() / "sweep_kick";
  const Result r = run_sweep(std::string(SIGHTLINE_SOURCE_DIR) + "/scenarios/sweeps/kick.yaml --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = lines_of(slurp(out / "runs.csv"));
  ASSERT_EQ(rows.size(), 81u) << "a header and 4 laws x 4 k_z x 5 kicks";
  EXPECT_TRUE(rows[0].starts_with("law,gains.k_z,initial.orbit.vertical_speed,regular,exit_time,exit_monitor,"));
  EXPECT_NE(r.err.find("80 runs in"), std::string::npos) << r.err;
  // The paper's law leaves the regular set after every kick (by s3); vnhc-attract holds them all.
  int vnhc_left = 0, attract_held = 0;
  for (const std::string& row : rows) {
    vnhc_left += row.starts_with("vnhc,") && row.find(",0,") != std::string::npos && row.find(",s3,") != std::string::npos;
    attract_held += row.starts_with("vnhc-attract,") && row.find(",1,,,") != std::string::npos;
  }
  EXPECT_EQ(vnhc_left, 20);
  EXPECT_EQ(attract_held, 20);
}

TEST(SweepCli, ThreeShardsMergeIntoTheBytesOfOneRun) {
  const fs::path spec = write_spec("shard.yaml",
                                   "base: vertical-kick\nduration: 3\nruns: {random: 20, seed: 3}\naxes:\n"
                                   "  law: [vnhc, vnhc-level, vnhc-attract, lee-se3]\n  gains.k_z: {linear: [0, 5, 2]}\n");
  const fs::path one = temp_dir() / "sweep_one", parts = temp_dir() / "sweep_parts";
  ASSERT_EQ(run_sweep(spec.string() + " -q --out " + one.string()).code, 0);
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const Result r = run_sweep(spec.string() + " -q --threads 1 --out " + parts.string() + " --shard " +
                               std::to_string(i) + "/3");
    ASSERT_EQ(r.code, 0) << r.err;
    shards = (parts / ("runs.shard-" + std::to_string(i) + "-of-3.csv")).string() + " " + shards;  // any order
  }
  const fs::path merged = temp_dir() / "merged.csv";
  const Result m = run_sweep("merge " + shards + "-o " + merged.string());
  ASSERT_EQ(m.code, 0) << m.err;
  const std::string single = slurp(one / "runs.csv");
  EXPECT_EQ(lines_of(single).size(), 21u);
  EXPECT_EQ(slurp(merged), single);
  // A shard left out is an error that says so; so is a shard given twice.
  const std::string two = (parts / "runs.shard-0-of-3.csv").string() + " " + (parts / "runs.shard-2-of-3.csv").string();
  const Result missing = run_sweep("merge " + two + " -o " + merged.string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("7 of 20 runs are missing (the first: run 1)"), std::string::npos) << missing.err;
  const Result twice = run_sweep("merge " + two + " " + (parts / "runs.shard-0-of-3.csv").string() + " -o " +
                                 merged.string());
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("run 0 is also in"), std::string::npos) << twice.err;
  EXPECT_EQ(run_sweep(spec.string() + " --shard 3/3").code, 2);
}

TEST(SweepCli, ABadSpecIsExitTwoNamingTheAxisAndTheValueBeforeAnythingFlies) {
  const fs::path out = temp_dir() / "sweep_bad";
  const fs::path spec = write_spec("bad.yaml", "base: orbit\naxes:\n  gains.k_z: [1, 2, 600]\n");
  const Result r = run_sweep(spec.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("run 2 (gains.k_z = 600)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "runs.csv")) << "nothing flew";
  const Result unknown = run_sweep(write_spec("unk.yaml", "base: orbit\naxes:\n  gains.k_q: [1]\n").string());
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("k_q"), std::string::npos) << unknown.err;
  EXPECT_EQ(run_sweep("").code, 2);
}

TEST(SweepCli, AnInterruptedSweepWritesTheRunsItFinished) {
  // 400 runs of 60 s: minutes of work, interrupted after a second.
  const fs::path spec = write_spec("long.yaml", "base: orbit\nduration: 60\naxes:\n  gains.k_z: {linear: [0, 4, 400]}\n"
                                                "  law: [vnhc-station]\n");
  const fs::path out = temp_dir() / "sweep_int";
  const Result r = run("timeout --preserve-status -s INT 2", std::string(SIGHTLINE_SWEEP_BIN) + " " + spec.string() +
                                                                  " --out " + out.string());
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_NE(r.err.find("stopped:"), std::string::npos) << r.err;
  const auto rows = lines_of(slurp(out / "runs.csv"));
  ASSERT_GE(rows.size(), 1u);
  EXPECT_LT(rows.size(), 401u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i].find(",1,,,"), std::string::npos) << rows[i];
}
