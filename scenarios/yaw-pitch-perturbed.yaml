# The line-of-sight orbit with extra yaw and pitch rate: mu_yaw(0) = 0.05, mu_pitch(0) = -0.03,
# mu_z(0) = 0.1. With gains, each residual decays as exp(-k t).
initial:
  orbit: {radius: 0.9, angle_deg: 20, vertical_speed: 0.1}
gains: {k_z: 2, k_yaw: 3, k_pitch: 4}
sim: {duration: 5}
