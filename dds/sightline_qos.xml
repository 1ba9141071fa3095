<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Sightline QoS profiles (Fast DDS 2.9 XML). Shipped with Sightline and compiled into the
  binaries (dds/CMakeLists.txt embeds this file's text and loads it with
  DomainParticipantFactory::load_XML_profiles_string), so no runtime search path is involved.
  To experiment, copy this file, edit it and point the tools at the copy (DdsOptions::qos_file,
  `--qos FILE` on sightline-sim, sightline-echo, sightline-cmd and sightline --connect); the
  profile names below must stay.
  See docs/dds.md for the reasoning behind each value.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Same-process participants (tests) talk over the real transports, so listeners run on
       Fast DDS's receive threads exactly as they do between processes. -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>

  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>sightline_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>sightline_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default: shared memory between processes on one host, UDPv4 for everything else
         (Cyclone DDS and other hosts only see UDP). Short initial announcements so a late
         joiner matches in well under a second instead of ~3 s. -->
    <participant profile_name="sightline_participant">
      <rtps>
        <name>sightline</name>
        <userTransports>
          <transport_id>sightline_shm</transport_id>
          <transport_id>sightline_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><nanosec>250000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- UDPv4 only (benchmarks; or when shared memory is unavailable, e.g. across containers
         without a shared /dev/shm). -->
    <participant profile_name="sightline_participant_udp">
      <rtps>
        <name>sightline</name>
        <userTransports>
          <transport_id>sightline_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><nanosec>250000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- sightline/state, sim side. Reliable; TRANSIENT_LOCAL so a late joiner (a GUI, an echo)
         receives the last second of history; KEEP_LAST 1000 per vehicle so a slow subscriber
         never blocks the publisher thread (it loses the oldest samples instead). -->
    <data_writer profile_name="sightline_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>20000000</nanosec></heartbeatPeriod>
        <!-- 20 ms (was 100): a late joiner's history comes in rounds of at most 256 samples,
             each started by a heartbeat (Fast DDS 2.9 WriterProxy::missing_changes), and a
             sample lost before the reader matched waits for one. -->
        <!-- Fast DDS's default 0 schedules a timer event on every write, which wakes the event
             thread and contends the writer's lock: ~20 us more per sample at 1 kHz (measured
             with bench/dds_latency_bench). 5 ms delays a NACKed sample's repair by as much. -->
        <nackSupressionDuration><nanosec>5000000</nanosec></nackSupressionDuration>
      </times>
    </data_writer>

    <!-- sightline/state, sim side in batch mode (no --realtime): KEEP_ALL, so write() waits
         (max_blocking_time, then the publisher retries) until every reliable reader has
         acknowledged the oldest sample. A reader that is there gets every sample; the sim
         waits for it instead of dropping samples. -->
    <data_writer profile_name="sightline_state_writer_batch">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1000</max_samples_per_instance>
          <allocated_samples>1000</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><nanosec>100000000</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <!-- sightline/state, client side (sightline-echo, sightline-cmd, your tools): the live stream
         from the moment of matching. VOLATILE: a late joiner is not sent every sim's last second
         (1000 samples a vehicle, most of them for vehicles it does not follow); each sim sends
         its current state again to a reader that matches, so a paused sim is seen at once.
         KEEP_ALL: a sample the listener has not taken yet is never overwritten (a full history
         makes the writer resend later instead). -->
    <data_reader profile_name="sightline_state_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>128000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- Fast DDS waits initialAcknackDelay (default 70 ms) after matching a writer before its
           first ACKNACK, and a late joiner's first sample waits for it: measured 85-90 ms from
           match to first sample in a third of the rounds (bench/dds_latency_bench late). -->
      <times>
        <initialAcknackDelay><nanosec>2000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>2000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- sightline/state, client side with history (the GUI's connect mode, sightline-echo
         history): TRANSIENT_LOCAL asks the (TRANSIENT_LOCAL) sim writers for their last second on
         matching, then the live stream follows. -->
    <data_reader profile_name="sightline_state_reader_history">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>128000</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- Fast DDS waits initialAcknackDelay (default 70 ms) after matching a writer before its
           first ACKNACK, and a late joiner's first sample waits for it: measured 85-90 ms from
           match to first sample in a third of the rounds (bench/dds_latency_bench late). -->
      <times>
        <initialAcknackDelay><nanosec>2000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><nanosec>2000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- sightline/command, sim side: VOLATILE so that any writer matches (Cyclone's default
         writer is VOLATILE, and a VOLATILE writer does not match a TRANSIENT_LOCAL reader). -->
    <data_reader profile_name="sightline_command_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- sightline/command, client side. -->
    <data_writer profile_name="sightline_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <!-- sightline/command_ack, sim side: TRANSIENT_LOCAL so that a client whose reader the sim
         matches only after answering still gets the ack from history. -->
    <data_writer profile_name="sightline_ack_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>

    <!-- sightline/command_ack, client side. -->
    <data_reader profile_name="sightline_ack_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- ROS 2 (dds/ros2_bridge.hpp, docs/ros2.md). The --ros2 participant is UDPv4 only: ROS 2
         Jazzy's rmw_fastrtps runs Fast DDS 2.14, whose shared-memory transport is not known to
         interoperate with 2.9's, and rmw_cyclonedds has none that Fast DDS speaks; over UDP
         every vendor and version meets. -->
    <participant profile_name="sightline_ros2_participant">
      <rtps>
        <name>sightline_ros2</name>
        <userTransports>
          <transport_id>sightline_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><nanosec>250000000</nanosec></leaseAnnouncement>
            <initialAnnouncements>
              <count>10</count>
              <period><nanosec>50000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- ROS 2's default QoS (rmw_qos_profile_default): RELIABLE, VOLATILE, KEEP_LAST 10. A
         reader that falls behind loses the oldest samples to the history; write() never waits.
         DYNAMIC_REUSABLE: fastddsgen sizes an unbounded sequence for 100 elements, so a
         preallocated MarkerArray sample would be ~0.5 MB per history slot. -->
    <data_writer profile_name="sightline_ros2_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <!-- /tf: tf2's TransformBroadcaster publishes KEEP_LAST 100. -->
    <data_writer profile_name="sightline_ros2_tf_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <!-- /tf_static: tf2's StaticTransformBroadcaster, TRANSIENT_LOCAL KEEP_LAST 1, so a viewer
         that starts later still gets the target's frame. -->
    <data_writer profile_name="sightline_ros2_tf_static_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
  </profiles>
</dds>
