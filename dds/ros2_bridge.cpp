#include "dds/ros2_bridge.hpp"

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fmt/format.h>

#include "core/scene_colours.hpp"
#include "dds/participant.hpp"
#include "ros2_msgsPubSubTypes.h"

namespace sightline::net {
namespace {

namespace bi = builtin_interfaces::msg::dds_;
namespace gm = geometry_msgs::msg::dds_;
namespace sm = std_msgs::msg::dds_;
namespace vm = visualization_msgs::msg::dds_;

// visualization_msgs/Marker constants (Jazzy).
constexpr std::int32_t kSphere = 2, kCylinder = 3, kLineStrip = 4, kAdd = 0;
// Marker ids within the namespace <vehicle id>.
constexpr std::int32_t kArcId = 0, kLineOfSightId = 1, kTargetId = 2, kPlaneId = 3;
constexpr int kArcSegments = 64;
constexpr double kFullMarkersEvery = 1.0;  // s of sim time: the whole array again, for late viewers
// Samples looked at per wake-up: at 1 kHz steps, 100x real time at the 10 ms period of 100 Hz.
constexpr std::size_t kRecentSamples = 1024;

constexpr const char* kTaskLabel = "e_pt,e_z,mu_z,mu_yaw,mu_pitch,rho,s3";

bi::Time_ ros_time(double t) {
  double sec = std::floor(t);
  long long ns = std::llround((t - sec) * 1e9);
  if (ns >= 1'000'000'000) {
    sec += 1;
    ns -= 1'000'000'000;
  }
  bi::Time_ out;
  out.sec(std::int32_t(sec));
  out.nanosec(std::uint32_t(ns));
  return out;
}

// geometry_msgs Point and Vector3: the same three doubles under two names.
template <class Msg>
Msg xyz(const Vec3& v) {
  Msg m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
gm::Point_ point(const Vec3& v) { return xyz<gm::Point_>(v); }
gm::Vector3_ vector(const Vec3& v) { return xyz<gm::Vector3_>(v); }
gm::Quaternion_ quaternion(const Quat& q) {
  gm::Quaternion_ r;
  r.x(q.x());
  r.y(q.y());
  r.z(q.z());
  r.w(q.w());
  return r;
}
sm::ColorRGBA_ colour(float r, float g, float b, float a) {
  sm::ColorRGBA_ c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

template <class PubSubType>
void register_ros_type(fdds::DomainParticipant* p) {
  fdds::TypeSupport type(new PubSubType());  // fastddsgen's name is already pkg::msg::dds_::T_
  type->auto_fill_type_object(false);        // as the native types: Cyclone 0.10 matches only without
  type->auto_fill_type_information(false);
  if (type.register_type(p) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(fmt::format("DDS: cannot register ROS 2 type {}", type.get_type_name()));
}

}  // namespace

struct Ros2Bridge::Impl {
  Impl(const SampleRing& ring, const DdsOptions& dds, const Ros2Options& ros)
      : ring_(ring), ros_(ros), id_(dds.vehicle_id), step_rate_(ros.rate_hz),
        marker_rate_(std::min(ros.rate_hz, kRos2MaxMarkerRateHz)) {
    if (const std::string p = ros2_namespace_problem(ros.ros_namespace); !p.empty())
      throw std::runtime_error(fmt::format("--ros-namespace '{}': {}", ros.ros_namespace, p));
    if (const std::string p = ros2_rate_problem(ros.rate_hz); !p.empty())
      throw std::runtime_error(fmt::format("--ros2-rate {}: {}", ros.rate_hz, p));
    if (const std::string p = ros2_token_problem(id_); !p.empty())
      throw std::runtime_error(fmt::format("--vehicle-id '{}' cannot be part of a ROS 2 topic name with --ros2: {}",
                                           id_, p));
    participant_ = create_participant(dds, fmt::format("sightline-ros2:{}", id_), "sightline_ros2_participant");
    try {
      register_ros_type<nav_msgs::msg::dds_::Odometry_PubSubType>(participant_);
      register_ros_type<tf2_msgs::msg::dds_::TFMessage_PubSubType>(participant_);
      register_ros_type<vm::MarkerArray_PubSubType>(participant_);
      register_ros_type<gm::WrenchStamped_PubSubType>(participant_);
      register_ros_type<sm::Float64MultiArray_PubSubType>(participant_);
      register_ros_type<rosgraph_msgs::msg::dds_::Clock_PubSubType>(participant_);
      publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      if (!publisher_) throw std::runtime_error("DDS: cannot create the ROS 2 publisher");
      const std::string& ns = ros.ros_namespace;
      odom_ = writer(ros2_vehicle_topic(ns, id_, "odom"), "nav_msgs::msg::dds_::Odometry_", "sightline_ros2_writer");
      tf_ = writer("rt/tf", "tf2_msgs::msg::dds_::TFMessage_", "sightline_ros2_tf_writer");
      tf_static_ = writer("rt/tf_static", "tf2_msgs::msg::dds_::TFMessage_", "sightline_ros2_tf_static_writer");
      markers_ = writer(ros2_vehicle_topic(ns, id_, "markers"), "visualization_msgs::msg::dds_::MarkerArray_",
                        "sightline_ros2_writer");
      wrench_ = writer(ros2_vehicle_topic(ns, id_, "wrench"), "geometry_msgs::msg::dds_::WrenchStamped_",
                       "sightline_ros2_writer");
      task_ = writer(ros2_vehicle_topic(ns, id_, "task"), "std_msgs::msg::dds_::Float64MultiArray_",
                     "sightline_ros2_writer");
      clock_ = writer("rt/clock", "rosgraph_msgs::msg::dds_::Clock_", "sightline_ros2_writer");
    } catch (...) {
      delete_participant();
      throw;
    }
    fill_constant_fields();
    thread_ = std::thread([this] { run(); });
  }

  ~Impl() {
    finish();
    delete_participant();
  }

  void finish() {
    {
      std::lock_guard lock(stop_mutex_);
      stop_ = true;
    }
    stop_cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void delete_participant() {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  fdds::DataWriter* writer(const std::string& topic_name, const char* type, const char* profile) {
    fdds::Topic* topic = participant_->create_topic(topic_name, type, fdds::TOPIC_QOS_DEFAULT);
    if (!topic) throw std::runtime_error(fmt::format("DDS: cannot create topic {}", topic_name));
    fdds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error(fmt::format("DDS: no data_writer profile '{}'", profile));
    fdds::DataWriter* w = publisher_->create_datawriter(topic, qos);
    if (!w) throw std::runtime_error(fmt::format("DDS: cannot create a writer on {}", topic_name));
    return w;
  }

  // The fields no sample changes, set once in the messages reused for every write.
  void fill_constant_fields() {
    const std::string base_link = id_ + "/base_link";
    odom_msg_.header().frame_id("world");
    odom_msg_.child_frame_id(base_link);
    tf_msg_.transforms().resize(1);
    tf_msg_.transforms()[0].header().frame_id("world");
    tf_msg_.transforms()[0].child_frame_id(base_link);
    wrench_msg_.header().frame_id(base_link);
    sm::MultiArrayDimension_ dim;
    dim.label(kTaskLabel);
    dim.size(7);
    dim.stride(7);
    task_msg_.layout().dim().push_back(dim);
    task_msg_.layout().data_offset(0);
    task_msg_.data().resize(7);
  }

  void run() {
    pthread_setname_np(pthread_self(), "sl-ros2");
    SampleRing::Cursor cursor = ring_.cursor(true);
    // Wake at the ROS rate of wall time (a faster sim is looked at as often, and publishes as
    // many of its samples as kRecentSamples holds).
    const auto period = std::chrono::duration_cast<std::chrono::microseconds>(
        std::chrono::duration<double>(std::clamp(1.0 / ros_.rate_hz, 1e-3, 0.1)));
    std::vector<Sample> batch;
    batch.reserve(kRecentSamples);
    for (bool last = false; !last;) {
      {
        std::unique_lock lock(stop_mutex_);
        // Once stopped, one more pass: the run's last samples are published too.
        last = stop_cv_.wait_for(lock, period, [this] { return stop_; });
      }
      ring_.skip_to_recent(cursor, kRecentSamples);
      batch.clear();
      ring_.read(cursor, batch, kRecentSamples);
      for (const Sample& s : batch) handle(s);
      skipped_.store(cursor.lost, std::memory_order_relaxed);
    }
    timespec cpu{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    cpu_ns_.store(std::uint64_t(cpu.tv_sec) * 1'000'000'000u + std::uint64_t(cpu.tv_nsec), std::memory_order_relaxed);
  }

  void handle(const Sample& s) {
    if (!s.logged()) return;  // a status update repeats the state before it
    bool full = false;
    if (s.kind == SampleKind::Start || s.t < last_t_) {  // a (re)start: every marker again
      full = true;
      last_full_t_ = -1e300;
      // The first run's orbit is the configured one; a reset may fly another, which starts on
      // its orbit: the vehicle's horizontal distance from the target there.
      if (started_ || arc_radius_ <= 0) arc_radius_ = (s.x.p - s.task.target).head<2>().norm();
      started_ = true;
    }
    last_t_ = s.t;
    if (!have_task_ || s.task.target != last_task_.target || s.task.altitude != last_task_.altitude) {
      last_task_ = s.task;
      have_task_ = true;
      publish_tf_static(s);
      full = true;
    }
    if (step_rate_.due(s.t)) publish_step(s);
    // The periodic refresh rides on a marker tick, so the line of sight keeps its rate; a new
    // task or a reset goes out at once.
    const bool tick = marker_rate_.due(s.t);
    if (tick && s.t - last_full_t_ >= kFullMarkersEvery - 1e-6) full = true;
    if (tick || full) publish_markers(s, full);
  }

  void publish_step(const Sample& s) {
    const bi::Time_ stamp = ros_time(s.t);
    const Eigen::Matrix3d R = s.x.q.toRotationMatrix();

    auto& pose = odom_msg_.pose().pose();
    pose.position(point(s.x.p));
    pose.orientation(quaternion(s.x.q));
    odom_msg_.header().stamp(stamp);
    // REP 105 / nav_msgs: the twist is in child_frame_id, the body frame.
    odom_msg_.twist().twist().linear(vector(R.transpose() * s.x.v));
    odom_msg_.twist().twist().angular(vector(s.x.omega));
    odom_->write(&odom_msg_);

    auto& tf = tf_msg_.transforms()[0];
    tf.header().stamp(stamp);
    tf.transform().translation(vector(s.x.p));
    tf.transform().rotation(quaternion(s.x.q));
    tf_->write(&tf_msg_);

    wrench_msg_.header().stamp(stamp);
    wrench_msg_.wrench().force(vector(Vec3(0, 0, s.u.f)));
    wrench_msg_.wrench().torque(vector(s.u.tau));
    wrench_->write(&wrench_msg_);

    const double task[7] = {s.m.e_pt, s.m.e_z, s.m.mu_z, s.m.mu_yaw, s.m.mu_pitch, s.m.rho, s.m.s3};
    std::copy(std::begin(task), std::end(task), task_msg_.data().begin());
    task_->write(&task_msg_);

    clock_msg_.clock(stamp);
    clock_->write(&clock_msg_);
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  void publish_tf_static(const Sample& s) {
    tf2_msgs::msg::dds_::TFMessage_ msg;
    msg.transforms().resize(1);
    auto& t = msg.transforms()[0];
    t.header().stamp(ros_time(s.t));
    t.header().frame_id("world");
    t.child_frame_id(id_ + "/target");
    t.transform().translation(vector(s.task.target));
    t.transform().rotation(quaternion(Quat::Identity()));
    tf_static_->write(&msg);
  }

  vm::Marker_ marker(const Sample& s, std::int32_t id, std::int32_t type) const {
    vm::Marker_ m;
    m.header().stamp(ros_time(s.t));
    m.header().frame_id("world");
    m.ns(id_);
    m.id(id);
    m.type(type);
    m.action(kAdd);
    m.pose().orientation(quaternion(Quat::Identity()));  // the IDL's default is all zeros, not the .msg's w = 1
    return m;
  }

  // The line of sight every time; the arc, the target and the plane too when `full`.
  void publish_markers(const Sample& s, bool full) {
    vm::MarkerArray_ msg;
    const Vec3& target = s.task.target;
    const double z0 = s.task.altitude;
    if (full) {
      last_full_t_ = s.t;
      const double r = arc_radius_ > 0 ? arc_radius_ : (s.x.p - target).head<2>().norm();
      vm::Marker_ arc = marker(s, kArcId, kLineStrip);
      arc.scale().x(0.02);  // line width [m]
      arc.color(colour(colors::arc[0], colors::arc[1], colors::arc[2], 1));
      for (int i = 0; i <= kArcSegments; ++i) {
        // The last point repeats the first exactly: a closed strip.
        const double a = i == kArcSegments ? 0.0 : 2 * M_PI * i / kArcSegments;
        arc.points().push_back(point(Vec3(target.x() + r * std::cos(a), target.y() + r * std::sin(a), z0)));
      }
      msg.markers().push_back(std::move(arc));

      vm::Marker_ tgt = marker(s, kTargetId, kSphere);
      tgt.pose().position(point(target));
      tgt.scale(vector(Vec3::Constant(0.08)));
      tgt.color(colour(colors::target[0], colors::target[1], colors::target[2], 1));
      msg.markers().push_back(std::move(tgt));

      vm::Marker_ plane = marker(s, kPlaneId, kCylinder);
      plane.pose().position(point(Vec3(target.x(), target.y(), z0)));
      plane.scale(vector(Vec3(2.6 * std::max(r, 0.5), 2.6 * std::max(r, 0.5), 0.002)));
      plane.color(colour(colors::plane[0], colors::plane[1], colors::plane[2], colors::plane[3]));
      msg.markers().push_back(std::move(plane));
    }
    vm::Marker_ los = marker(s, kLineOfSightId, kLineStrip);
    los.scale().x(0.01);
    const std::array<float, 4> c = colors::pointing_error(s.m.e_pt);
    los.color(colour(c[0], c[1], c[2], c[3]));
    los.points().push_back(point(s.x.p));
    los.points().push_back(point(target));
    msg.markers().push_back(std::move(los));
    markers_->write(&msg);
    markers_sent_.fetch_add(1, std::memory_order_relaxed);
  }

  Ros2Stats stats() const {
    Ros2Stats st;
    st.published = published_.load(std::memory_order_relaxed);
    st.markers = markers_sent_.load(std::memory_order_relaxed);
    st.skipped = skipped_.load(std::memory_order_relaxed);
    st.cpu_seconds = 1e-9 * double(cpu_ns_.load(std::memory_order_relaxed));
    return st;
  }

  const SampleRing& ring_;
  const Ros2Options ros_;
  const std::string id_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::DataWriter *odom_ = nullptr, *tf_ = nullptr, *tf_static_ = nullptr, *markers_ = nullptr,
                   *wrench_ = nullptr, *task_ = nullptr, *clock_ = nullptr;

  // The bridge thread's alone.
  SimTimeDecimator step_rate_, marker_rate_;
  double last_t_ = -1, last_full_t_ = -1e300;
  bool have_task_ = false;
  Task last_task_;  // the task of the last tf_static
  nav_msgs::msg::dds_::Odometry_ odom_msg_;
  tf2_msgs::msg::dds_::TFMessage_ tf_msg_;
  gm::WrenchStamped_ wrench_msg_;
  sm::Float64MultiArray_ task_msg_;
  rosgraph_msgs::msg::dds_::Clock_ clock_msg_;

  std::thread thread_;
  std::mutex stop_mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;  // guarded by stop_mutex_
  double arc_radius_ = ros_.arc_radius;  // bridge thread: the current run's orbit arc radius (<= 0: not known)
  bool started_ = false;   // bridge thread: a first run was seen
  std::atomic<std::uint64_t> published_{0}, markers_sent_{0}, skipped_{0}, cpu_ns_{0};
};

Ros2Bridge::Ros2Bridge(const SampleRing& samples, const DdsOptions& dds, const Ros2Options& ros)
    : impl_(std::make_unique<Impl>(samples, dds, ros)) {}

Ros2Bridge::~Ros2Bridge() = default;

void Ros2Bridge::finish() { impl_->finish(); }

Ros2Stats Ros2Bridge::stats() const { return impl_->stats(); }

}  // namespace sightline::net
