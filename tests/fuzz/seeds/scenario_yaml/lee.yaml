sim: {law: lee-se3, duration: 1}
gains: {k_position: 9, k_velocity: 6, k_attitude: 100, k_rate: 20}
initial:
  position: [1.0, 0.0, 0.58]
  velocity: [0.0, 2.0, 0.0]
  quaternion: [0.0, 0.0, 0.0, 1.0]
  omega: [0, 0, 0.5]
