// Recordings on disk: devre info, recover, export, plot, diff. Every message is decoded against
// the schema stored in the file itself (its own IDL), not against the IDL of this build, so a
// recording stays readable when the contract moves on.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

#include "commands.h"
#include "devre/image/png.h"
#include "devre/runtime/introspect.h"
#include "experiment/plot.h"
#include "recorder/mcap.h"

namespace devre::cli {
namespace {

// The schemas and channels of a file, with a decoder per channel.
class Decoders {
 public:
  explicit Decoders(std::string path) : path_(std::move(path)) {}
  void schema(const mcap::Schema& s) { schemas_[s.id] = s; }
  void channel(const mcap::Channel& c) { channels_[c.id] = c; }
  const mcap::Channel& channel_of(std::uint16_t id) const { return channels_.at(id); }
  const std::map<std::uint16_t, mcap::Channel>& channels() const { return channels_; }
  // The file's first message (any topic) starts the time axis of every command.
  void see(const mcap::Message& m) {
    if (!have_first_) first_ns_ = m.log_time_ns;
    have_first_ = true;
  }
  std::uint64_t first_ns() const { return first_ns_; }
  double seconds_since_first(std::uint64_t t_ns) const { return static_cast<double>(t_ns - first_ns_) * 1e-9; }
  std::string schema_name(std::uint16_t channel) const {
    const auto& c = channels_.at(channel);
    auto it = schemas_.find(c.schema_id);
    return it == schemas_.end() ? "" : it->second.name;
  }
  // The channel's type, parsed from its schema on first use. Throws std::runtime_error (one line).
  const introspect::Type& type(std::uint16_t channel) {
    auto hit = types_.find(channel);
    if (hit != types_.end()) return *hit->second;
    const mcap::Channel& c = channels_.at(channel);
    auto s = schemas_.find(c.schema_id);
    if (s == schemas_.end()) throw std::runtime_error(path_ + ": channel " + c.topic + " has no schema");
    if (s->second.encoding != "omgidl") {
      throw std::runtime_error(path_ + ": channel " + c.topic + ": schema encoding '" + s->second.encoding +
                               "' (only omgidl is decoded)");
    }
    if (c.message_encoding != "cdr") {
      throw std::runtime_error(path_ + ": channel " + c.topic + ": message encoding '" + c.message_encoding +
                               "' (only cdr is decoded)");
    }
    auto& lib = libraries_[c.schema_id];
    if (!lib) {
      lib = std::make_unique<introspect::TypeLibrary>();
      try {
        lib->parse(std::string_view(reinterpret_cast<const char*>(s->second.data.data()), s->second.data.size()),
                   "schema " + s->second.name);
      } catch (const introspect::IdlError& e) {
        lib.reset();
        throw std::runtime_error(path_ + ": " + e.what());
      }
    }
    const introspect::Type* t = lib->find(s->second.name);
    if (t == nullptr || t->kind != introspect::Kind::kStruct) {
      throw std::runtime_error(path_ + ": schema " + s->second.name + " does not define a struct of that name");
    }
    types_[channel] = t;
    return *t;
  }
  nlohmann::ordered_json decode(const mcap::Message& m) {
    const introspect::Type& t = type(m.channel_id);
    try {
      return introspect::decode(t, m.data, m.size);
    } catch (const introspect::DecodeError& e) {
      throw std::runtime_error(path_ + ": " + channel_of(m.channel_id).topic + " message at log time " +
                               std::to_string(m.log_time_ns) + ": " + e.what());
    }
  }

