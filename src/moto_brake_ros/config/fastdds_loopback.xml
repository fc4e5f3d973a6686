<?xml version="1.0" encoding="UTF-8" ?>
<!-- moto-brake's default Fast DDS profile (Fast DDS 2.14, ROS 2 Jazzy): every participant
     talks over UDPv4 on the loopback interface and shared memory only, so nothing on the
     network can reach the nodes. Used when FASTDDS_DEFAULT_PROFILES_FILE and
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
      <transport_descriptor>
        <transport_id>moto_brake_shm</transport_id>
        <type>SHM</type>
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
          <transport_id>moto_brake_shm</transport_id>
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
