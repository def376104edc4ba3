<?xml version="1.0" encoding="UTF-8"?>
<!-- stride default Cyclone DDS configuration: loopback only, no packet leaves the host.
     multicast="true" makes Cyclone use multicast on lo (which does not advertise it); without it,
     discovery with Fast DDS takes seconds. ParticipantIndex auto gives each participant its own
     unicast discovery port, which Fast DDS's localhost initial peers reach. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="true"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
