// Many independent vehicles flown together: what sightline-sweep runs. Each vehicle has its own
// scenario. Those whose law has a closed form (every law but the generic solver's), with no held
// input, fly in tiles of kFleetTile lanes that share the law, the kind of rotors and of estimate,
// dt, duration and limits:
// structure of arrays, the closed-loop RK4 step written once over a tile so the compiler
// vectorises it across vehicles, a stage over a tile small enough for L1. Every other vehicle flies the
// scalar Simulation. Either way a vehicle's summary is SummaryAccumulator's, as sightline-compare
// computes it, and its trajectory is the scalar path's to round-off (tests/core/fleet_test.cpp).
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/batch/comparison.hpp"

namespace sightline {

// Lanes per tile. A tile holds ~400 arrays of 64 doubles (200 KB) for every law, rotor and
// estimate it may fly; an ideal vnhc step touches ~150 of them (75 KB: state, four stages,
// parameters, metrics), and a stage's part of that stays in L1.
inline constexpr std::size_t kFleetTile = 64;

// The laws written over a tile: vnhc, vnhc-level, vnhc-attract, lee-se3, vnhc-station.
bool tiled_law(LawKind law);

// A tile keeps each vehicle's delay line (its last states); a longer delay flies the scalar path.
inline constexpr long kFleetMaxDelaySteps = 1000;

// "" if `s` flies on the tiled path, else why not (the law, the rotors, the estimate, a hold).
std::string fleet_scalar_reason(const Scenario& s);

struct FleetOptions {
  unsigned threads = 0;  // 0: every hardware thread
  double settle_threshold = kSettleThreshold;
  const std::atomic<bool>* cancel = nullptr;  // once set, unfinished vehicles stop (summary.cancelled)
  // Called from a worker thread as vehicles finish, with their indices (a tile's together).
  std::function<void(std::span<const std::size_t>)> on_done;
};

struct FleetResult {
  RunSummary summary;
  State final_state;       // where it ended: its last regular state if it left the regular set
  std::uint64_t steps = 0;  // steps flown
  bool tiled = false;       // flew on the tiled path
};

// Flies every scenario for its sim.duration (they must be valid: validate()). Results are in the
// order of `runs`, whichever thread or tile flew them.
std::vector<FleetResult> fly_fleet(std::span<const Scenario> runs, const FleetOptions& options = {});

}  // namespace sightline
