<?xml version="1.0" encoding="UTF-8"?>
<!-- stride default Cyclone DDS configuration of a participant with DDS Security: the same as
     cyclonedds_loopback.xml, but user data go by unicast (AllowMulticast spdp: multicast for
     participant discovery only). Fast DDS 2.9 aborts (an assertion in its statistics module,
     OutputTrafficManager.hpp:87) when it pairs a secure writer with a reader that advertises a
     multicast locator, which Cyclone readers do when multicast is allowed for data.

     The rest, as in cyclonedds_loopback.xml: loopback only, no packet leaves the host.
     multicast="true" makes Cyclone use multicast on lo (which does not advertise it); without it,
     discovery with Fast DDS takes seconds. ParticipantIndex auto gives each participant its own
     unicast discovery port, which Fast DDS's localhost initial peers reach.
     SPDPInterval 100ms: when Cyclone's first reply to a new Fast DDS participant is dropped (it
     arrives before Fast DDS is ready for it), the next one follows in 0.1 s instead of 1 s; on
     loopback the extra announcements cost nothing that matters.
     GenerateKeyhash true: Cyclone then puts the key hash in its discovery DATA, which Fast DDS 2.9
     needs to see that a deleted Cyclone writer is gone (without it the Fast DDS reader never
     unmatches). Every Cyclone profile that meets Fast DDS needs it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1" multicast="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <SPDPInterval>100ms</SPDPInterval>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <GenerateKeyhash>true</GenerateKeyhash>
    </Internal>
  </Domain>
</CycloneDDS>
