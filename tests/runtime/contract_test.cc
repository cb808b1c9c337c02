// The topic contract: QoS profiles, declared types, no topic literal outside topics.cc, and the
// IDL-driven decoder against the generated serializers for every type.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "devre/runtime/introspect.h"
#include "devre/runtime/topics.h"
#include "missionPubSubTypes.h"
#include "process.h"

namespace devre {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
const std::filesystem::path kSource = DEVRE_SOURCE_DIR;
// The page's one module of topic names (the console's tests import it too).
const char* const kConsoleContract = "bridge/web/console/src/contract.js";

// Every typed topic, for tests that need the generated types.
const auto kTyped = std::make_tuple(
    &topics::kSimState, &topics::kSimThrusters, &topics::kSimClock, &topics::kCompass, &topics::kWaterSpeed,
    &topics::kDepthPressure, &topics::kBottlePressure, &topics::kSonar, &topics::kThrusterCommand,
    &topics::kNavState, &topics::kNavCalibration, &topics::kSetpoint, &topics::kBehaviors,
    &topics::kBehaviorStatus, &topics::kMissionPlan, &topics::kMissionStatus, &topics::kMissionEvents,
    &topics::kMissionRequest, &topics::kLocalMap, &topics::kTeleop, &topics::kCalibrationCommand,
    &topics::kSources, &topics::kHealth, &topics::kLockstep, &topics::kSimContact,
    &topics::kRecorderCommand, &topics::kFaults, &topics::kLeak, &topics::kSafetyStatus, &topics::kSafetyRequest,
    &topics::kAcousticTx, &topics::kAcousticRx);

template <typename F>
void for_each_typed(F&& f) {
  std::apply([&](auto... t) { (f(*t), ...); }, kTyped);
}

TEST(Contract, TypedListCoversEveryTopic) {
  std::size_t n = 0;
  for_each_typed([&](const auto&) { ++n; });
  EXPECT_EQ(n, topics::all().size());
}

TEST(Contract, TopicNamesAreUniqueAndWellFormed) {
  std::set<std::string_view> names;
  for (const auto& t : topics::all()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_NE(t.name.find('/'), std::string_view::npos) << t.name;
    EXPECT_FALSE(t.summary.empty()) << t.name;
  }
  EXPECT_NE(topics::find("sim/state"), nullptr);  // the lookup, not a declaration: see below
}

TEST(Contract, DeclaredTypeNamesMatchTheGeneratedTypes) {
  for_each_typed([](const auto& topic) {
    const std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(topic.make_type());
    EXPECT_EQ(std::string(type->getName()), std::string(topic.info.type_name)) << topic.info.name;
  });
}

TEST(Contract, ProfilesFileLoadsAndHoldsEveryDeclaredProfile) {
  auto* factory = DomainParticipantFactory::get_instance();
  ASSERT_EQ(factory->load_XML_profiles_file((kSource / "idl/qos/profiles.xml").string()), ReturnCode_t::RETCODE_OK);
  for (const char* p : {"devre.participant.local", "devre.participant.lab"}) {
    eprosima::fastdds::dds::DomainParticipantQos pq;
    EXPECT_EQ(factory->get_participant_qos_from_profile(p, pq), ReturnCode_t::RETCODE_OK) << p;
  }
  // Endpoint profiles are read through a publisher and a subscriber (Fast DDS 2.9's API).
  eprosima::fastdds::dds::DomainParticipantQos pq;
  ASSERT_EQ(factory->get_participant_qos_from_profile("devre.participant.local", pq), ReturnCode_t::RETCODE_OK);
  auto* participant = factory->create_participant(std::stoi(test::domain()), pq);
  ASSERT_NE(participant, nullptr);
  auto* publisher = participant->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  auto* subscriber = participant->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  for (const auto& t : topics::all()) {
    eprosima::fastdds::dds::DataWriterQos wq;
    eprosima::fastdds::dds::DataReaderQos rq;
    EXPECT_EQ(publisher->get_datawriter_qos_from_profile(std::string(t.profile), wq), ReturnCode_t::RETCODE_OK)
        << t.name << " writer profile " << t.profile;
    EXPECT_EQ(subscriber->get_datareader_qos_from_profile(std::string(t.profile), rq), ReturnCode_t::RETCODE_OK)
        << t.name << " reader profile " << t.profile;
    // A writer and a reader of the same profile must match.
    EXPECT_GE(wq.reliability().kind, rq.reliability().kind) << t.name;
    EXPECT_GE(wq.durability().kind, rq.durability().kind) << t.name;
  }
  // The profile semantics the contract promises.
  eprosima::fastdds::dds::DataWriterQos latched, safety, sensor;
  publisher->get_datawriter_qos_from_profile(std::string(qos::kLatched), latched);
  publisher->get_datawriter_qos_from_profile(std::string(qos::kSafety), safety);
  publisher->get_datawriter_qos_from_profile(std::string(qos::kSensor), sensor);
  EXPECT_EQ(latched.durability().kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(latched.reliability().kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(sensor.reliability().kind, eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(safety.deadline().period.seconds, 0);
  EXPECT_EQ(safety.deadline().period.nanosec, 250000000u);
  EXPECT_EQ(safety.liveliness().kind, eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
  EXPECT_EQ(safety.liveliness().lease_duration.nanosec, 500000000u);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
}

// No topic name is written as a string literal outside the one file that declares them (and,
// for the console's JavaScript and its tests, the one module that names them for the page).
TEST(Contract, NoTopicLiteralOutsideTopicsCc) {
  const std::set<std::string> code{".h", ".hpp", ".cc", ".cpp", ".cxx", ".js", ".mjs", ".ts", ".py", ".sh", ".html"};
  const auto declaring = (kSource / "components/runtime/src/topics.cc").lexically_normal();
  const auto declaring_js = (kSource / kConsoleContract).lexically_normal();
  std::vector<std::string> offenders;
  std::size_t scanned = 0;
  for (const char* dir : {"components", "bridge", "tests", "deploy"}) {
    if (!std::filesystem::exists(kSource / dir)) continue;
    for (const auto& e : std::filesystem::recursive_directory_iterator(kSource / dir)) {
      if (!e.is_regular_file() || code.count(e.path().extension().string()) == 0) continue;
      if (e.path().string().find("node_modules") != std::string::npos) continue;
      if (e.path().lexically_normal() == declaring || e.path().lexically_normal() == declaring_js) continue;
      if (e.path().string().find("/dist/") != std::string::npos) continue;  // a built bundle
      std::ifstream in(e.path());
      std::stringstream text;
      text << in.rdbuf();
      const std::string s = text.str();
      ++scanned;
      for (const auto& t : topics::all()) {
        for (const char q : {'"', '\'', '`'}) {
          const std::string literal = q + std::string(t.name) + q;
          if (s.find(literal) != std::string::npos) offenders.push_back(e.path().string() + ": " + literal);
        }
      }
    }
  }
  EXPECT_GT(scanned, 10u);
  // This file names one topic in a lookup, on purpose, to prove the check can fail.
  ASSERT_EQ(offenders.size(), 1u) << ::testing::PrintToString(offenders);
  EXPECT_NE(offenders[0].find("contract_test.cc"), std::string::npos);
}

// The console's names of topics are the registry's: each one the page's contract module writes
// is a declared topic, written once.
TEST(Contract, TheConsolesTopicNamesAreTheRegistrys) {
  std::ifstream in(kSource / kConsoleContract);
  ASSERT_TRUE(in) << kConsoleContract;
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const auto begin = all.find("export const TOPICS = {");
  ASSERT_NE(begin, std::string::npos) << kConsoleContract << " has no `export const TOPICS = {`";
  const std::string s = all.substr(begin, all.find("};", begin) - begin);
  const std::regex literal("\"([a-z_]+/[a-z_]+)\"");
  std::map<std::string, int> named;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), literal); it != std::sregex_iterator(); ++it) ++named[(*it)[1]];
  EXPECT_GE(named.size(), 20u);
  for (const auto& [name, count] : named) {
    EXPECT_NE(topics::find(name), nullptr) << kConsoleContract << " names '" << name << "', which is not a topic";
    EXPECT_EQ(count, 1) << kConsoleContract << " writes '" << name << "' " << count << " times";
  }
}

// Serializes with the generated code, decodes with the IDL-driven decoder.
template <typename Topic>
nlohmann::ordered_json round_trip(const Topic& topic, typename Topic::Type& sample, std::size_t* length = nullptr) {
  const std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(topic.make_type());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(&sample)() + 64);
  EXPECT_TRUE(type->serialize(&sample, &payload));
  if (length != nullptr) *length = payload.length;
  const introspect::Type* t = introspect::TypeLibrary::embedded().find(topic.info.type_name);
  EXPECT_NE(t, nullptr) << topic.info.type_name;
  if (t == nullptr) return {};
  return introspect::decode(*t, payload.data, payload.length);
}

TEST(Introspection, EveryTypeDecodesAndConsumesTheWholePayload) {
  for_each_typed([](const auto& topic) {
    typename std::decay_t<decltype(topic)>::Type sample;
    sample.header().source_id("x");
    const nlohmann::ordered_json j = round_trip(topic, sample);
    ASSERT_TRUE(j.is_object()) << topic.info.name;
    EXPECT_EQ(j["header"]["source_id"], "x") << topic.info.name;
    // A truncated payload must be reported, not read past.
    const std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(topic.make_type());
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(&sample)() + 64);
    type->serialize(&sample, &payload);
    const auto* t = introspect::TypeLibrary::embedded().find(topic.info.type_name);
    EXPECT_THROW(introspect::decode(*t, payload.data, payload.length - 1), introspect::DecodeError) << topic.info.name;
  });
}

