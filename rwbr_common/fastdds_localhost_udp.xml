<?xml version="1.0" encoding="UTF-8" ?>
<!-- rwbr's default Fast DDS transport for a graph on one machine (rwbr_common/dds_transport.py):
     UDPv4 on 127.0.0.1 only, no shared memory. With Fast DDS's shared-memory transport a
     process's publishing thread was seen to sleep ~0.33 s, holding a DDS lock, when another
     participant joined the domain: a control loop stalled and the robot swung (docs/nodes.md). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>rwbr_localhost_udp</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="rwbr_localhost_udp" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>rwbr_localhost_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
