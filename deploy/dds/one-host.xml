<?xml version="1.0" encoding="UTF-8"?>
<!-- VIGOR-DDS default: every process on one host.
     Camera frames of the plain ImageFrame type go by data sharing (zero copy, see docs/results.md);
     everything else by a shared-memory transport sized for compact 5 MP frames, with UDPv4 kept
     for tools on other hosts. Selected with VIGOR_DDS_PROFILES or --dds-profiles. -->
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
