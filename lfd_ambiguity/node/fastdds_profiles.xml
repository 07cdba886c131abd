<?xml version="1.0" encoding="UTF-8"?>
<!--
  The ambiguity node's Fast DDS profile (lfd_ambiguity/node/memory.py sets it unless you
  configured Fast DDS yourself). Readers are DYNAMIC: each sample's buffer is freed once the
  node took it, so a peer's oversized messages leave nothing behind. A reader holds at most 256
  samples (a burst, MAX_BURST): what a RELIABLE KEEP_ALL peer sends beyond them waits in the
  peer's writer (nothing is lost), and Fast DDS's scans of a reader's history, done on every
  sample and heartbeat it receives, stay short during a flood. Everything else is what
  rmw_fastrtps sets without a profile: writers PREALLOCATED_WITH_REALLOC, synchronous, no data
  sharing; discovery histories that may grow. The ROS QoS of each topic still applies.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="lfd_ambiguity_participant" is_default_profile="true">
      <rtps>
        <builtin>
          <readerHistoryMemoryPolicy>PREALLOCATED_WITH_REALLOC</readerHistoryMemoryPolicy>
          <writerHistoryMemoryPolicy>PREALLOCATED_WITH_REALLOC</writerHistoryMemoryPolicy>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="lfd_ambiguity_writer" is_default_profile="true">
      <qos>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="lfd_ambiguity_reader" is_default_profile="true">
      <topic>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>DYNAMIC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
