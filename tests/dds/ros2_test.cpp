// --ros2 in process: the name and rate rules, the sim-time decimation, and Ros2Bridge fed by a
// SampleRing the test fills, read back by a Fast DDS reader (the writer's own types: the
// independent check of the layout is tests/interop/interop_ros2.c with Cyclone and its own IDL).
// Under TSan this is the bridge thread's hand-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "core/run/sample_ring.hpp"
#include "dds/participant.hpp"
#include "dds/ros2_bridge.hpp"
#include "dds_test_util.hpp"
#include "ros2_msgsPubSubTypes.h"

namespace sightline::net {
namespace {

using std::chrono::milliseconds;

TEST(Ros2Names, NamespacesFollowRosRules) {
  for (const char* ok : {"sightline", "/sightline", "lab/quad", "/a/b_c/D9", "_x"})
    EXPECT_EQ(ros2_namespace_problem(ok), "") << ok;
  for (const char* bad : {"", "/", "a//b", "a/", "1abc", "a/2b", "a b", "a-b", "a__b", "a.b", "ä"})
    EXPECT_NE(ros2_namespace_problem(bad), "") << bad;
  EXPECT_EQ(ros2_vehicle_topic("/lab/quad", "sim0", "odom"), "rt/lab/quad/sim0/odom");
  EXPECT_EQ(ros2_vehicle_topic("sightline", "v_1", "task"), "rt/sightline/v_1/task");
  EXPECT_NE(ros2_token_problem("sim/0"), "");  // a vehicle id is one part of the name
}

TEST(Ros2Names, RatesOutsideTheRangeOrNotFiniteAreRefused) {
  for (double ok : {0.1, 1.0, 100.0, 10000.0}) EXPECT_EQ(ros2_rate_problem(ok), "") << ok;
  for (double bad : {0.0, -1.0, 0.099, 10000.5, std::nan(""), double(INFINITY)}) EXPECT_NE(ros2_rate_problem(bad), "") << bad;
}

// The steps a decimator passes, of `n` steps of dt from t = 0 (summed, as a sim does).
std::vector<int> passed(double hz, double dt, int n) {
  SimTimeDecimator d(hz);
  std::vector<int> out;
  double t = 0;
  for (int i = 0; i < n; ++i, t += dt)
    if (d.due(t)) out.push_back(i);
  return out;
}

TEST(Ros2Decimation, PassesTheFirstStepOfEachPeriodOfSimTime) {
  const std::vector<int> at100 = passed(100, 1e-3, 1000);
  ASSERT_EQ(at100.size(), 100u);
  for (std::size_t i = 0; i < at100.size(); ++i) EXPECT_EQ(at100[i], int(10 * i));  // t summed: no step slips
  const std::vector<int> at40 = passed(40, 1e-3, 1000);
  ASSERT_EQ(at40.size(), 40u);
  EXPECT_EQ(at40[1], 25);
  EXPECT_EQ(passed(3, 1e-3, 1000).size(), 3u);            // 0, 1/3, 2/3 s
  EXPECT_EQ(passed(5000, 1e-3, 1000).size(), 1000u);     // faster than the steps: every step
  EXPECT_EQ(passed(100, 0.004, 250).size(), 100u);       // 4 ms steps, 100 Hz: one per 10 ms tick there is a step in
}

TEST(Ros2Decimation, StartsOverAfterAReset) {
  SimTimeDecimator d(10);
  EXPECT_TRUE(d.due(0.0));
  EXPECT_FALSE(d.due(0.05));
  EXPECT_TRUE(d.due(0.1));
  EXPECT_TRUE(d.due(0.0));  // sim time went back: a reset
  EXPECT_FALSE(d.due(0.05));
}

TEST(SampleRingSkip, SkipsToTheNewestAndCountsTheRestLost) {
  SampleRing ring(64, 8);
  SampleRing::Cursor c = ring.cursor();
  for (int i = 0; i < 50; ++i) {
    Sample s;
    s.seq = std::uint64_t(i);
    ring.push(s);
  }
  ring.skip_to_recent(c, 5);
  std::vector<Sample> out;
  ASSERT_EQ(ring.read(c, out), 5u);
  EXPECT_EQ(out.front().seq, 45u);
  EXPECT_EQ(c.lost, 45u);
  ring.skip_to_recent(c, 5);  // nothing behind: a no-op
  EXPECT_EQ(c.lost, 45u);
}

namespace nav = nav_msgs::msg::dds_;
namespace vm = visualization_msgs::msg::dds_;

// Collects one topic's messages (Fast DDS listener thread -> test thread, under a mutex).
template <class Msg>
struct Collector : fdds::DataReaderListener {
  std::mutex m;
  std::vector<Msg> got;
  void on_data_available(fdds::DataReader* r) override {
    Msg msg;
    fdds::SampleInfo info;
    while (r->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {
        std::lock_guard lock(m);
        got.push_back(msg);
      }
  }
  std::size_t size() {
    std::lock_guard lock(m);
    return got.size();
  }
  std::vector<Msg> copy() {
    std::lock_guard lock(m);
    return got;
  }
};

// A reliable KEEP_ALL reader of one ROS 2 topic, on a participant of its own (the bridge's
// profile), matched to the bridge's writer. close() deletes the reader first, so no listener
// call runs while the test looks (and none holds Fast DDS's reader lock while it waits for ours).
class Ros2Reader {
 public:
  template <class PubSubType>
  static std::unique_ptr<Ros2Reader> open(int domain, const std::string& topic, fdds::DataReaderListener* listener) {
    auto r = std::unique_ptr<Ros2Reader>(new Ros2Reader);
    load_qos_profiles("");
    fdds::DomainParticipantQos pqos;
    if (factory()->get_participant_qos_from_profile("sightline_ros2_participant", pqos) != ReturnCode_t::RETCODE_OK)
      return nullptr;
    r->p_ = factory()->create_participant(domain, pqos);
    if (!r->p_) return nullptr;
    fdds::TypeSupport type(new PubSubType());
    type->auto_fill_type_object(false);
    type->auto_fill_type_information(false);
    if (type.register_type(r->p_) != ReturnCode_t::RETCODE_OK) return nullptr;
    fdds::Topic* t = r->p_->create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Subscriber* sub = r->p_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
    rqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    rqos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    r->reader_ = t && sub ? sub->create_datareader(t, rqos, listener, fdds::StatusMask::data_available()) : nullptr;
    if (!r->reader_) return nullptr;
    return r;
  }
  ~Ros2Reader() { close(); }
  bool wait_matched() {
    return test::wait_until(
        [&] {
          fdds::SubscriptionMatchedStatus st;
          reader_->get_subscription_matched_status(st);
          return st.current_count > 0;
        },
        milliseconds(10000));
  }
  void close() {
    if (!p_) return;
    p_->delete_contained_entities();
    factory()->delete_participant(p_);
    p_ = nullptr;
  }

