# How hard a vertical kick each law survives, and how its altitude damping matters
# (docs/sweeps.md): 5 kick speeds x 4 values of k_z x 4 laws = 80 runs of 20 s.
base: vertical-kick
duration: 20
axes:
  law: [vnhc, vnhc-level, vnhc-attract, vnhc-station]
  gains.k_z: [0, 1, 2, 5]
  initial.orbit.vertical_speed: {linear: [0.1, 0.5, 5]}
