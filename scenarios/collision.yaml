# Flies straight at a target placed at flight altitude: rho -> 0 after about 1 s, so the run
# leaves the regular set (sightline-sim exits 3; the GUI shows the regularity banner).
task: {target: [0, 0, 0.58], altitude: 0.58}
initial:
  position: [1.0, 0.0, 0.58]
  velocity: [-1.0, 0.0, 0.0]
  quaternion: [0.0, 0.0, 0.0, 1.0]   # yaw 180 deg: b1 = -x points at the target
  omega: [0, 0, 0]
sim: {duration: 3}
