<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS profile every afti_fcs process loads (afti_fcs/wire/dds_profile.py), unless
  FASTRTPS_DEFAULT_PROFILES_FILE or FASTDDS_DEFAULT_PROFILES_FILE names another.

  Why: opening another process's shared-memory port (Fast DDS 2.14, SharedMemGlobal.hpp,
  Port::healthy_check) sleeps port_wait_timeout_ms = healthy_check_timeout_ms / 3 whenever a listener
  of that port has not woken since the port's watchdog last looked, and the send to that process waits
  behind it. With the default 1000 ms that is a 333 ms stall: measured here as 300-353 ms gaps in the
  real-time loop's commands when a standby controller joined mid-run (about one join in four), and at
  a run's first samples. A port is opened once per pair of processes, so the loop pays it at its start
  and whenever a participant joins.

  healthy_check_timeout_ms 90: the sleep is 30 ms (1.5 frames at T = 0.02 s). The cost: a listener
  thread wakes every 30 ms instead of 333 ms, and a waiting listener that is not scheduled for about
  60 ms is taken for a dead process and its port rebuilt (1000 ms: about 670 ms).

  Under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, rmw_fastrtps (Jazzy, participant.cpp) appends its own
  shared-memory and UDPv4 transports to the ones named here; this one is registered first, so it
  creates the process's ports and its sender is the one used (SharedMemTransport::OpenOutputChannel
  reuses any shared-memory sender).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
        <transport_descriptor>
            <transport_id>afti_fcs_shm</transport_id>
            <type>SHM</type>
            <healthy_check_timeout_ms>90</healthy_check_timeout_ms>
        </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="afti_fcs_participant" is_default_profile="true">
        <rtps>
            <userTransports>
                <transport_id>afti_fcs_shm</transport_id>
            </userTransports>
        </rtps>
    </participant>
</profiles>
