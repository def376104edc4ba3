<?xml version="1.0" encoding="UTF-8"?>
<!-- stride default Fast DDS profile: loopback only, no packet leaves the host.
     UDPv4 restricted to 127.0.0.1 (no shared memory, so Fast DDS and Cyclone DDS processes take the
     same path); discovery by unicast to the local participant ports plus multicast on lo, so a
     Cyclone participant (ParticipantIndex auto, multicast on lo) is found within milliseconds.
     leaseAnnouncement 0.2 s (Fast DDS's default is 3 s): a Fast DDS participant that starts next to
     a running one learns of it from that one's next announcement; with 3 s a late joiner (an
     observer, a restarted service) waited up to 3 s, in 2 of 8 starts longer than 2.5 s
     (docs/bus.md, Transport profiles). On loopback the extra announcements cost nothing that matters.
     stride::bus loads this file before any QoS is read and uses participant profile
     "stride_participant"; a replacement profile file must define that profile name. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>stride_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="stride_participant">
      <rtps>
        <userTransports>
          <transport_id>stride_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>200000000</nanosec>
            </leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
            <locator>
              <udpv4>
                <address>239.255.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <participantID>-1</participantID>
      </rtps>
    </participant>
  </profiles>
</dds>
