// --ros2 in process: the name and rate rules, the sim-time decimation, and Ros2Bridge fed by a
// SampleRing the test fills, read back by a Fast DDS reader (the writer's own types: the
// independent check of the layout is tests/interop/interop_ros2.c with Cyclone and its own IDL).
// Under TSan this is the bridge thread's hand-off.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "core/sample_ring.hpp"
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

// Collects Odometry messages (Fast DDS listener thread -> test thread, under a mutex).
struct OdomReader : fdds::DataReaderListener {
  std::mutex m;
  std::vector<nav::Odometry_> got;
  void on_data_available(fdds::DataReader* r) override {
    nav::Odometry_ msg;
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

  load_qos_profiles("");
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos;
  ASSERT_EQ(factory->get_participant_qos_from_profile("sightline_ros2_participant", pqos), ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipant* p = factory->create_participant(dds.domain, pqos);
  ASSERT_NE(p, nullptr);
  fdds::TypeSupport type(new nav::Odometry_PubSubType());
  type->auto_fill_type_object(false);
  type->auto_fill_type_information(false);
  ASSERT_EQ(type.register_type(p), ReturnCode_t::RETCODE_OK);
  fdds::Topic* topic = p->create_topic("rt/lab/quad/quad7/odom", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rqos = fdds::DATAREADER_QOS_DEFAULT;
  rqos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rqos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  OdomReader listener;
  fdds::DataReader* reader = sub->create_datareader(topic, rqos, &listener, fdds::StatusMask::data_available());
  ASSERT_NE(reader, nullptr);
  ASSERT_TRUE(test::wait_until(
      [&] {
        fdds::SubscriptionMatchedStatus st;
        reader->get_subscription_matched_status(st);
        return st.current_count > 0;
      },
      milliseconds(10000)));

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
  // 2 s at 50 Hz: steps 0, 20, ..., 2000.
  EXPECT_TRUE(test::wait_until([&] { return listener.size() >= 101; }, milliseconds(10000)));
  bridge.finish();
  // The reader goes first, so no listener call runs while we look (and none holds Fast DDS's
  // reader lock while it waits for ours).
  p->delete_contained_entities();
  factory->delete_participant(p);
  const std::vector<nav::Odometry_> got = [&] {
    std::lock_guard lock(listener.m);
    return listener.got;
  }();
  ASSERT_EQ(got.size(), 101u);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  for (std::size_t k = 0; k < got.size(); ++k) {
    const nav::Odometry_& o = got[k];
    const double tk = 0.02 * double(k);
    const double stamp = o.header().stamp().sec() + 1e-9 * o.header().stamp().nanosec();
    EXPECT_NEAR(stamp, tk, 1e-9) << k;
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

}  // namespace
}  // namespace sightline::net