 private:
  Ros2Reader() = default;
  static fdds::DomainParticipantFactory* factory() { return fdds::DomainParticipantFactory::get_instance(); }
  fdds::DomainParticipant* p_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

TEST(Ros2Bridge, OdometryIsTheStateWithTheTwistInTheBodyFrameAtTheRate) {
  DdsOptions dds;
  dds.domain = test::unique_domain(41);
  dds.vehicle_id = "quad7";
  Ros2Options ros;
  ros.ros_namespace = "/lab/quad";
  ros.rate_hz = 50;
  SampleRing ring(4096, 256);
  Ros2Bridge bridge(ring, dds, ros);

  Collector<nav::Odometry_> listener;
  auto reader = Ros2Reader::open<nav::Odometry_PubSubType>(dds.domain, "rt/lab/quad/quad7/odom", &listener);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(reader->wait_matched());

  // 2 s of 1 ms steps, pushed as a sim would, a little faster than real time; a turning,
  // rotated vehicle, so that a world-frame twist or a swapped quaternion shows.
  const Quat q = Quat(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.5, 0.8).normalized()));
  double t = 0;
  for (int i = 0; i <= 2000; ++i, t += 1e-3) {
    Sample s;
    s.seq = std::uint64_t(i);
    s.t = t;
    s.kind = i == 0 ? SampleKind::Start : SampleKind::Step;
    s.x.p = Vec3(std::cos(t), std::sin(t), 0.58);
    s.x.v = Vec3(-std::sin(t), std::cos(t), 0.1);
    s.x.q = q;
    s.x.omega = Vec3(0.01, -0.02, 1.0 + t);
    ring.push(s);
    if (i % 10 == 0) std::this_thread::sleep_for(milliseconds(8));
  }
  // 2 s at 50 Hz: steps 0, 20, ..., 2000, published by the bridge; the reader gets them all on
  // a quiet machine. Its writers are KEEP_LAST 10 (ROS 2 is a view, the sim never waits for
  // it), so a reader stalled for 200 ms on a loaded one misses some: each that arrives must
  // still be exact and on the 20 ms grid.
  EXPECT_TRUE(test::wait_until([&] { return bridge.stats().published >= 101; }, milliseconds(10000)));
  test::wait_until([&] { return listener.size() >= 101; }, milliseconds(3000));
  bridge.finish();
  reader->close();
  const std::vector<nav::Odometry_> got = listener.copy();
  EXPECT_GE(got.size(), 90u) << "more than a tenth of the messages missing";
  EXPECT_LE(got.size(), 101u);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  double previous = -1;
  for (std::size_t k = 0; k < got.size(); ++k) {
    const nav::Odometry_& o = got[k];
    const double stamp = o.header().stamp().sec() + 1e-9 * o.header().stamp().nanosec();
    EXPECT_NEAR(stamp / 0.02, std::round(stamp / 0.02), 1e-6) << k << ": not on the 50 Hz grid";
    EXPECT_GT(stamp, previous) << k << ": out of order or repeated";
    previous = stamp;
    EXPECT_EQ(o.header().frame_id(), "world");
    EXPECT_EQ(o.child_frame_id(), "quad7/base_link");
    EXPECT_NEAR(o.pose().pose().position().x(), std::cos(stamp), 1e-9);
    EXPECT_EQ(o.pose().pose().orientation().w(), q.w());
    EXPECT_EQ(o.pose().pose().orientation().x(), q.x());
    const Vec3 v_world(-std::sin(stamp), std::cos(stamp), 0.1);
    const Vec3 v_body = R.transpose() * v_world;
    const auto& lin = o.twist().twist().linear();
    EXPECT_NEAR(lin.x(), v_body.x(), 1e-9);
    EXPECT_NEAR(lin.y(), v_body.y(), 1e-9);
    EXPECT_NEAR(lin.z(), v_body.z(), 1e-9);
    EXPECT_GT((v_body - v_world).norm(), 0.1);  // the rotation matters: world and body differ
    EXPECT_NEAR(o.twist().twist().angular().z(), 1.0 + stamp, 1e-9);
  }
  const Ros2Stats st = bridge.stats();
  EXPECT_EQ(st.published, 101u);
  EXPECT_GT(st.markers, 0u);
}

// The orbit arc: the configured radius in the first run, and after a reset to another orbit
// the new one (the vehicle's horizontal distance from the target at the reset), not the old.
TEST(Ros2Bridge, TheArcFollowsAResetToAnotherOrbit) {
  DdsOptions dds;
  dds.domain = test::unique_domain(43);
  dds.vehicle_id = "quad8";
  Ros2Options ros;
  ros.arc_radius = 1.0;
  SampleRing ring(4096, 256);
  Ros2Bridge bridge(ring, dds, ros);
  Collector<vm::MarkerArray_> listener;
  auto reader = Ros2Reader::open<vm::MarkerArray_PubSubType>(dds.domain, "rt/sightline/quad8/markers", &listener);
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(reader->wait_matched());

  // 1 s on a 1 m orbit, then a reset that flies 1 s on a 2 m one (about a target off the origin).
  const Vec3 target(0.5, -0.25, 0.0);
  for (const double radius : {1.0, 2.0}) {
    double t = 0;
    for (int i = 0; i <= 1000; ++i, t += 1e-3) {
      Sample s;
      s.seq = std::uint64_t(i);
      s.t = t;
      s.kind = i == 0 ? SampleKind::Start : SampleKind::Step;
      s.task.target = target;
      s.task.altitude = 0.58;
      s.x.p = target + Vec3(radius * std::cos(t), radius * std::sin(t), 0.58);
      ring.push(s);
      if (i % 10 == 0) std::this_thread::sleep_for(milliseconds(8));
    }
  }
  const auto arcs_seen = [&] {
    std::size_t n = 0;
    for (const vm::MarkerArray_& a : listener.copy())
      for (const vm::Marker_& m : a.markers()) n += m.id() == 0 && !m.points().empty();
    return n;
  };
  EXPECT_TRUE(test::wait_until([&] { return arcs_seen() >= 2; }, milliseconds(10000)));
  bridge.finish();
  reader->close();
  std::vector<double> radii;  // of each arc sent, in order
  for (const vm::MarkerArray_& a : listener.copy())
    for (const vm::Marker_& m : a.markers()) {
      if (m.id() != 0 || m.points().empty()) continue;
      double lo = 1e300, hi = 0;
      for (const auto& pt : m.points()) {
        const double r = std::hypot(pt.x() - target.x(), pt.y() - target.y());
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
      EXPECT_LT(hi - lo, 1e-9);
      radii.push_back(hi);
    }
  ASSERT_GE(radii.size(), 2u);
  EXPECT_NEAR(radii.front(), 1.0, 1e-9);
  EXPECT_NEAR(radii.back(), 2.0, 1e-9);
}

}  // namespace
}  // namespace sightline::net
