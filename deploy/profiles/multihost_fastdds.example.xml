<?xml version="1.0" encoding="UTF-8"?>
<!-- Example multi-host Fast DDS profile of host 192.0.2.10 with peer 192.0.2.11 (documentation
     addresses), as "deploy/launch.sh (peers 192.0.2.10,192.0.2.11, address 192.0.2.10)" generates it:
     unicast peers, no multicast, no shared memory. Use with STRIDE_FASTDDS_PROFILE=FILE. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>stride_unicast_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>12</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>192.0.2.10</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="stride_participant" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>stride_unicast_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>192.0.2.10</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>192.0.2.10</address></udpv4></locator>
            <locator><udpv4><address>192.0.2.11</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>192.0.2.10</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
