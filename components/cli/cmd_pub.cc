#include <iostream>
#include <limits>
#include <thread>

#include "commands.h"
#include "devre/runtime/dds.h"
#include "devre/runtime/security.h"
#include "devre/runtime/host.h"
#include "devre/runtime/introspect.h"

namespace devre::cli {

namespace {

// JSON has no NaN or infinity, but bad input must be injectable: NaN, Infinity and -Infinity
// outside strings are accepted as those doubles.
constexpr const char* kMarker = "\x01" "devre-non-finite:";

nlohmann::ordered_json restore_non_finite(nlohmann::ordered_json j) {
  if (j.is_string()) {
    const std::string v = j.get<std::string>();
    if (v.rfind(kMarker, 0) == 0) {
      const std::string what = v.substr(std::char_traits<char>::length(kMarker));
      if (what == "NaN") return std::numeric_limits<double>::quiet_NaN();
      return what == "-Infinity" ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    }
  }
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) v = restore_non_finite(v);
  }
  if (j.is_array()) {
    for (auto& v : j) v = restore_non_finite(v);
  }
  return j;
}

nlohmann::ordered_json parse_json_with_non_finite(const std::string& text) {
  std::string out;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
      out += c;
      continue;
    }
    bool replaced = false;
    for (const char* word : {"-Infinity", "Infinity", "NaN"}) {
      const std::size_t n = std::char_traits<char>::length(word);
      if (text.compare(i, n, word) == 0) {
        out += std::string("\"") + "\\u0001devre-non-finite:" + word + "\"";
        i += n - 1;
        replaced = true;
        break;
      }
    }
    if (!replaced) out += c;
  }
  return restore_non_finite(nlohmann::ordered_json::parse(out));
}

}  // namespace

Action add_pub(CLI::App& app) {
  struct Options {
    std::string topic;
    std::string json;
    double rate_hz = 0.0;
    std::size_t count = 0;  // 0: one sample without --rate, unlimited with it
    double duration_s = 0.0;
    std::string source_id = "devre-pub";
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  app.add_option("topic", o->topic, "topic name (see `devre echo --help` for the list)")->required();
  app.add_option("sample", o->json, "the sample as JSON; absent fields are zero, the header is filled in; NaN, Infinity and -Infinity are accepted (to inject bad input)")->required();
  app.add_option("-r,--rate", o->rate_hz, "publish repeatedly at this rate [Hz] until Ctrl-C, --count or --duration")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("-n,--count", o->count, "number of samples (default: 1, or unlimited with --rate)");
  app.add_option("--duration", o->duration_s, "with --rate: stop after this many seconds")->check(CLI::NonNegativeNumber);
  app.add_option("--from", o->source_id, "header.source_id of the samples")->capture_default_str();
  o->bus.add_to(app);
  app.footer("Example: devre pub actuators/thrusters '{\"omega_radps\": [120, 120, 0, 0]}' --rate 20\n"
             "Fields are those of the topic's IDL type (idl/*.idl); enumerators by name.");
  return [o] {
    const TopicInfo* info = find_topic("pub", o->topic);
    if (info == nullptr) return 2;
    nlohmann::ordered_json sample;
    try {
      sample = parse_json_with_non_finite(o->json);
    } catch (const nlohmann::json::parse_error& e) {
      std::cerr << "devre pub: sample: not JSON: " << e.what() << '\n';
      return 2;
    }
    const introspect::Type* type = introspect::TypeLibrary::embedded().find(info->type_name);
    if (type == nullptr) throw std::logic_error("type " + std::string(info->type_name) + " missing from the IDL");
    RealTimeClock clock;
    auto encoded = [&](std::uint64_t seq) {
      nlohmann::ordered_json s = sample;
      auto& h = s["header"];
      if (!h.is_object()) h = nlohmann::ordered_json::object();
      h["stamp_ns"] = clock.now_ns();
      h["seq"] = seq;
      if (!h.contains("source")) h["source"] = "SOURCE_REAL";
      if (!h.contains("source_id")) h["source_id"] = o->source_id;
      if (!h.contains("origin_ns")) h["origin_ns"] = h["stamp_ns"];  // a published sample starts its chain
      return introspect::encode(*type, s);
    };
    try {
      encoded(1);  // a bad sample is a usage error before anything is on the bus
    } catch (const introspect::EncodeError& e) {
      std::cerr << "devre pub: " << info->name << ": " << e.what() << '\n';
      return 2;
    }
    // Named for what it is, not after --from: a participant's name travels in clear in discovery,
    // even secured; what its samples say (header.source_id) is encrypted with them.
    const auto tool = o->bus.tool_session("devre-pub", security::kOperator);
    if (!tool) return 2;
    Participant& p = tool->participant();
    auto* writer = p.raw_writer(*info);
    // Give discovery a moment so that the first samples are not lost.
    eprosima::fastdds::dds::PublicationMatchedStatus matched;
    for (int i = 0; i < 100; ++i) {
      writer->get_publication_matched_status(matched);
      if (matched.current_count > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // Our side has matched; the reader's side of the same match may come a moment later, and a
    // volatile reader drops what arrives from a writer it has not matched yet.
    if (matched.current_count > 0) std::this_thread::sleep_for(std::chrono::milliseconds(kReaderSideMatch));
    const bool repeat = o->rate_hz > 0.0;
    const std::size_t count = repeat ? o->count : std::max<std::size_t>(o->count, 1);  // 0 with --rate: unlimited
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(repeat ? 1.0 / o->rate_hz : 0.05));
    const auto end = o->duration_s > 0 ? std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                                              std::chrono::duration<double>(o->duration_s))
                                       : std::chrono::steady_clock::time_point::max();
    auto next = std::chrono::steady_clock::now();
    std::uint64_t seq = 0;
    while ((count == 0 || seq < count) && std::chrono::steady_clock::now() < end) {
      RawSample raw;
      raw.bytes = encoded(++seq);
      writer->write(&raw);
      next += period;
      const auto wait = next - std::chrono::steady_clock::now();
      if (StopSignal::wait_for(std::chrono::duration_cast<std::chrono::milliseconds>(std::max(wait, decltype(wait)::zero()))) != 0) break;
    }
    writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
    std::cerr << "devre pub: " << seq << " samples on " << info->name << '\n';
    return 0;
  };
}

}  // namespace devre::cli
