# The orbit in wind: a steady 0.3 N along +x (3 % of the weight) plus a 0.2 N gust along +y with
# a 4 s period. No law sees the wind: the others show their robustness; vnhc-station estimates
# the force from the velocity it sees and cancels it (docs/laws.md).
disturbance:
  wind: [0.3, 0.0, 0.0]
  gust_amplitude: [0.0, 0.2, 0.0]
  gust_period: 4.0
sim: {duration: 60}
