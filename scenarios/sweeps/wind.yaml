# Which law stays regular for 600 s in a steady wind along x, and how far the radius wanders
# (docs/sweeps.md): 7 winds x 5 laws = 35 runs of 600 s.
base: orbit
duration: 600
axes:
  law: [vnhc, vnhc-level, vnhc-attract, lee-se3, vnhc-station]
  disturbance.wind[0]: {linear: [0, 1.2, 7]}
