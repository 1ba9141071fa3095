// The generic virtual-constraint law of paper Sec. II.C as a reusable piece.
//
// A task supplies M residual functions mu(x), linear in the velocities and templated on the
// scalar type, and the M inputs it solves for (kInputs); inputs it does not select are held
// at zero. Along the closed loop mu' = G(x) + A(x) u, where G is the derivative of mu along
// the drift and column j of A its derivative along input direction j. Both are exact
// directional derivatives, computed in one forward-mode AutoDiff pass carrying M+1
// tangents. The law solves A u = -G - K mu; A is singular exactly where transversality
// fails, so its condition number is the regularity monitor. Adding a task never touches
// this file.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/LU>  // inverse() of a fixed-size matrix
#include <unsupported/Eigen/AutoDiff>

#include "core/vehicle/model.hpp"
#include "core/laws/pointing_task.hpp"

namespace sightline {

template <int M>
struct VcSolution {
  Inputs u;
  Eigen::Matrix<double, M, 1> mu;
  Eigen::Matrix<double, M, 1> G;
  Eigen::Matrix<double, M, M> A;
  double cond = std::numeric_limits<double>::infinity();  // 1-norm cond of A, natural units
  bool solvable() const { return std::isfinite(cond); }
};

namespace detail {

constexpr int kFlat = 18;  // p(3), v(3), R(9, column-major), Omega(3)
using Flat = Eigen::Matrix<double, kFlat, 1>;

inline Flat flatten(const KinematicState<double>& x) {
  Flat out;
  out << x.p, x.v, Eigen::Map<const Eigen::Matrix<double, 9, 1>>(x.R.data()), x.omega;
  return out;
}

// Tangent of the state along input channel c with unit input.
inline Flat input_direction(InputChannel c, const KinematicState<double>& x,
                            const VehicleParams& vp) {
  Flat d = Flat::Zero();
  switch (c) {
    case InputChannel::Thrust: d.segment<3>(3) = x.R.col(2) / vp.mass; break;
    case InputChannel::Tau1: d(15) = 1.0 / vp.inertia.x(); break;
    case InputChannel::Tau2: d(16) = 1.0 / vp.inertia.y(); break;
    case InputChannel::Tau3: d(17) = 1.0 / vp.inertia.z(); break;
  }
  return d;
}

// The input that produces a unit acceleration along channel c: m for thrust, J_i for tau_i.
inline double natural_unit(InputChannel c, const VehicleParams& vp) {
  switch (c) {
    case InputChannel::Thrust: return vp.mass;
    case InputChannel::Tau1: return vp.inertia.x();
    case InputChannel::Tau2: return vp.inertia.y();
    case InputChannel::Tau3: return vp.inertia.z();
  }
  return 1.0;
}

inline void assign_input(Inputs& u, InputChannel c, double value) {
  switch (c) {
    case InputChannel::Thrust: u.f = value; break;
    case InputChannel::Tau1: u.tau.x() = value; break;
    case InputChannel::Tau2: u.tau.y() = value; break;
    case InputChannel::Tau3: u.tau.z() = value; break;
  }
}

}  // namespace detail

// mu, G and A of the task at state x (the inputs not yet solved for). `drift_acceleration`, if
// given, is added to v' along the drift: a force the law accounts for (vnhc-station's estimate).
template <class TaskT>
VcSolution<TaskT::kResiduals> linearize_virtual_constraint(const TaskT& task, const KinematicState<double>& x,
                                                           const VehicleParams& vp,
                                                           const Vec3* drift_acceleration = nullptr) {
  constexpr int M = TaskT::kResiduals;
  static_assert(M >= 1 && M <= 4 && int(TaskT::kInputs.size()) == M,
                "a task selects as many inputs as it has residuals (at most 4)");
  using Tangents = Eigen::Matrix<double, M + 1, 1>;
  using AD = Eigen::AutoDiffScalar<Tangents>;

  // Tangent 0: the drift (unselected inputs are zero); tangents 1..M: input directions.
  Eigen::Matrix<double, detail::kFlat, M + 1> dirs;
  dirs.col(0) = detail::flatten(vector_field<double>(x, vp, 0.0, Vec3::Zero()));
  if (drift_acceleration) dirs.col(0).template segment<3>(3) += *drift_acceleration;
  for (int j = 0; j < M; ++j) dirs.col(j + 1) = detail::input_direction(TaskT::kInputs[j], x, vp);

  const detail::Flat flat = detail::flatten(x);
  Eigen::Matrix<AD, detail::kFlat, 1> ad;
  for (int i = 0; i < detail::kFlat; ++i) ad(i) = AD(flat(i), dirs.row(i).transpose());
  KinematicState<AD> xs{ad.template segment<3>(0), ad.template segment<3>(3),
                        Eigen::Map<const Eigen::Matrix<AD, 3, 3>>(ad.data() + 6),
                        ad.template segment<3>(15)};

  const Eigen::Matrix<AD, M, 1> mu = task.residuals(xs);
  VcSolution<M> s;
  for (int a = 0; a < M; ++a) {
    s.mu(a) = mu(a).value();
    s.G(a) = mu(a).derivatives()(0);
    s.A.row(a) = mu(a).derivatives().template tail<M>().transpose();
  }
  return s;
}

// Solves A u = -G - diag(k) mu for the task's selected inputs, with mu, G and A of s.
template <class TaskT, int M = TaskT::kResiduals>
void solve_linearized(VcSolution<M>& s, const VehicleParams& vp, const Eigen::Matrix<double, M, 1>& k) {
  // Solvability from the condition number, not the determinant (which scales with 1/(m J2 J3)
  // and under- or overflows on units alone). The condition number is taken with A's columns in
  // the inputs' natural units (f/m, tau_i/J_i), so it does not depend on the vehicle's units
  // either (DESIGN.md Sec. 2a). Unsolvable: NaN inputs, so a caller cannot fly on them by
  // mistake (Simulation flags them as non-finite).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto unsolvable = [&] {
    s.cond = std::numeric_limits<double>::infinity();
    for (int j = 0; j < M; ++j) detail::assign_input(s.u, TaskT::kInputs[j], nan);
  };
  Eigen::Matrix<double, M, 1> unit;
  for (int j = 0; j < M; ++j) unit(j) = detail::natural_unit(TaskT::kInputs[j], vp);
  const Eigen::Matrix<double, M, M> scaled = s.A * unit.asDiagonal();
  // M <= 4: Eigen inverts with cofactors, cheaper than a pivoting LU and its inverse. A
  // rank-deficient A gives an infinite or non-finite inverse, or a condition number past
  // 1/epsilon, where a solve carries no significant digit: transversality fails.
  const Eigen::Matrix<double, M, M> inv = scaled.inverse();
  const auto norm1 = [](const auto& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); };
  s.cond = norm1(scaled) * norm1(inv);
  if (!std::isfinite(s.cond) || s.cond > 1.0 / std::numeric_limits<double>::epsilon()) return unsolvable();
  // A = scaled diag(1/unit), so A u = r is solved as u = unit .* (scaled^-1 r).
  const Eigen::Matrix<double, M, 1> u = unit.cwiseProduct(inv * (-s.G - k.cwiseProduct(s.mu)));
  for (int j = 0; j < M; ++j) detail::assign_input(s.u, TaskT::kInputs[j], u(j));
}

// Solves A u = -G - diag(k) mu for the task's selected inputs at state x.
template <class TaskT>
VcSolution<TaskT::kResiduals> solve_virtual_constraint(
    const TaskT& task, const KinematicState<double>& x, const VehicleParams& vp,
    const Eigen::Matrix<double, TaskT::kResiduals, 1>& k) {
  VcSolution<TaskT::kResiduals> s = linearize_virtual_constraint(task, x, vp);
  solve_linearized<TaskT>(s, vp, k);
  return s;
}

}  // namespace sightline
