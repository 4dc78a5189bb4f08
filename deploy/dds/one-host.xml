<?xml version="1.0" encoding="UTF-8"?>
<!-- VIGOR-DDS default: every process on one host, and no packet leaves it.
     Camera frames of the plain ImageFrame type go by data sharing (zero copy, chosen by the QoS in
     code, see docs/results.md); everything else, discovery included, by UDPv4 on loopback only:
     with 127.0.0.1 whitelisted Fast DDS 2.9 binds its sockets to 127.0.0.1 (discovery: to
     239.255.0.1, joined on lo only) and sends multicast on lo, so tools and other DDS vendors on
     this host see the topics too (checked by tests/dds_confinement).
     No shared-memory transport (issue 12): its ports are named by participant id, the next
     process takes the id of one that was SIGKILLed, and the peers went on writing to the dead
     port: a restarted pose_servo heard tracker/pose after 2.5 s (median), once not within 20 s;
     over UDP on loopback it hears it after 0.07 s (median), every time
     (`vigor_experiment crash_recovery`, docs/results.md).
     Selected with VIGOR_DDS_PROFILES or the dds-profiles option. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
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
