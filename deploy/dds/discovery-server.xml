<?xml version="1.0" encoding="UTF-8"?>
<!-- The Fast DDS discovery server of a two-host cell, on the control PC (docs/deployment.md, "Two
     machines", the discovery-server variant):
       fast-discovery-server -x deploy/dds/discovery-server.xml
     (deploy/systemd/vigor-discovery.service), with ROS_DISCOVERY_SERVER=10.10.2.2:11811 for every
     process on both hosts. Server id 0 (its GUID prefix is the one ROS_DISCOVERY_SERVER's first
     entry stands for), listening on the control PC's cell address, port 11811; replace the
     address with yours, here and in control-pc.xml.
     The transport is the cell's own (UDPv4 on the cell address only, no shared memory): a server
     with Fast DDS's default transports answers the clients on its own host over shared memory,
     which the cell's profiles do not have, and they never discover each other (measured). -->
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
  <participant profile_name="vigor_discovery_server" is_default_profile="true">
    <rtps>
      <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
      <userTransports>
        <transport_id>vigor_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <builtin>
        <discovery_config>
          <discoveryProtocol>SERVER</discoveryProtocol>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          <leaseDuration><sec>10</sec></leaseDuration>
        </discovery_config>
          <metatrafficUnicastLocatorList>
          <locator><udpv4><address>10.10.2.2</address><port>11811</port></udpv4></locator>
        </metatrafficUnicastLocatorList>
      </builtin>
    </rtps>
  </participant>
</profiles>
