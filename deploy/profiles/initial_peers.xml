<?xml version="1.0" encoding="UTF-8" ?>
<!-- MagDot services on networks without multicast: discovery by unicast to
     known peers. Export FASTRTPS_DEFAULT_PROFILES_FILE=<this file> before
     starting every service and recorder (docs/services.md). Replace
     127.0.0.1 by this host's address, and list every other host's address
     under initialPeersList. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="magdot_initial_peers" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <!-- A participant silent this long is taken for dead. -->
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <!-- A unicast metatraffic locator of our own: no multicast at all.
               Port 0: the well-known port of the participant's index. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