TEST(Introspection, DecodesValuesOfNestedTypes) {
  nav::NavState nav;
  nav.header().stamp_ns(123456789012345);
  nav.header().seq(7);
  nav.header().source(common::SOURCE_VIRTUAL);
  nav.depth_m(3.25);
  nav.covariance()[35] = 0.5;
  nav.depth_calibrated(true);
  auto j = round_trip(topics::kNavState, nav);
  EXPECT_EQ(j["header"]["stamp_ns"], 123456789012345);
  EXPECT_EQ(j["header"]["seq"], 7);
  EXPECT_EQ(j["header"]["source"], "SOURCE_VIRTUAL");
  EXPECT_EQ(j["depth_m"], 3.25);
  EXPECT_EQ(j["covariance"].size(), 36u);
  EXPECT_EQ(j["covariance"][35], 0.5);
  EXPECT_EQ(j["depth_calibrated"], true);

  mission::MissionPlan plan;
  plan.mission_id("dock");
  plan.revision(3);
  mission::Task task;
  task.id("t1");
  task.kind(mission::TASK_CIRCUMNAVIGATE);
  task.target_E_m().y(33.0);
  control::BehaviorActivation b;
  b.name("avoid");
  b.enabled(true);
  common::Parameter p;
  p.key("standoff_m");
  p.value(2.5);
  b.parameters().push_back(p);
  task.behaviors().push_back(b);
  plan.tasks().push_back(task);
  mission::Transition tr;
  tr.from("t1");
  tr.on(mission::EVENT_TIMEOUT);
  plan.transitions().push_back(tr);
  j = round_trip(topics::kMissionPlan, plan);
  EXPECT_EQ(j["revision"], 3);
  EXPECT_EQ(j["tasks"][0]["kind"], "TASK_CIRCUMNAVIGATE");
  EXPECT_EQ(j["tasks"][0]["target_E_m"]["y"], 33.0);
  EXPECT_EQ(j["tasks"][0]["behaviors"][0]["parameters"][0]["key"], "standoff_m");
  EXPECT_EQ(j["tasks"][0]["behaviors"][0]["parameters"][0]["value"], 2.5);
  EXPECT_EQ(j["transitions"][0]["on"], "EVENT_TIMEOUT");
  EXPECT_EQ(j["transitions"][0]["to"], "");

  world::LocalMap map;
  map.size_x(3);
  map.size_y(2);
  map.occupancy({0, 50, 100, 255, 1, 2});
  j = round_trip(topics::kLocalMap, map);
  EXPECT_EQ(j["occupancy"], nlohmann::ordered_json::array({0, 50, 100, 255, 1, 2}));

  sim::AppliedThrusters thr;
  thr.omega_radps({1.5, -2.5});
  thr.limited({true, false});
  j = round_trip(topics::kSimThrusters, thr);
  EXPECT_EQ(j["omega_radps"][1], -2.5);
  EXPECT_EQ(j["limited"][0], true);
}