 private:
  std::string path_;
  std::map<std::uint16_t, mcap::Schema> schemas_;
  std::map<std::uint16_t, mcap::Channel> channels_;
  std::map<std::uint16_t, std::unique_ptr<introspect::TypeLibrary>> libraries_;
  std::map<std::uint16_t, const introspect::Type*> types_;
  std::uint64_t first_ns_ = 0;
  bool have_first_ = false;
};

mcap::Reader::Callbacks callbacks(Decoders& d, std::function<void(const mcap::Message&)> on_message) {
  mcap::Reader::Callbacks cb;
  cb.on_schema = [&d](const mcap::Schema& s) { d.schema(s); };
  cb.on_channel = [&d](const mcap::Channel& c) { d.channel(c); };
  cb.on_message = [&d, f = std::move(on_message)](const mcap::Message& m) {
    d.see(m);
    f(m);
  };
  return cb;
}

// Flattens a decoded sample into dotted paths: header.stamp_ns, position_m.x, rpm[0].
void flatten(const nlohmann::ordered_json& v, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::ordered_json>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) flatten(v[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(prefix, v);
  }
}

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
    Decoders d(o->file);
    std::map<std::uint16_t, Stat> stats;
    mcap::Reader::Options ro;
    ro.strict = false;
    mcap::FileInfo info;
    try {
      info = mcap::Reader::scan(o->file, callbacks(d, [&](const mcap::Message& m) {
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
    Decoders d(o->file);
    std::vector<std::string> columns;
    std::map<std::string, std::size_t> column_index;
    std::vector<std::vector<std::pair<std::size_t, nlohmann::ordered_json>>> rows;
    bool seen_topic = false;
    try {
      mcap::Reader::scan(o->file, callbacks(d, [&](const mcap::Message& m) {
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
        flatten(v, "", flat);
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
    Decoders d(o->file);
    std::vector<plot::Series> series;
    const cv::Scalar colors[] = {{200, 120, 30}, {30, 30, 220}, {40, 160, 40}, {160, 40, 160}, {20, 140, 200}, {90, 90, 90}};
    for (std::size_t i = 0; i < o->fields.size(); ++i) {
      series.push_back(plot::Series{o->fields[i], colors[i % 6], {}, false, false});
    }
    bool seen = false;
    std::vector<bool> found(o->fields.size(), false);
    try {
      mcap::Reader::scan(o->file, callbacks(d, [&](const mcap::Message& m) {
        if (d.channel_of(m.channel_id).topic != o->topic) return;
        nlohmann::ordered_json v = d.decode(m);
        if (!o->source_id.empty() && v["header"]["source_id"] != o->source_id) return;
        seen = true;
        std::vector<std::pair<std::string, nlohmann::ordered_json>> flat;
        flatten(v, "", flat);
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
    std::regex include;
    try {
      include = std::regex(o->topics, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      std::cerr << "devre diff: --topics '" << o->topics << "' is not a regular expression: " << e.what() << '\n';
      return 2;
    }
    std::set<std::string> ignore(o->ignore.begin(), o->ignore.end());
    if (!o->compare_source) ignore.insert("header.source");
    struct Sample {
      std::int64_t rel_ns;
      std::string source_id;
      std::vector<std::pair<std::string, nlohmann::ordered_json>> fields;
    };
    using Topics = std::map<std::string, std::vector<Sample>>;
    auto load = [&](const std::string& path, Topics& out) {
      Decoders d(path);
      mcap::Reader::scan(path, callbacks(d, [&](const mcap::Message& m) {
        const std::string& topic = d.channel_of(m.channel_id).topic;
        if (!std::regex_match(topic, include)) return;
        Sample s;
        const std::int64_t first = static_cast<std::int64_t>(d.first_ns());
        s.rel_ns = static_cast<std::int64_t>(m.log_time_ns) - first;
        nlohmann::ordered_json v = d.decode(m);
        flatten(v, "", s.fields);
        for (auto& [k, val] : s.fields) {
          if (k == "header.stamp_ns" && val.is_number()) val = val.get<std::int64_t>() - first;
          if (k == "header.source_id" && val.is_string()) s.source_id = val.get<std::string>();
        }
        out[topic].push_back(std::move(s));
      }));
      for (auto& [t, v] : out) {
        std::stable_sort(v.begin(), v.end(), [](const Sample& x, const Sample& y) {
          return x.rel_ns != y.rel_ns ? x.rel_ns < y.rel_ns : x.source_id < y.source_id;
        });
      }
    };
    Topics a, b;
    try {
      load(o->a, a);
      load(o->b, b);
    } catch (const std::exception& e) {
      return file_error("diff", e);
    }
    std::set<std::string> names;
    for (const auto& [t, v] : a) names.insert(t);
    for (const auto& [t, v] : b) names.insert(t);
    const std::int64_t time_tol = static_cast<std::int64_t>(std::llround(o->time_tolerance_s * 1e9));
    std::size_t differing_topics = 0;
    std::cout << "comparing " << o->a << " (A) with " << o->b << " (B); tolerance " << o->tolerance << ", time tolerance "
              << o->time_tolerance_s << " s\n";
    for (const auto& topic : names) {
      const auto& va = a[topic];
      const auto& vb = b[topic];
      std::vector<std::string> lines;
      std::size_t differing = 0;
      double max_abs = 0.0;
      std::string max_field;
      const std::size_t n = std::min(va.size(), vb.size());
      for (std::size_t i = 0; i < n; ++i) {
        const Sample& x = va[i];
        const Sample& y = vb[i];
        std::vector<std::string> why;
        if (std::llabs(x.rel_ns - y.rel_ns) > time_tol) {
          why.push_back("log time " + std::to_string(x.rel_ns * 1e-9) + " vs " + std::to_string(y.rel_ns * 1e-9) + " s");
        }
        std::map<std::string, const nlohmann::ordered_json*> yf;
        for (const auto& [k, v] : y.fields) yf[k] = &v;
        std::set<std::string> seen;
        for (const auto& [k, v] : x.fields) {
          seen.insert(k);
          if (ignore.count(k)) continue;
          auto it = yf.find(k);
          if (it == yf.end()) {
            why.push_back(k + " missing in B");
            continue;
          }
          const nlohmann::ordered_json& w = *it->second;
          if (v.is_number() && w.is_number()) {
            const double d = std::fabs(v.get<double>() - w.get<double>());
            const double tol = k == "header.stamp_ns" ? static_cast<double>(time_tol) : o->tolerance;
            if (!(d <= tol)) {
              if (d > max_abs || std::isnan(d)) {
                max_abs = d;
                max_field = k;
              }
              std::ostringstream s;
              s << std::setprecision(10) << k << " " << v.get<double>() << " vs " << w.get<double>();
              why.push_back(s.str());
            }
          } else if (v != w) {
            why.push_back(k + " " + v.dump() + " vs " + w.dump());
          }
        }
        for (const auto& [k, v] : y.fields) {
          if (!seen.count(k) && !ignore.count(k)) why.push_back(k + " missing in A");
        }
        if (!why.empty()) {
          ++differing;
          if (lines.size() < o->max_lines) {
            std::ostringstream s;
            s << "    #" << i << " at " << std::fixed << std::setprecision(3) << x.rel_ns * 1e-9 << " s: " << why[0];
            if (why.size() > 1) s << " (+" << why.size() - 1 << " more fields)";
            lines.push_back(s.str());
          }
        }
      }
      const bool counts_differ = va.size() != vb.size();
      if (differing == 0 && !counts_differ) {
        std::cout << "  same     " << topic << ": " << va.size() << " messages\n";
        continue;
      }
      ++differing_topics;
      std::cout << "  DIFFERS  " << topic << ": " << va.size() << " messages in A, " << vb.size() << " in B";
      if (differing > 0) std::cout << "; " << differing << " of the " << n << " paired differ";
      if (!max_field.empty()) std::cout << " (largest: " << max_field << " by " << max_abs << ")";
      std::cout << '\n';
      for (const auto& l : lines) std::cout << l << '\n';
    }
    if (differing_topics == 0) {
      std::cout << "identical: " << names.size() << " topics within tolerance\n";
      return 0;
    }
    std::cout << differing_topics << " of " << names.size() << " topics differ\n";
    return 1;
  };
}

}  // namespace devre::cli
