// The pointing-altitude task of paper Sec. III: b1 = -p_hat (p_hat the unit vector from the
// target to the vehicle) and e3'p = z0. Residuals are named by meaning, not by the paper's
// inconsistent indices, and carry the sign correction of DESIGN.md Sec. 2:
//   mu_z     = e3'v
//   mu_yaw   = Omega3 + v2/rho      (b2-component of d/dt(b1 + p_hat))
//   mu_pitch = Omega2 - v3/rho      (minus its b3-component)
#pragma once

#include <array>
#include <cmath>

#include "core/model.hpp"

namespace sightline {

// The inputs a virtual-constraint task may solve for; the others are held at zero.
enum class InputChannel { Thrust, Tau1, Tau2, Tau3 };

struct PointingAltitudeTask {
  static constexpr int kResiduals = 3;
  static constexpr std::array<InputChannel, 3> kInputs = {InputChannel::Thrust,
                                                          InputChannel::Tau2, InputChannel::Tau3};
  Task task;

  template <class S>
  Eigen::Matrix<S, 3, 1> residuals(const KinematicState<S>& x) const {
    using std::sqrt;
    const Eigen::Matrix<S, 3, 1> d = x.p - task.target.cast<S>();
    const S rho = sqrt(d.squaredNorm());
    const S v2 = x.R.col(1).dot(x.v);
    const S v3 = x.R.col(2).dot(x.v);
    return {x.v.z(), x.omega.z() + v2 / rho, x.omega.y() - v3 / rho};
  }
};

}  // namespace sightline
