<?xml version="1.0" encoding="UTF-8"?>
<!-- Example multi-host Cyclone DDS profile of host 192.0.2.10 with peer 192.0.2.11 (documentation
     addresses), as "deploy/launch.sh (peers 192.0.2.10,192.0.2.11, address 192.0.2.10)" generates it:
     unicast peers, no multicast. Use with STRIDE_CYCLONEDDS_PROFILE=FILE. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="192.0.2.10"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <SPDPInterval>100ms</SPDPInterval>
      <MaxAutoParticipantIndex>11</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.0.2.10"/>
        <Peer address="192.0.2.11"/>
      </Peers>
    </Discovery>
    <Internal>
      <GenerateKeyhash>true</GenerateKeyhash>
    </Internal>
  </Domain>
</CycloneDDS>
