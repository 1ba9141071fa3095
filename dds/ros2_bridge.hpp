// Ros2Bridge: --ros2, a second, ROS-conventional view of one sim beside the native topics
// (docs/ros2.md). Its own participant (UDPv4 only) and its own thread, which wakes at the ROS
// rate, reads the newest samples of the Session's SampleRing with its own cursor and publishes
// standard ROS 2 Jazzy messages (idl/ros2_msgs.idl), every header stamped with sim time:
//   /NS/ID/odom     nav_msgs/Odometry          world -> ID/base_link, twist in the body frame
//   /tf             tf2_msgs/TFMessage         world -> ID/base_link (KEEP_LAST 100)
//   /tf_static      tf2_msgs/TFMessage         world -> ID/target (TRANSIENT_LOCAL, KEEP_LAST 1)
//   /NS/ID/markers  visualization_msgs/MarkerArray  orbit arc, line of sight, target, altitude plane
//   /NS/ID/wrench   geometry_msgs/WrenchStamped     thrust and torques, body frame
//   /NS/ID/task     std_msgs/Float64MultiArray      e_pt, e_z, mu_z, mu_yaw, mu_pitch, rho, s3
//   /clock          rosgraph_msgs/Clock             sim time
// The sim thread never waits for it: the writers are KEEP_LAST (a slow reader loses the oldest
// samples), and the thread reads only what it will publish.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "core/run/sample_ring.hpp"
#include "dds/dds_options.hpp"
#include "dds/ros2_options.hpp"

namespace sightline::net {

struct Ros2Stats {
  std::uint64_t published = 0;  // odom messages (one per published step; tf, wrench, task, clock alike)
  std::uint64_t markers = 0;    // MarkerArrays
  std::uint64_t skipped = 0;    // samples the thread never looked at (it reads only the newest)
  double cpu_seconds = 0;       // CPU time of the bridge's thread; set once it has stopped
};

class Ros2Bridge {
 public:
  // `samples` must outlive the bridge. dds: domain, vehicle id, discovery server, QoS file.
  // Throws std::runtime_error (bad names or rate, participant).
  Ros2Bridge(const SampleRing& samples, const DdsOptions& dds, const Ros2Options& ros);
  ~Ros2Bridge();  // stops the thread, then deletes the participant
  Ros2Bridge(const Ros2Bridge&) = delete;
  Ros2Bridge& operator=(const Ros2Bridge&) = delete;

  // Publishes what is due among the newest samples, then stops the thread; stats() is final after it.
  void finish();
  Ros2Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sightline::net
