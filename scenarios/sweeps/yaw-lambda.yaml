# How fast the attracting laws bring b1 back onto the line of sight, against the yaw offset and
# the yaw rate lambda_yaw (docs/sweeps.md): 7 offsets x 5 rates x 2 laws = 70 runs of 20 s.
base: yaw-offset
duration: 20
axes:
  law: [vnhc-attract, vnhc-station]
  gains.lambda_yaw: {log: [0.5, 8, 5]}
  initial.orbit.yaw_offset_deg: {linear: [0, 30, 7]}
