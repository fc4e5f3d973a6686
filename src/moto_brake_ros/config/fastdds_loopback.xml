<?xml version="1.0" encoding="UTF-8" ?>
<!-- moto-brake's default Fast DDS profile (Fast DDS 2.14, ROS 2 Jazzy): every participant
     talks over UDPv4 on the loopback interface only, so nothing on the network can reach
     the nodes. No shared-memory transport: a participant killed with SIGKILL can leave
     another one's shared-memory reception stopped for good (Fast DDS issue #5469, open
     for 2.14.3; seen here as a controller that never received another sample after a
     recorder was killed mid-run). On loopback UDP the latency and lockstep speed of
     bench/ros_speed.py were the same within the run-to-run spread. Used when FASTDDS_DEFAULT_PROFILES_FILE and
     FASTRTPS_DEFAULT_PROFILES_FILE are both unset (moto_brake_ros.ros_env, env.sh);
     set either to use a profile of your own. docs/ros-interface.md, "Faults". -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>moto_brake_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- rmw_fastrtps's LOCALHOST range allows as many participants per host -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="moto_brake_loopback" is_default_profile="true">
      <rtps>
        <builtin>
          <!-- discovery by unicast to this host's well-known ports (port 0: the default
               port of each participant id), no multicast: what LOCALHOST does -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>moto_brake_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <!-- Every writer heartbeats every 50 ms (Fast DDS: 3 s). A reliable reader that lost a
         sample (a shared-memory queue full while its process wrote a bag file) holds the
         later ones until the writer's next heartbeat lets it ask for the lost one again.
         A 1 kHz writer piggybacks heartbeats on its data, but a slow one (/clock every
         10 ms, a set-point a few times a run) left a recorder without its last 3 s: the
         run was over and the simulator gone before the repair. -->
    <data_writer profile_name="moto_brake_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>50000000</nanosec>
        </heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
