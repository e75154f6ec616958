<?xml version="1.0" encoding="UTF-8"?>
<!-- The DDS of tether's tests: loopback only, no multicast, the peers found by unicast on
     localhost (participant indices 0..40 of the domain's ports). Set through CYCLONEDDS_URI in
     the tests' environment (tests/ros2/dds/CMakeLists.txt). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="localhost"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
