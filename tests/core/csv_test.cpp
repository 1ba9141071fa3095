// The CSV contract (DESIGN.md Sec. 3), checked against the contract's own text rather than the
// code's constant: column names and order, exact values, the quaternion's order, and inputs
// that are the law's at the row's own state.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "core/run/csv.hpp"
#include "core/run/simulation.hpp"

namespace sightline {
namespace {

// Copied from DESIGN.md Sec. 3 ("CSV"): other tools read these names, in this order. The
// wind estimate's three columns came after it, at the end (issue "vnhc-station").
constexpr const char* kContractHeader =
    "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,f,tau1,tau2,tau3,e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3,"
    "wind_est_x,wind_est_y,wind_est_z,rotor1,rotor2,rotor3,rotor4,saturated";

std::vector<double> parse_row(const std::string& row) {
  std::vector<double> out;
  std::stringstream ss(row);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(std::strtod(cell.c_str(), nullptr));
  return out;
}

TEST(Csv, HeaderIsTheContractsLiteral) { EXPECT_EQ(kCsvHeader, kContractHeader); }

TEST(Csv, RowsParseBackBitIdenticalInContractOrder) {
  // vnhc-station in wind on the Crazyflie, kicked hard: the wind estimate's columns and the
  // rotors' hold values of their own, and a rotor saturates.
  Scenario sc = builtin_scenario("vertical-kick");
  choose_law(sc, LawKind::VnhcStation);
  ASSERT_TRUE(apply_vehicle_preset(sc, "crazyflie"));
  sc.disturbance.wind = Vec3(0.003, -0.001, 0.0005);
  Simulation sim(sc);
  for (int i = 0; i < 137; ++i) ASSERT_TRUE(sim.step());
  sim.apply_kick({Vec3(0, 0, -3.0), Vec3::Zero()});
  const Sample& s = sim.sample();
  ASSERT_GT(s.wind_estimate.norm(), 1e-3);
  ASSERT_TRUE(s.saturated);
  ASSERT_GT(s.rotor_thrust.minCoeff(), 0.0);
  std::string line;
  append_csv_row(line, s);
  ASSERT_EQ(line.back(), '\n');
  line.pop_back();
  const std::vector<double> v = parse_row(line);
  ASSERT_EQ(v.size(), 33u);
  const double expected[] = {s.t,         s.x.p.x(),   s.x.p.y(),     s.x.p.z(),     s.x.v.x(),
                             s.x.v.y(),   s.x.v.z(),   s.x.q.w(),     s.x.q.x(),     s.x.q.y(),
                             s.x.q.z(),   s.x.omega.x(), s.x.omega.y(), s.x.omega.z(), s.u.f,
                             s.u.tau.x(), s.u.tau.y(), s.u.tau.z(),   s.m.e_pt,      s.m.e_z,
                             s.m.mu_z,    s.m.mu_yaw,  s.m.mu_pitch,  s.m.rho,       s.m.s3,
                             s.wind_estimate.x(), s.wind_estimate.y(), s.wind_estimate.z(),
                             s.rotor_thrust(0), s.rotor_thrust(1), s.rotor_thrust(2), s.rotor_thrust(3), 1.0};
  for (int i = 0; i < 33; ++i) EXPECT_EQ(v[i], expected[i]) << "column " << i << " (%.17g round-trips exactly)";
}

TEST(Csv, QuaternionIsScalarFirstAndInputsAreTheLawsAtTheRowsState) {
  Scenario sc = builtin_scenario("vertical-kick");
  sc.gains = {5, 2, 3};
  Simulation sim(sc);
  for (int i = 0; i < 250; ++i) ASSERT_TRUE(sim.step());
  std::string line;
  append_csv_row(line, sim.sample());
  const std::vector<double> v = parse_row(line);
  // Rebuild the state from the row alone: (qw, qx, qy, qz) = columns 7..10.
  State x;
  x.p = Vec3(v[1], v[2], v[3]);
  x.v = Vec3(v[4], v[5], v[6]);
  x.q = Quat(v[7], v[8], v[9], v[10]);
  x.omega = Vec3(v[11], v[12], v[13]);
  const KinematicState<double> k = to_kinematic(x);
  // Scalar first: b1 from this quaternion must give the row's own pointing error.
  const Vec3 d = x.p - sc.task.target;
  EXPECT_NEAR((k.R.col(0) + d / d.norm()).norm(), v[18], 1e-15);
  EXPECT_NEAR(k.R(2, 2), v[24], 1e-15);
  const Inputs u = vnhc_closed_form(k, {sc.vehicle, sc.task, sc.gains});
  EXPECT_NEAR(u.f, v[14], 1e-12);
  EXPECT_EQ(v[15], 0.0);  // tau1 = 0 by design
  EXPECT_NEAR(u.tau.y(), v[16], 1e-12);
  EXPECT_NEAR(u.tau.z(), v[17], 1e-12);
}

}  // namespace
}  // namespace sightline
