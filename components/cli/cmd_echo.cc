#include <iostream>

#include "commands.h"
#include "devre/runtime/security.h"
#include "devre/runtime/host.h"
#include "devre/runtime/introspect.h"

namespace devre::cli {

Action add_echo(CLI::App& app) {
  struct Options {
    std::string topic;
    std::size_t count = 0;
    bool json = false;
    double timeout_s = 0.0;
    std::string source_id;
    BusOptions bus;
  };
  auto o = std::make_shared<Options>();
  std::string topic_help = "topic name, one of:";
  for (const auto& t : topics::all()) topic_help += "\n  " + std::string(t.name) + "  " + std::string(t.summary);
  app.add_option("topic", o->topic, topic_help)->required();
  app.add_option("-n,--count", o->count, "stop after this many samples (0 = until Ctrl-C)");
  app.add_flag("--json", o->json, "one JSON object per line instead of readable text");
  app.add_option("--timeout", o->timeout_s, "fail (exit 1) if --count samples have not arrived within this time [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--from", o->source_id, "only samples whose header.source_id is this");
  o->bus.add_to(app);
  return [o] {
    const TopicInfo* info = find_topic("echo", o->topic);
    if (info == nullptr) return 2;
    const introspect::Type* type = introspect::TypeLibrary::embedded().find(info->type_name);
    if (type == nullptr) throw std::logic_error("type " + std::string(info->type_name) + " missing from the IDL");
    const auto tool = o->bus.tool_session("devre-echo", security::kObserver);
    if (!tool) return 2;
    Participant& p = tool->participant();
    Wakeup& wakeup = tool->wakeup();
    Reader<RawSample> reader = p.raw_reader(*info, 1024, &wakeup, /*best_effort=*/true);
    using clock = std::chrono::steady_clock;
    const auto deadline = o->timeout_s > 0 ? clock::now() + std::chrono::milliseconds(static_cast<long>(o->timeout_s * 1000))
                                           : clock::time_point::max();
    std::size_t printed = 0;
    while (o->count == 0 || printed < o->count) {
      if (StopSignal::wait_for(std::chrono::milliseconds(0)) != 0) return 0;
      if (clock::now() >= deadline) {
        std::cerr << "devre echo: " << printed << " of " << o->count << " samples on " << info->name << " within "
                  << o->timeout_s << " s\n";
        return 1;
      }
      wakeup.wait_until(std::min(deadline, clock::now() + std::chrono::milliseconds(100)));
      for (const auto& s : reader.take()) {
        if (o->count != 0 && printed >= o->count) break;
        nlohmann::ordered_json value;
        try {
          value = introspect::decode(*type, s.bytes.data(), s.bytes.size());
        } catch (const introspect::DecodeError& e) {
          std::cerr << "devre echo: " << info->name << ": undecodable sample: " << e.what() << '\n';
          continue;
        }
        if (!o->source_id.empty() && value["header"]["source_id"] != o->source_id) continue;
        if (o->json) {
          std::cout << value.dump() << '\n';
        } else {
          std::cout << "--- " << info->name << '\n' << introspect::to_text(value);
        }
        std::cout.flush();
        ++printed;
      }
    }
    return 0;
  };
}

}  // namespace devre::cli
