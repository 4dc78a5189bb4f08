<?xml version="1.0" encoding="UTF-8"?>
<!-- VIGOR-DDS on two hosts, the control PC's profile (docs/deployment.md, "Two machines").
     The addresses are the example cell network's: this host 10.10.2.2, the vision PC 10.10.1.2.
     Replace both with yours (the tests run these files as they are, in network namespaces that
     carry these addresses).
     - Interfaces named, never left open: UDPv4 on this host's cell address only (without a list
       Fast DDS joins the discovery multicast group on every interface). Processes on this host
       reach each other through that address too; camera frames between them go by data sharing.
     - Discovery by unicast to initial peers (this host and the other), so it works where the
       cell network carries no multicast (a routed or filtered network); maxInitialPeersRange
       covers the participants one host runs (components, launcher, tools). A participant
       announces itself every second to both hosts and is dropped 10 s after its last
       announcement: after a link cut of more than 10 s the two sides find each other again
       within about a second of the link coming back.
     - Messages no larger than 1400 bytes: a sample is cut into RTPS fragments that each fit one
       Ethernet frame, instead of 64 KB messages the kernel splits into 45 IP fragments, one of
       which lost loses all 45 (a reliable topic then resends one frame, not 64 KB).
     - 4 MiB socket buffers (raise net.core.rmem_max/wmem_max to match, docs/deployment.md).
     No shared-memory transport, as in one-host.xml. Networks without any route for unicast
     discovery use a discovery server instead: ROS_DISCOVERY_SERVER (docs/deployment.md). -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vigor_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <maxMessageSize>1400</maxMessageSize>
      <maxInitialPeersRange>32</maxInitialPeersRange>
      <interfaceWhiteList><address>10.10.2.2</address></interfaceWhiteList>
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
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          <leaseDuration><sec>10</sec></leaseDuration>
        </discovery_config>
        <initialPeersList>
          <locator><udpv4><address>10.10.2.2</address></udpv4></locator>
          <locator><udpv4><address>10.10.1.2</address></udpv4></locator>
        </initialPeersList>
      </builtin>
    </rtps>
  </participant>
</profiles>
