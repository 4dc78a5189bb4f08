<?xml version="1.0" encoding="UTF-8"?>
<!-- VIGOR-DDS on more than one host (docs/deployment.md, "Two machines"): as one-host.xml, but
     UDPv4 also on the cell network's interface, so that processes and tools on other hosts see
     the topics. The interfaces are named, never left open: without a list Fast DDS joins the
     discovery multicast group on every interface of the host. As shipped it names loopback only
     (it then behaves as one-host.xml); add this host's address on the cell network below. Participants on the same host still use
     data sharing for camera frames; like one-host.xml there is no shared-memory transport (a
     restarted process could stay deaf to a peer's port, see one-host.xml).
     Select it on every host with VIGOR_DDS_PROFILES=deploy/dds/multi-host.xml or the
     dds-profiles option. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vigor_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
        <!-- this host's address on the cell network, e.g. <address>10.10.0.2</address> -->
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="vigor_participant">
    <rtps>
      <userTransports>
        <transport_id>vigor_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <!-- Announce every second (default 3 s): a participant that starts late, or whose
               first announcements were missed, is found within about 1 s. -->
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          <leaseDuration><sec>10</sec></leaseDuration>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
