// Helpers shared by the core tests: random regular states and a run-to-completion loop.
#pragma once

#include <functional>
#include <random>

#include "core/run/simulation.hpp"

namespace sightline::test {

// True in a sanitizer build (GCC's macros, clang's __has_feature): there a long flight checks
// memory and the same arithmetic over a tenth of its length (a sanitizer runs it 50-100x slower);
// the Release build flies it whole.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kUnderSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kUnderSanitizer = true;
#else
inline constexpr bool kUnderSanitizer = false;
#endif
#else
inline constexpr bool kUnderSanitizer = false;
#endif

// A random state well inside the regular set (|s3| > 0.3, rho > 0.3), arbitrary velocities.
inline State random_regular_state(std::mt19937_64& rng, const Task& task) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    State x;
    x.p = task.target + Vec3(u(rng), u(rng), u(rng)) * 2.0;
    x.v = Vec3(u(rng), u(rng), u(rng)) * 3.0;
    x.q = Quat(u(rng), u(rng), u(rng), u(rng));
    if (x.q.norm() < 0.1) continue;
    x.q.normalize();
    x.omega = Vec3(u(rng), u(rng), u(rng)) * 2.0;
    const Mat3 R = x.q.toRotationMatrix();
    if (std::abs(R(2, 2)) > 0.3 && (x.p - task.target).norm() > 0.3) return x;
  }
}

// Steps until the duration or the first irregular state; calls f on every sample.
inline void run(Simulation& sim, const std::function<void(const Sample&)>& f) {
  f(sim.sample());
  while (sim.steps() < sim.total_steps() && sim.step()) f(sim.sample());
}

}  // namespace sightline::test
