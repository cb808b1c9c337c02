// Recordings on disk: devre info, recover, export, plot, diff. Every message is decoded against
// the schema stored in the file itself (its own IDL), not against the IDL of this build, so a
// recording stays readable when the contract moves on.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "commands.h"
#include "devre/image/png.h"
#include "devre/runtime/introspect.h"
#include "experiment/plot.h"
#include "recorder/decoded.h"
#include "recorder/diff.h"
#include "recorder/mcap.h"

namespace devre::cli {
namespace {

std::string human_bytes(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int u = 0;
  while (b >= 1000 && u < 4) {
    b /= 1000;
    ++u;
  }
  std::ostringstream s;
  s << std::fixed << std::setprecision(u == 0 ? 0 : 1) << b << ' ' << units[u];
  return s.str();
}

// Unix-epoch stamps (real time) as dates, scenario-time stamps (lockstep, epoch 0) as seconds.
std::string when(std::uint64_t ns) {
  if (ns < 1'000'000'000'000'000'000ULL / 1000) {  // before 2001: scenario time
    std::ostringstream s;
    s << std::fixed << std::setprecision(3) << ns * 1e-9 << " s (scenario time)";
    return s.str();
  }
  const std::time_t secs = static_cast<std::time_t>(ns / 1'000'000'000ULL);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  std::ostringstream s;
  s << buf << '.' << std::setw(3) << std::setfill('0') << (ns / 1'000'000ULL) % 1000 << " UTC";
  return s.str();
}

int file_error(const char* cmd, const std::exception& e) {
  std::cerr << "devre " << cmd << ": " << e.what() << '\n';
  return 1;
}

}  // namespace

Action add_info(CLI::App& app) {
  struct Options {
    std::string file;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("file", o->file, "an MCAP recording")->required();
  app.add_flag("--json", o->json, "one JSON object instead of a table");
  return [o] {
    struct Stat {
      std::uint64_t count = 0, bytes = 0, first = 0, last = 0;
    };
    mcap::Decoders d(o->file);
    std::map<std::uint16_t, Stat> stats;
    mcap::Reader::Options ro;
    ro.strict = false;
    mcap::FileInfo info;
    try {
      info = mcap::Reader::scan(o->file, mcap::callbacks(d, [&](const mcap::Message& m) {
        Stat& s = stats[m.channel_id];
        if (s.count == 0) s.first = m.log_time_ns;
        ++s.count;
        s.bytes += m.size;
        s.last = std::max(s.last, m.log_time_ns);
      }), ro);
    } catch (const mcap::McapError& e) {
      return file_error("info", e);
    }
    std::uint64_t first = UINT64_MAX, last = 0;
    for (const auto& [id, s] : stats) {
      first = std::min(first, s.first);
      last = std::max(last, s.last);
    }
    const double span_s = stats.empty() ? 0.0 : (last - first) * 1e-9;
    if (o->json) {
      nlohmann::ordered_json j;
      j["file"] = o->file;
      j["size_bytes"] = info.file_size;
      j["complete"] = info.complete;
      if (!info.complete) j["incomplete"] = info.incomplete_why;
      j["library"] = info.library;
      j["messages"] = info.messages;
      j["chunks"] = info.chunks;
      j["compression"] = info.compressions;
      j["compressed_bytes"] = info.compressed_bytes;
      j["uncompressed_bytes"] = info.uncompressed_bytes;
      j["start_ns"] = stats.empty() ? 0 : first;
      j["end_ns"] = last;
      j["duration_s"] = span_s;
      for (const auto& [id, c] : d.channels()) {
        const Stat s = stats.count(id) ? stats.at(id) : Stat{};
        const double dur = (s.last - s.first) * 1e-9;
        j["topics"][c.topic] = {{"type", d.schema_name(id)},
                                {"messages", s.count},
                                {"bytes", s.bytes},
                                {"rate_hz", s.count > 1 && dur > 0 ? (s.count - 1) / dur : 0.0},
                                {"qos", c.metadata.count("qos") ? c.metadata.at("qos") : ""}};
      }
      std::cout << j.dump() << '\n';
      return 0;
    }
    std::cout << "file         " << o->file << " (" << human_bytes(static_cast<double>(info.file_size)) << ")\n";
    if (info.complete) {
      std::cout << "state        complete (summary, index and every CRC checked)\n";
    } else {
      std::cout << "state        INCOMPLETE: " << info.incomplete_why << "\n"
                << "             readable up to byte " << info.readable_bytes << "; `devre recover " << o->file
                << "` rewrites it whole\n";
    }
    if (!info.library.empty()) std::cout << "written by   " << info.library << '\n';
    if (!stats.empty()) {
      std::cout << "time         " << when(first) << "  ->  " << when(last) << "  (" << std::fixed << std::setprecision(3)
                << span_s << " s)\n";
    }
    std::string comp;
    for (const auto& [name, n] : info.compressions) comp += (comp.empty() ? "" : ", ") + name + " " + std::to_string(n);
    std::cout << "messages     " << info.messages << " in " << info.chunks << " chunks" << (comp.empty() ? "" : " (" + comp + ")")
              << "; " << human_bytes(static_cast<double>(info.uncompressed_bytes)) << " of records stored in "
              << human_bytes(static_cast<double>(info.compressed_bytes));
    if (info.compressed_bytes > 0) {
      std::cout << " (ratio " << std::setprecision(1) << static_cast<double>(info.uncompressed_bytes) / info.compressed_bytes << ")";
    }
    std::cout << "\n\n";
    std::cout << std::left << std::setw(26) << "topic" << std::setw(34) << "type" << std::right << std::setw(9) << "messages"
              << std::setw(10) << "rate Hz" << std::setw(11) << "payload" << "  qos\n";
    for (const auto& [id, c] : d.channels()) {
      const Stat s = stats.count(id) ? stats.at(id) : Stat{};
      const double dur = (s.last - s.first) * 1e-9;
      std::ostringstream rate;
      rate << std::fixed << std::setprecision(1) << (s.count > 1 && dur > 0 ? (s.count - 1) / dur : 0.0);
      std::cout << std::left << std::setw(26) << c.topic << std::setw(34) << d.schema_name(id) << std::right << std::setw(9)
                << s.count << std::setw(10) << rate.str() << std::setw(11) << human_bytes(static_cast<double>(s.bytes))
                << "  " << (c.metadata.count("qos") ? c.metadata.at("qos") : "") << '\n';
    }
    return 0;
  };
}

Action add_recover(CLI::App& app) {
  struct Options {
    std::string file, out, compression = "zstd";
  };
  auto o = std::make_shared<Options>();
  app.add_option("file", o->file, "a recording left incomplete (a killed recorder, a full disk)")->required();
  app.add_option("-o,--output", o->out, "the rewritten file (default: FILE with .recovered.mcap)");
  app.add_option("--compression", o->compression, "zstd, lz4 or none")->check(CLI::IsMember({"zstd", "lz4", "none"}));
  return [o] {
    std::string out = o->out;
    if (out.empty()) {
      std::filesystem::path p(o->file);
      out = (p.parent_path() / p.stem()).string() + ".recovered.mcap";
    }
    if (std::filesystem::exists(out) && std::filesystem::equivalent(out, o->file)) {
      std::cerr << "devre recover: the output must not be the input (" << out << ")\n";
      return 2;
    }
    try {
      const mcap::FileInfo info = mcap::recover(o->file, out, *mcap::parse_compression(o->compression));
      std::cout << "recovered " << info.messages << " messages of " << info.chunks << " complete chunks from " << o->file
                << " into " << out << '\n';
      if (info.complete) std::cout << "(the input was already complete)\n";
      else std::cout << "the input stopped at: " << info.incomplete_why << '\n';
    } catch (const std::exception& e) {
      return file_error("recover", e);
    }
    return 0;
  };
}

Action add_export(CLI::App& app) {
  struct Options {
    std::string file, topic;
    bool csv = false, json = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("file", o->file, "an MCAP recording")->required();
  app.add_option("--topic", o->topic, "the topic to export")->required();
  auto* csv = app.add_flag("--csv", o->csv, "CSV: one row per message, one column per field (the default)");
  app.add_flag("--json", o->json, "one JSON object per message")->excludes(csv);
  return [o] {
    mcap::Decoders d(o->file);
    std::vector<std::string> columns;
    std::map<std::string, std::size_t> column_index;
    std::vector<std::vector<std::pair<std::size_t, nlohmann::ordered_json>>> rows;
    bool seen_topic = false;
    try {
      mcap::Reader::scan(o->file, mcap::callbacks(d, [&](const mcap::Message& m) {
        if (d.channel_of(m.channel_id).topic != o->topic) return;
        seen_topic = true;
        nlohmann::ordered_json v = d.decode(m);
        if (o->json) {
          nlohmann::ordered_json line;
          line["log_time_ns"] = m.log_time_ns;
          line["publish_time_ns"] = m.publish_time_ns;
          line["message"] = std::move(v);
          std::cout << line.dump() << '\n';
          return;
        }
        std::vector<std::pair<std::string, nlohmann::ordered_json>> flat;
        flat.emplace_back("t_s", d.seconds_since_first(m.log_time_ns));
        mcap::flatten(v, "", flat);
        std::vector<std::pair<std::size_t, nlohmann::ordered_json>> row;
        for (auto& [k, val] : flat) {
          auto it = column_index.find(k);
          if (it == column_index.end()) {
            it = column_index.emplace(k, columns.size()).first;
            columns.push_back(k);
          }
          row.emplace_back(it->second, std::move(val));
        }
        rows.push_back(std::move(row));
      }));
    } catch (const std::exception& e) {
      return file_error("export", e);
    }
    if (!seen_topic) {
      std::set<std::string> names;
      for (const auto& [id, c] : d.channels()) names.insert(c.topic);
      std::cerr << "devre export: " << o->file << " has no message on " << o->topic << " (topics: "
                << join(std::vector<std::string>(names.begin(), names.end())) << ")\n";
      return 1;
    }
    if (o->json) return 0;
    for (std::size_t i = 0; i < columns.size(); ++i) std::cout << (i ? "," : "") << columns[i];
    std::cout << '\n';
    std::cout << std::setprecision(17);
    for (const auto& row : rows) {
      std::vector<std::string> cells(columns.size());
      for (const auto& [i, v] : row) {
        if (v.is_string()) {
          std::string s = v.get<std::string>();
          if (s.find_first_of(",\"\n") != std::string::npos) {
            std::string q = "\"";
            for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
            s = q + "\"";
          }
          cells[i] = s;
        } else {
          cells[i] = v.dump();
        }
      }
      for (std::size_t i = 0; i < cells.size(); ++i) std::cout << (i ? "," : "") << cells[i];
      std::cout << '\n';
    }
    return 0;
  };
}

Action add_plot(CLI::App& app) {
  struct Options {
    std::string file, topic, out = "plot.png", title, source_id;
    std::vector<std::string> fields;
    bool invert = false;
  };
  auto o = std::make_shared<Options>();
  app.add_option("file", o->file, "an MCAP recording")->required();
  app.add_option("--topic", o->topic, "the topic")->required();
  app.add_option("--field", o->fields, "a numeric field, as a dotted path (depth_m, position_m.z, rpm[0]); repeatable")
      ->required();
  app.add_option("-o,--output", o->out, "the PNG to write");
  app.add_option("--title", o->title, "the figure's title (default: file and topic)");
  app.add_option("--from", o->source_id, "only samples whose header.source_id is this");
  app.add_flag("--invert", o->invert, "values grow downward (depths)");
  return [o] {
    mcap::Decoders d(o->file);
    std::vector<plot::Series> series;
    const cv::Scalar colors[] = {{200, 120, 30}, {30, 30, 220}, {40, 160, 40}, {160, 40, 160}, {20, 140, 200}, {90, 90, 90}};
    for (std::size_t i = 0; i < o->fields.size(); ++i) {
      series.push_back(plot::Series{o->fields[i], colors[i % 6], {}, false, false});
    }
    bool seen = false;
    std::vector<bool> found(o->fields.size(), false);
    try {
      mcap::Reader::scan(o->file, mcap::callbacks(d, [&](const mcap::Message& m) {
        if (d.channel_of(m.channel_id).topic != o->topic) return;
        nlohmann::ordered_json v = d.decode(m);
        if (!o->source_id.empty() && v["header"]["source_id"] != o->source_id) return;
        seen = true;
        std::vector<std::pair<std::string, nlohmann::ordered_json>> flat;
        mcap::flatten(v, "", flat);
        for (std::size_t i = 0; i < o->fields.size(); ++i) {
          for (const auto& [k, val] : flat) {
            if (k == o->fields[i] && val.is_number()) {
              series[i].points.emplace_back(d.seconds_since_first(m.log_time_ns), val.get<double>());
              found[i] = true;
            }
          }
        }
      }));
    } catch (const std::exception& e) {
      return file_error("plot", e);
    }
    if (!seen) {
      std::cerr << "devre plot: " << o->file << " has no message on " << o->topic << '\n';
      return 1;
    }
    for (std::size_t i = 0; i < o->fields.size(); ++i) {
      if (!found[i]) {
        std::cerr << "devre plot: " << o->topic << " has no numeric field " << o->fields[i]
                  << " (see `devre export " << o->file << " --topic " << o->topic << "` for the columns)\n";
        return 2;
      }
    }
    plot::Options po;
    po.title = o->title.empty() ? o->file + ": " + o->topic : o->title;
    po.x_label = "time from the recording's start [s]";
    po.y_label = o->fields.size() == 1 ? o->fields[0] : "";
    po.invert_y = o->invert;
    try {
      image::write_png(o->out, plot::time_series(series, po));
    } catch (const std::exception& e) {
      return file_error("plot", e);
    }
    std::cout << "wrote " << o->out << '\n';
    return 0;
  };
}

Action add_diff(CLI::App& app) {
  struct Options {
    std::string a, b, topics = ".*";
    double tolerance = 1e-9;
    double time_tolerance_s = 0.0;
    std::vector<std::string> ignore;
    bool compare_source = false;
    std::size_t max_lines = 5;
  };
  auto o = std::make_shared<Options>();
  app.add_option("a", o->a, "the reference recording")->required();
  app.add_option("b", o->b, "the recording to compare")->required();
  app.add_option("--topics", o->topics, "regular expression: the topics to compare (default: all)");
  app.add_option("--tolerance", o->tolerance, "largest absolute difference of a numeric field that counts as equal")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--time-tolerance", o->time_tolerance_s,
                 "largest difference of log times and header stamps, each taken from its file's first message [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--ignore", o->ignore, "a field path not to compare (repeatable; header.source is ignored unless --compare-source)");
  app.add_flag("--compare-source", o->compare_source, "compare header.source too (a replay marks its samples as replayed)");
  app.add_option("--max-lines", o->max_lines, "differences shown per topic");
  return [o] {
    mcap::DiffOptions d;
    d.topics = o->topics;
    d.tolerance = o->tolerance;
    d.time_tolerance_s = o->time_tolerance_s;
    d.ignore = std::set<std::string>(o->ignore.begin(), o->ignore.end());
    d.compare_source = o->compare_source;
    d.max_lines = o->max_lines;
    mcap::DiffResult result;
    try {
      result = mcap::diff_recordings(o->a, o->b, d);
    } catch (const PatternError& e) {
      std::cerr << "devre diff: " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      return file_error("diff", e);
    }
    std::cout << "comparing " << o->a << " (A) with " << o->b << " (B); tolerance " << o->tolerance << ", time tolerance "
              << o->time_tolerance_s << " s\n";
    for (const auto& t : result.topics) {
      if (t.same()) {
        std::cout << "  same     " << t.topic << ": " << t.count_a << " messages\n";
        continue;
      }
      std::cout << "  DIFFERS  " << t.topic << ": " << t.count_a << " messages in A, " << t.count_b << " in B";
      if (t.differing > 0) std::cout << "; " << t.differing << " of the " << t.paired << " paired differ";
      if (!t.max_field.empty()) std::cout << " (largest: " << t.max_field << " by " << t.max_abs << ")";
      std::cout << '\n';
      for (const auto& l : t.lines) std::cout << "    " << l << '\n';
    }
    const std::size_t differing_topics = result.differing_topics();
    if (differing_topics == 0) {
      std::cout << "identical: " << result.topics.size() << " topics within tolerance\n";
      return 0;
    }
    std::cout << differing_topics << " of " << result.topics.size() << " topics differ\n";
    return 1;
  };
}

}  // namespace devre::cli
