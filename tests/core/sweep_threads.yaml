# tests/core_tests.cmake, sweep.ThreadsShareNothing (label tsan): 80 short runs on 4 workers, so
# ThreadSanitizer sees the workers take runs and write their results while the main thread waits.
base: orbit
duration: 0.5
axes:
  law: [vnhc-level, vnhc-station]
  gains.k_z: {linear: [0, 5, 40]}
