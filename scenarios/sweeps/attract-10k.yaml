# 10^4 random runs of vnhc-attract after a vertical kick (docs/sweeps.md, "Cost"): about 6 s on two cores.
base: vertical-kick
duration: 10
runs: {random: 10000, seed: 1}
axes:
  law: [vnhc-attract]
  initial.orbit.vertical_speed: {linear: [0.05, 1.0, 2]}
  gains.lambda_z: {log: [0.5, 8, 2]}