TEST(Introspection, TextRenderingIsReadable) {
  sensors::Heading h;
  h.heading_deg(359.5);
  h.header().source_id("compass1");
  const std::string text = introspect::to_text(round_trip(topics::kCompass, h));
  EXPECT_NE(text.find("heading_deg: 359.5"), std::string::npos) << text;
  EXPECT_NE(text.find("  source_id: \"compass1\""), std::string::npos) << text;
}

TEST(Introspection, EncodeIsTheInverseOfDecodeAndTheGeneratedCodeReadsIt) {
  const auto* t = introspect::TypeLibrary::embedded().find(topics::kMissionPlan.info.type_name);
  const nlohmann::ordered_json in = {
      {"header", {{"stamp_ns", 42}, {"seq", 3}, {"source", "SOURCE_REPLAY"}, {"source_id", "rec"}}},
      {"mission_id", "dock"},
      {"tasks", {{{"id", "t1"}, {"kind", "TASK_GOTO"}, {"target_E_m", {{"x", 35.0}, {"y", 10.0}}}}}}};
  const auto bytes = introspect::encode(*t, in);
  const auto out = introspect::decode(*t, bytes.data(), bytes.size());
  EXPECT_EQ(out["tasks"][0]["target_E_m"]["x"], 35.0);
  EXPECT_EQ(out["tasks"][0]["kind"], "TASK_GOTO");
  EXPECT_EQ(out["header"]["source"], "SOURCE_REPLAY");
  EXPECT_EQ(out["revision"], 0);  // absent: zero
  // The generated deserializer reads the same bytes.
  mission::MissionPlanPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  mission::MissionPlan plan;
  ASSERT_TRUE(type.deserialize(&payload, &plan));
  EXPECT_EQ(plan.mission_id(), "dock");
  ASSERT_EQ(plan.tasks().size(), 1u);
  EXPECT_EQ(plan.tasks()[0].target_E_m().y(), 10.0);
  EXPECT_EQ(plan.header().seq(), 3u);
}

