# Twice the README's wind (scenarios/wind.yaml): a steady 0.6 N along +x plus a 0.4 N gust along
# +y with a 4 s period, 6 % of the weight. vnhc-station still holds exact pointing and the orbit
# radius within [0.8, 1.0] m (docs/laws.md, "vnhc-station").
disturbance:
  wind: [0.6, 0.0, 0.0]
  gust_amplitude: [0.0, 0.4, 0.0]
  gust_period: 4.0
sim: {duration: 60}
