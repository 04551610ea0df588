<?xml version="1.0" encoding="UTF-8" ?>
<!-- MagDot services as clients of a Discovery Server (no multicast): start
     the server first, e.g. `fastdds discovery --server-id 0 --ip-address
     127.0.0.1 --port 11811` (Debian's fastdds-tools), then export
     FASTRTPS_DEFAULT_PROFILES_FILE=<this file> for every service and
     recorder. The prefix below is the one `--server-id 0` gives. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="magdot_discovery_client" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SUPER_CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