TEST(Introspection, EncodeNamesTheBadField) {
  const auto* t = introspect::TypeLibrary::embedded().find(topics::kTeleop.info.type_name);
  auto what = [&](const nlohmann::ordered_json& j) {
    try {
      introspect::encode(*t, j);
    } catch (const introspect::EncodeError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(what({{"surge", "fast"}}), "surge: expected a number, got \"fast\"");
  EXPECT_NE(what({{"warp", 1}}).find("warp: unknown field of devre::control::Teleop (allowed: header, deadman"),
            std::string::npos);
  EXPECT_EQ(what({{"header", {{"source", "SOURCE_MAGIC"}}}}),
            "header.source: unknown enumerator \"SOURCE_MAGIC\" (allowed: SOURCE_REAL, SOURCE_VIRTUAL, SOURCE_REPLAY)");
  EXPECT_EQ(what({{"header", {{"seq", -1}}}}), "header.seq: out of range: -1");
}

TEST(Introspection, ParserReportsFileAndLine) {
  introspect::TypeLibrary lib;
  try {
    lib.parse("module m {\n struct S {\n  nosuchtype x;\n };\n};\n", "bad.idl");
    FAIL() << "no error";
  } catch (const introspect::IdlError& e) {
    EXPECT_EQ(std::string(e.what()), "bad.idl:3: unknown type 'nosuchtype'");
  }
}

}  // namespace
}  // namespace devre
