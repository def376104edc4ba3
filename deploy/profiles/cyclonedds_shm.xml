<?xml version="1.0" encoding="UTF-8"?>
<!-- stride Cyclone DDS profile with shared memory: the loopback profile (cyclonedds_loopback.xml)
     plus Cyclone's iceoryx transport. Debian's Cyclone DDS 0.10 is built against iceoryx 2.0, whose
     daemon RouDi (iox-roudi, Debian package iceoryx) must run on the host first: deploy/launch.sh
     --shm cyclone starts and stops it (deploy/lib/shm.sh), and stride::bus refuses this profile with
     a one-line error when no RouDi answers. Cyclone uses iceoryx only between Cyclone endpoints on
     this host whose QoS iceoryx can serve (keep-last, volatile or transient-local with a short
     history, and no deadline: see docs/bus.md, "Shared memory"); all others, and every Fast DDS
     peer, go over UDP on 127.0.0.1 as with the loopback profile, whose settings (AllowMulticast
     spdp included) this file repeats. -->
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
    <SharedMemory>
      <Enable>true</Enable>
      <LogLevel>warn</LogLevel>
    </SharedMemory>
  </Domain>
</CycloneDDS>
