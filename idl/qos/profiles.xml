<?xml version="1.0" encoding="UTF-8"?>
<!--
  DEVRE QoS profiles. Loaded once by every DEVRE process; every participant, data writer and
  data reader is created from one of these profiles. Each topic names its profile in
  components/runtime/src/topics.cc (the one place that declares topics).

  Endpoint profiles (writer and reader of the same name are compatible by construction):
    sensor   best effort, volatile, keep last 5     raw sensor streams: a late sample is worthless
    state    reliable, volatile, keep last 1        estimates and truth: the latest value matters
    command  reliable, volatile, keep last 10       commands and requests: none may be lost
    event    reliable, volatile, keep last 32       events and heartbeats from many writers
    latched  reliable, transient local, keep last 1 configuration: late joiners get the one in force
    safety   reliable, volatile, keep last 1, deadline 250 ms, manual-by-topic liveliness 0.5 s
             (every write asserts it): actuator set points and teleoperation; silence means
             stop, and the actuator acts on the missed deadline or lost liveliness itself
  Every reliable writer heartbeats every 0.1 s (in lockstep too), so that a sample sent while a
  new reader was still discovering its writer is repaired at once rather than after 3 s.

  The local UDP transport asks for 4 MiB socket buffers: a large sample (a local map, a 1 MiB
  recording message) crosses it as 64 KB fragments, and the kernel's default 208 KiB buffers
  drop them under load. Linux grants at most net.core.rmem_max / wmem_max (deploy/setup.sh
  raises them to 4 MiB).

  Participant profiles:
    devre.participant.local  everything on this machine: user data through shared memory,
                             discovery by unicast to 127.0.0.1 (UDP on loopback only: nothing
                             leaves the host)
                             A lockstep `devre run`, every participant of the run in one
                             process, takes this profile without its shared-memory transport
                             (Network::kProcess, components/runtime/src/bus.cc): their data goes
                             from writer to reader inside the process; tools in other processes
                             reach them over UDP on loopback (15 participants without segments
                             to zero start 0.17 s sooner: virtual_depth 0.77 s against 0.89 s)
    devre.participant.lab    a lab of several machines: default transports, multicast discovery
                             (or a discovery server given by ROS_DISCOVERY_SERVER)
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>devre_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- initial peers probe this many participant indices per host: room for the largest
             scenario (16 components), a console and the tools beside it on one domain. Each
             participant re-announces itself to all of them whenever it discovers another, so
             a run pays participants^2 x this range datagrams (64 cost virtual_depth's start
             about 25 ms more) -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>devre_shm</transport_id>
        <type>SHM</type>
        <!-- 1 MiB: the default 512 KiB lost most 1 MiB samples at 100/s (bench_recorder: 76 of
             500 reached a bare subscriber), 1 MiB and 4 MiB none; each participant zeroes its
             segment at start, 14 of 4 MiB cost virtual_depth 0.25 s more than of 512 KiB, of
             1 MiB 0.08 s -->
        <segment_size>1048576</segment_size>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="devre.participant.local">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <!-- No defaultUnicastLocatorList: each transport offers its own, so that user data goes
             through shared memory between the processes of this machine (a list of UDP
             locators here would leave the shared-memory transport with nothing to carry) and
             UDP on loopback stays for what cannot (another participant without it). -->
        <userTransports>
          <transport_id>devre_shm</transport_id>
          <transport_id>devre_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="devre.participant.lab">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>2</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- sensor -->
    <data_writer profile_name="sensor">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="sensor">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- state -->
    <data_writer profile_name="state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- a sample the reader dropped while it was still discovering this writer is sent again at
           the next heartbeat: 0.1 s, not Fast DDS's default 3 s -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- command -->
    <data_writer profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- a sample the reader dropped while it was still discovering this writer is sent again at
           the next heartbeat: 0.1 s, not Fast DDS's default 3 s -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- event -->
    <data_writer profile_name="event">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <!-- a sample the reader dropped while it was still discovering this writer is sent again at
           the next heartbeat: 0.1 s, not Fast DDS's default 3 s -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="event">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- latched -->
    <data_writer profile_name="latched">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <!-- a sample the reader dropped while it was still discovering this writer is sent again at
           the next heartbeat: 0.1 s, not Fast DDS's default 3 s -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="latched">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- safety -->
    <data_writer profile_name="safety">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <!-- a sample the reader dropped while it was still discovering this writer is sent again at
           the next heartbeat: 0.1 s, not Fast DDS's default 3 s -->
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="safety">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>250000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>500000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
