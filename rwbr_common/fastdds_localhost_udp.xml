<?xml version="1.0" encoding="UTF-8" ?>
<!-- rwbr's default Fast DDS participant for a graph on one machine (rwbr_common/dds_transport.py):
     what rmw_fastrtps sets up under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (unicast discovery
     to the participant ports of 127.0.0.1, no multicast), minus the shared-memory transport.
     With shared memory a process's publishing thread was seen to sleep ~0.33 s, holding a DDS
     lock, when another participant joined the domain: a control loop stalled and the robot
     swung (docs/nodes.md). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>rwbr_localhost_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
      <!-- the participant ports of 127.0.0.1 that discovery announces to, as rmw_fastrtps's
           LOCALHOST range: about the number of ROS processes on the machine -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
      <!-- 4 MiB socket buffers (the OS caps them at net.core.[rw]mem_max): with the 208 KiB
           default, discovery bursts of a 10-participant fleet overflowed a receive buffer
           (UDP RcvbufErrors counted) -->
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="rwbr_localhost_udp" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <!-- announce for 2 s after start (not 0.5 s) and every second after (not 3 s): a
               participant that another one's first announcements missed is found within a
               second, not up to 3 s late (a recorder lost a graph's first 2 s of two topics) -->
          <initialAnnouncements>
            <count>20</count>
            <period>
              <sec>0</sec>
              <nanosec>100000000</nanosec>
            </period>
          </initialAnnouncements>
          <leaseAnnouncement>
            <sec>1</sec>
          </leaseAnnouncement>
        </discovery_config>
        <!-- a unicast metatraffic locator and no multicast one; peers found at 127.0.0.1 -->
        <metatrafficUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </metatrafficUnicastLocatorList>
        <initialPeersList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </initialPeersList>
      </builtin>
      <userTransports>
        <transport_id>rwbr_localhost_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
