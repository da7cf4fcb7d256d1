<?xml version="1.0" encoding="UTF-8"?>
<!-- omniexec's default Cyclone DDS configuration: interface lo, no multicast,
     unicast discovery to 127.0.0.1. Used when neither CYCLONEDDS_URI nor the
     scenario's dds.config is set.
     What it sends stays on this host (Cyclone's one transmit socket is bound
     to 127.0.0.1). What it receives does not: Cyclone DDS 0.10 binds its two
     receive sockets to 0.0.0.0 whatever interface is selected (UDP ports
     7410 + 250 d + 2 i and 7411 + 250 d + 2 i for domain d and participant
     index i), and no option of 0.10 binds them to 127.0.0.1, so a packet
     from another host to those ports reaches Cyclone. Firewall them on a
     host with a network (docs/dds.md, "What is bound, what is reachable").
     For a real network copy this file, name your interface and add peers
     (core/dds/README.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
