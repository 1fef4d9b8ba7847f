<?xml version="1.0" encoding="UTF-8" ?>
<!--
  The Fast DDS profile of the processes turboshaft starts (turboshaft.ros.environment): a
  participant announces itself every 0.5 s instead of Fast DDS's 3 s. A new participant is
  mostly answered at once by those already there; when it is not, it finds them only at their
  next announcement. Measured here (2026-12-25): 46 probes of a node sitting on a domain found
  it within 0.06 s 32 times and at 0.76-3.04 s the other 14; with this profile 30 probes found
  it within 0.66 s. A graph's start (the host's wait until every node has matched) took
  0.65-3.25 s, 2.6 s on average over six launches, and 0.60-0.85 s with it. The lease (how long
  a silent participant is kept) stays Fast DDS's 20 s.

  A writer with data not yet acknowledged repeats its heartbeat every 0.1 s instead of 3 s: a
  reader acknowledges (and asks again for a lost sample) when it hears one. A node's end waits for
  its subscribers' acknowledgements (turboshaft.ros.lifecycle); the host's last /clock waited for
  the next heartbeat, 0.53-2.44 s in three launches, and 0.04-0.08 s in four with it.

  Your own FASTRTPS_DEFAULT_PROFILES_FILE takes this one's place.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="turboshaft_discovery" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>20</sec></leaseDuration>
          <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
  <data_writer profile_name="turboshaft_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
    </times>
  </data_writer>
</profiles>
