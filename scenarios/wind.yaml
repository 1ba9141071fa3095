# The orbit in wind: a steady 0.3 N along +x (3 % of the weight) plus a 0.2 N gust along +y at
# 0.25 Hz. No law sees the wind, so this measures robustness, not cancellation.
disturbance:
  wind_force: [0.3, 0.0, 0.0]
  gust_amplitude: [0.0, 0.2, 0.0]
  gust_frequency: 0.25
sim: {duration: 60}
