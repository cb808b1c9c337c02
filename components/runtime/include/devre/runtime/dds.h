#pragma once
// Fast DDS's API, for the code that speaks to the middleware itself: the runtime's sources, the
// tools that discover participants or write serialized samples, the tests and benchmarks that set
// bare Fast DDS beside the bus. A component does not include it: participant.h only names the
// middleware's classes, and its readers and writers reach them through src/ (a unit that included
// these headers compiled 2 s more for them).

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "devre/runtime/raw_type.h"
