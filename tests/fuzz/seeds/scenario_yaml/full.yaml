vehicle: {mass: 1.5, gravity: 9.81, inertia: [0.02, 0.03, 0.04]}
task:    {target: [1, 2, 0], altitude: 1.2}
initial:
  orbit: {radius: 2.0, angle_deg: 45, speed_scale: 0.5, vertical_speed: 0.3, yaw_offset_deg: 5, altitude_offset: 0.05}
gains:   {k_z: 1, k_yaw: 2, k_pitch: 3, k_roll: 4, lambda_z: 1, lambda_yaw: 1, lambda_pitch: 1, lambda_roll: 2}
sim:     {dt: 0.002, duration: 4, law: vnhc-attract, control_period: 0.01}
regularity: {min_abs_s3: 0.1, min_rho: 0.2, max_cond: 1000}
disturbance: {wind: [0.3, 0, 0], gust_amplitude: [0, 0.2, 0], gust_period: 4}
