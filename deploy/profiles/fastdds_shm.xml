<?xml version="1.0" encoding="UTF-8"?>
<!-- stride Fast DDS profile with shared memory: the loopback profile (fastdds_loopback.xml) plus
     Fast DDS's shared-memory transport (SHM). Participants on one host that both have it exchange
     data through /dev/shm segments; everything else (Cyclone DDS peers, which do not speak Fast
     DDS's SHM) still goes over UDPv4 on 127.0.0.1. This is the SHM *transport*, not data-sharing
     delivery, which stays off in stride::bus (see docs/bus.md). Discovery stays on UDP, exactly as
     in the loopback profile, so a Cyclone participant finds this one the same way.
     Select it with STRIDE_FASTDDS_PROFILE=deploy/profiles/fastdds_shm.xml or deploy/launch.sh
     --shm fast (docs/deploy.md, "Shared memory"). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>stride_shm</transport_id>
        <type>SHM</type>
        <!-- the largest stride message (HeightScan, ~20 KB) many times over -->
        <segment_size>2097152</segment_size>
        <port_queue_capacity>512</port_queue_capacity>
      </transport_descriptor>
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
          <transport_id>stride_shm</transport_id>
          <transport_id>stride_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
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
