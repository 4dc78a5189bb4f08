<?xml version="1.0" encoding="UTF-8"?>
<!-- VIGOR-DDS default: every process on one host.
     Camera frames of the plain ImageFrame type go by data sharing (zero copy, see docs/results.md);
     everything else by a shared-memory transport sized for compact 5 MP frames. No packet leaves
     the host (issue 12): UDPv4 is kept on loopback only, for tools and other DDS vendors on this
     host; with 127.0.0.1 whitelisted Fast DDS 2.9 binds its sockets to 127.0.0.1 (discovery: to
     239.255.0.1, joined on lo only) and sends multicast on lo. Our processes find each other
     over shared memory alone as well. Checked by tests/dds_confinement. Selected with
     VIGOR_DDS_PROFILES or the dds-profiles option. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>vigor_shm</transport_id>
      <type>SHM</type>
      <!-- 4 compact 5 MP frames; the default 512 KiB segment stalls large frames. -->
      <segment_size>33554432</segment_size>
      <maxMessageSize>16777216</maxMessageSize>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>vigor_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="vigor_participant">
    <rtps>
      <userTransports>
        <transport_id>vigor_shm</transport_id>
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
