"""The graph's DDS transport on one machine: UDPv4 on 127.0.0.1 (rwbr_common.dds_transport)."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from rwbr_common.dds_transport import PROFILE, localhost_udp

NS = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def test_a_graph_on_this_machine_gets_the_localhost_udp_profile():
    for env in ({}, {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_DOMAIN_ID": "7"}):
        out = localhost_udp(env)
        assert out["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "SUBNET"
        assert out["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(PROFILE)
        assert out.get("ROS_DOMAIN_ID") == env.get("ROS_DOMAIN_ID")
    assert "FASTRTPS_DEFAULT_PROFILES_FILE" not in env  # a copy: the input is left alone


def test_an_environment_that_chose_its_transport_or_a_network_is_left_alone():
    for env in (
        {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"},  # a robot and a PC
        {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "FASTDDS_BUILTIN_TRANSPORTS": "UDPv4"},
        {"FASTRTPS_DEFAULT_PROFILES_FILE": "/etc/my_profile.xml"},
        {"ROS_STATIC_PEERS": "192.168.1.20"},
    ):
        assert localhost_udp(env) == env


def test_the_profile_is_udp_on_the_loopback_only_with_unicast_discovery():
    root = ET.parse(PROFILE).getroot()
    desc = root.findall("f:transport_descriptors/f:transport_descriptor", NS)
    assert [d.findtext("f:type", namespaces=NS) for d in desc] == ["UDPv4"]
    assert [a.text for a in desc[0].findall("f:interfaceWhiteList/f:address", NS)] == ["127.0.0.1"]
    part = root.find("f:participant", NS)
    assert part is not None and part.get("is_default_profile") == "true"
    assert part.findtext("f:rtps/f:useBuiltinTransports", namespaces=NS) == "false"
    used = [t.text for t in part.findall("f:rtps/f:userTransports/f:transport_id", NS)]
    assert used == [desc[0].findtext("f:transport_id", namespaces=NS)]
    builtin = part.find("f:rtps/f:builtin", NS)
    assert builtin is not None
    assert builtin.find("f:metatrafficMulticastLocatorList", NS) is None  # no multicast
    for tag in ("metatrafficUnicastLocatorList", "initialPeersList"):
        addrs = builtin.findall(f"f:{tag}/f:locator/f:udpv4/f:address", NS)
        assert [a.text for a in addrs] == ["127.0.0.1"], tag
