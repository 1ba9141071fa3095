# The orbit in wind: a steady 0.3 N along +x (3 % of the weight) plus a 0.2 N gust along +y with
# a 4 s period. No law sees the wind, so this measures robustness, not cancellation.
disturbance:
  wind: [0.3, 0.0, 0.0]
  gust_amplitude: [0.0, 0.2, 0.0]
  gust_period: 4.0
sim: {duration: 60}
