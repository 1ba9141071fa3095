// The settings of --ros2 (docs/ros2.md), and the ROS 2 names and rates they allow, without
// Fast DDS: what the CLI validates and what the bridge (dds/ros2_bridge.hpp) publishes on.
//   ROS topic /NS/ID/odom is DDS topic rt/NS/ID/odom (rmw's "rt" prefix, no leading slash);
//   a namespace is tokens of [A-Za-z0-9_], none starting with a digit, none empty, no "__"
//   (rcl's topic-name rules); a leading '/' is accepted and dropped.
#pragma once

#include <cctype>
#include <cmath>
#include <string>

namespace sightline::net {

inline constexpr const char* kRos2DefaultNamespace = "sightline";
inline constexpr double kRos2DefaultRateHz = 100.0;
inline constexpr double kRos2MinRateHz = 0.1;
inline constexpr double kRos2MaxRateHz = 10000.0;
inline constexpr double kRos2MaxMarkerRateHz = 10.0;

// "" if `token` can be one '/'-free part of a ROS name, else why not.
inline std::string ros2_token_problem(const std::string& token) {
  if (token.empty()) return "an empty name part (two '/' in a row, or a trailing '/')";
  if (std::isdigit(static_cast<unsigned char>(token[0]))) return "'" + token + "' starts with a digit";
  for (const char c : token)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return "'" + token + "' has a character other than A-Z, a-z, 0-9 and '_'";
  if (token.find("__") != std::string::npos) return "'" + token + "' has '__' (reserved by ROS 2)";
  return {};
}

// `ns` without its leading '/', if any ("lab/quad" for "/lab/quad").
inline std::string ros2_relative(const std::string& ns) { return !ns.empty() && ns[0] == '/' ? ns.substr(1) : ns; }

// "" if `ns` is a valid --ros-namespace, else why not.
inline std::string ros2_namespace_problem(const std::string& ns) {
  const std::string s = ros2_relative(ns);
  if (s.empty()) return "the namespace is empty";
  for (std::size_t start = 0;;) {
    const std::size_t end = s.find('/', start);
    const std::string problem = ros2_token_problem(s.substr(start, end == std::string::npos ? end : end - start));
    if (!problem.empty()) return problem;
    if (end == std::string::npos) return {};
    start = end + 1;
  }
}

// "" if `hz` is a valid --ros2-rate, else why not.
inline std::string ros2_rate_problem(double hz) {
  if (!(std::isfinite(hz) && hz >= kRos2MinRateHz && hz <= kRos2MaxRateHz))
    return "must be a number in [0.1, 10000] Hz";
  return {};
}

// The DDS topic of ROS topic `/ns/vehicle/leaf` (ns already validated).
inline std::string ros2_vehicle_topic(const std::string& ns, const std::string& vehicle, const char* leaf) {
  return "rt/" + ros2_relative(ns) + "/" + vehicle + "/" + leaf;
}

struct Ros2Options {
  std::string ros_namespace = kRos2DefaultNamespace;  // the NS of /NS/ID/...
  double rate_hz = kRos2DefaultRateHz;                // odom, tf, wrench, task, clock (sim time)
  // The orbit arc's radius about the target in the first run (the scenario's orbit); <= 0: the
  // vehicle's horizontal distance from the target at the start. After a reset: that distance
  // at the reset (a reset flies its orbit from a point on it).
  double arc_radius = 0;
};

// Picks the samples to publish at `hz` of sim time: the first sample at or after each multiple
// of 1/hz. A sample earlier than the last one (a reset) starts over.
class SimTimeDecimator {
 public:
  explicit SimTimeDecimator(double hz) : hz_(hz) {}
  bool due(double t) {
    // The tick a sample is in; the 1e-6 keeps t = k/hz, summed as k steps of dt, in tick k.
    const double tick = std::floor(t * hz_ + 1e-6);
    if (t < last_t_) last_tick_ = -1;  // a reset
    last_t_ = t;
    if (tick <= last_tick_) return false;
    last_tick_ = tick;
    return true;
  }

 private:
  double hz_;
  double last_tick_ = -1, last_t_ = -1;
};

}  // namespace sightline::net
