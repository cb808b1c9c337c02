#include "recorder/diff.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "devre/runtime/pattern.h"
#include "recorder/decoded.h"

namespace devre::mcap {
namespace {

struct Sample {
  std::int64_t rel_ns;
  std::string source_id;
  std::vector<std::pair<std::string, nlohmann::ordered_json>> fields;
};
using Topics = std::map<std::string, std::vector<Sample>>;

bool numbers(const nlohmann::ordered_json& v) {
  return v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const auto& e) { return e.is_number(); });
}

// flatten (decoded.h), but an array of numbers stays one field: a local map's 160,000 cells are
// one comparison, not 160,000 fields each with its key (fleet_dock's recording took 2 min to
// compare so, 0.9 s without its maps).
void leaves(const nlohmann::ordered_json& v, const std::string& prefix,
            std::vector<std::pair<std::string, nlohmann::ordered_json>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) leaves(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (v.is_array() && !numbers(v)) {
    for (std::size_t i = 0; i < v.size(); ++i) leaves(v[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(prefix, v);
  }
}

Topics load(const std::string& path, const Pattern& include) {
  Topics out;
  Decoders d(path);
  Reader::scan(path, callbacks(d, [&](const Message& m) {
                 const std::string& topic = d.channel_of(m.channel_id).topic;
                 if (!include.matches(topic)) return;
                 Sample s;
                 const std::int64_t first = static_cast<std::int64_t>(d.first_ns());
                 s.rel_ns = static_cast<std::int64_t>(m.log_time_ns) - first;
                 nlohmann::ordered_json v = d.decode(m);
                 leaves(v, "", s.fields);
                 for (auto& [k, val] : s.fields) {
                   if (k == "header.stamp_ns" && val.is_number()) val = val.get<std::int64_t>() - first;
                   // A chain's origin is a time as well (0: not known, kept).
                   if (k == "header.origin_ns" && val.is_number() && val.get<std::int64_t>() != 0) {
                     val = val.get<std::int64_t>() - first;
                   }
                   if (k == "header.source_id" && val.is_string()) s.source_id = val.get<std::string>();
                 }
                 out[topic].push_back(std::move(s));
               }));
  for (auto& [t, v] : out) {
    std::stable_sort(v.begin(), v.end(), [](const Sample& x, const Sample& y) {
      return x.rel_ns != y.rel_ns ? x.rel_ns < y.rel_ns : x.source_id < y.source_id;
    });
  }
  return out;
}

// Why two paired samples differ (empty: they do not); records the largest numeric difference.
std::vector<std::string> compare(const Sample& x, const Sample& y, const DiffOptions& o, const std::set<std::string>& ignore,
                                 std::int64_t time_tol, TopicDiff& t) {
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
    if (numbers(v) && numbers(w)) {  // element by element, the worst and the first over tolerance
      if (v.size() != w.size()) {
        why.push_back(k + ": " + std::to_string(v.size()) + " vs " + std::to_string(w.size()) + " elements");
        continue;
      }
      std::optional<std::size_t> first;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double d = std::fabs(v[i].get<double>() - w[i].get<double>());
        if (d <= o.tolerance) continue;
        if (d > t.max_abs || std::isnan(d)) {
          t.max_abs = d;
          t.max_field = k + "[" + std::to_string(i) + "]";
        }
        if (!first) first = i;
      }
      if (first) {
        std::ostringstream s;
        s << std::setprecision(10) << k << "[" << *first << "] " << v[*first].get<double>() << " vs " << w[*first].get<double>();
        why.push_back(s.str());
      }
    } else if (v.is_number() && w.is_number()) {
      const double d = std::fabs(v.get<double>() - w.get<double>());
      const bool time = k == "header.stamp_ns" || k == "header.origin_ns";
      const double tol = time ? static_cast<double>(time_tol) : o.tolerance;
      if (!(d <= tol)) {
        if (d > t.max_abs || std::isnan(d)) {
          t.max_abs = d;
          t.max_field = k;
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
  return why;
}

}  // namespace

std::size_t DiffResult::differing_topics() const {
  return static_cast<std::size_t>(std::count_if(topics.begin(), topics.end(), [](const TopicDiff& t) { return !t.same(); }));
}

DiffResult diff_recordings(const std::string& path_a, const std::string& path_b, const DiffOptions& o) {
  const Pattern include(o.topics, "--topics");  // throws PatternError
  std::set<std::string> ignore = o.ignore;
  if (!o.compare_source) ignore.insert("header.source");
  Topics a = load(path_a, include), b = load(path_b, include);
  std::set<std::string> names;
  for (const auto& [t, v] : a) names.insert(t);
  for (const auto& [t, v] : b) names.insert(t);
  const std::int64_t time_tol = static_cast<std::int64_t>(std::llround(o.time_tolerance_s * 1e9));
  DiffResult result;
  for (const auto& topic : names) {
    const auto& va = a[topic];
    const auto& vb = b[topic];
    TopicDiff t;
    t.topic = topic;
    t.count_a = va.size();
    t.count_b = vb.size();
    t.paired = std::min(va.size(), vb.size());
    for (std::size_t i = 0; i < t.paired; ++i) {
      const auto why = compare(va[i], vb[i], o, ignore, time_tol, t);
      if (why.empty()) continue;
      ++t.differing;
      if (t.lines.size() < o.max_lines) {
        std::ostringstream s;
        s << "#" << i << " at " << std::fixed << std::setprecision(3) << va[i].rel_ns * 1e-9 << " s: " << why[0];
        if (why.size() > 1) s << " (+" << why.size() - 1 << " more fields)";
        t.lines.push_back(s.str());
      }
    }
    result.topics.push_back(std::move(t));
  }
  return result;
}

}  // namespace devre::mcap
