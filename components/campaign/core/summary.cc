#include "campaign/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "devre/text.h"

namespace devre::campaign {
namespace {


std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  const auto tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(p.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, p);
}

std::string num(double v, int precision = 4) {
  if (std::isnan(v)) return "none";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace

bool RunResult::passed() const {
  if (exit_code != 0 || !error.empty()) return false;
  return std::all_of(outcomes.begin(), outcomes.end(), [](const Outcome& o) { return o.pass; });
}

nlohmann::ordered_json RunResult::to_json() const {
  nlohmann::ordered_json j;
  j["run"] = index;
  j["seed"] = seed;
  j["passed"] = passed();
  j["values"] = nlohmann::ordered_json::object();
  for (const auto& [k, v] : values) j["values"][k] = v;
  j["faults"] = faults;
  j["criteria"] = nlohmann::ordered_json::array();
  for (const auto& o : outcomes) {
    nlohmann::ordered_json c;
    c["value"] = std::isnan(o.value) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.value);
    c["shown"] = o.shown;
    c["pass"] = o.pass;
    if (!o.why.empty()) c["why"] = o.why;
    j["criteria"].push_back(c);
  }
  j["exit_code"] = exit_code;
  if (!error.empty()) j["error"] = error;
  j["scenario_s"] = scenario_s;
  j["wall_s"] = wall_s;
  j["track"] = track;
  return j;
}

RunResult RunResult::from_json(const nlohmann::json& j) {
  RunResult r;
  try {
    r.index = j.at("run").get<std::uint64_t>();
    r.seed = j.at("seed").get<std::uint64_t>();
    for (const auto& [k, v] : j.at("values").items()) r.values.emplace_back(k, v.get<std::string>());
    r.faults = j.at("faults").get<std::vector<std::string>>();
    for (const auto& c : j.at("criteria")) {
      Outcome o;
      o.value = c.at("value").is_null() ? std::numeric_limits<double>::quiet_NaN() : c.at("value").get<double>();
      o.shown = c.at("shown").get<std::string>();
      o.pass = c.at("pass").get<bool>();
      if (c.contains("why")) o.why = c.at("why").get<std::string>();
      r.outcomes.push_back(std::move(o));
    }
    r.exit_code = j.at("exit_code").get<int>();
    if (j.contains("error")) r.error = j.at("error").get<std::string>();
    r.scenario_s = j.at("scenario_s").get<double>();
    r.wall_s = j.at("wall_s").get<double>();
    r.track = j.at("track").get<std::vector<std::array<double, 4>>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not a run's result: ") + e.what());
  }
  return r;
}

std::uint64_t Summary::failed() const {
  return static_cast<std::uint64_t>(std::count_if(results.begin(), results.end(), [](const RunResult& r) { return !r.passed(); }));
}

Summary Summary::collect(const std::filesystem::path& dir, const Campaign& campaign) {
  Summary s;
  s.campaign = campaign.name();
  s.campaign_file = campaign.file().string();
  s.scenario = campaign.scenario().string();
  s.runs = campaign.runs();
  for (const auto& c : campaign.criteria()) {
    s.criteria.push_back(c.name);
    s.described.push_back(c.describe());
  }
  const auto runs = dir / "runs";
  if (std::filesystem::is_directory(runs)) {
    for (const auto& e : std::filesystem::directory_iterator(runs)) {
      const auto file = e.path() / "result.json";
      if (!std::filesystem::is_regular_file(file)) continue;  // a run that did not finish
      std::ifstream in(file);
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(in);
        RunResult r = RunResult::from_json(j);
        if (r.outcomes.size() != s.criteria.size()) {
          throw std::runtime_error("judged by " + std::to_string(r.outcomes.size()) + " criteria, the campaign has " +
                                   std::to_string(s.criteria.size()));
        }
        s.results.push_back(std::move(r));
      } catch (const std::exception& ex) {
        throw std::runtime_error(file.string() + ": " + ex.what());
      }
    }
  }
  std::sort(s.results.begin(), s.results.end(), [](const RunResult& a, const RunResult& b) { return a.index < b.index; });
  return s;
}

std::string to_csv(const Summary& s) {
  std::ostringstream out;
  std::vector<std::string> keys;
  if (!s.results.empty()) {
    for (const auto& [k, v] : s.results.front().values) keys.push_back(k);
  }
  out << "run,seed,passed";
  for (const auto& k : keys) out << ',' << csv_field(k);
  for (const auto& c : s.criteria) out << ',' << csv_field(c) << ',' << csv_field(c + " pass");
  out << ",faults,exit_code,scenario_s\n";
  for (const auto& r : s.results) {
    out << r.index << ',' << r.seed << ',' << (r.passed() ? 1 : 0);
    for (const auto& [k, v] : r.values) out << ',' << csv_field(v);
    for (const auto& o : r.outcomes) out << ',' << csv_field(o.shown) << ',' << (o.pass ? 1 : 0);
    std::string faults;
    for (const auto& f : r.faults) faults += (faults.empty() ? "" : "; ") + f;
    out << ',' << csv_field(faults) << ',' << r.exit_code << ',' << num(r.scenario_s, 8) << '\n';
  }
  return out.str();
}

std::string to_junit(const Summary& s) {
  std::ostringstream out;
  const std::size_t cases = s.results.size() * (s.criteria.size() + 1);
  std::size_t failures = 0;
  for (const auto& r : s.results) {
    if (r.exit_code != 0 || !r.error.empty()) ++failures;
    for (const auto& o : r.outcomes) failures += o.pass ? 0 : 1;
  }
  double wall = 0;
  for (const auto& r : s.results) wall += r.wall_s;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<testsuites name=\"" << xml_escape(s.campaign) << "\" tests=\"" << cases << "\" failures=\"" << failures
      << "\" time=\"" << num(wall, 6) << "\">\n";
  for (const auto& r : s.results) {
    out << "  <testsuite name=\"" << xml_escape(s.campaign) << ".run" << r.index << "\" tests=\""
        << s.criteria.size() + 1 << "\" time=\"" << num(r.wall_s, 6) << "\">\n";
    out << "    <testcase classname=\"" << xml_escape(s.campaign) << ".run" << r.index << "\" name=\"runs\" time=\""
        << num(r.wall_s, 6) << "\">";
    if (r.exit_code != 0 || !r.error.empty()) {
      out << "<failure message=\"" << xml_escape(r.error.empty() ? "exit code " + std::to_string(r.exit_code) : r.error)
          << "\"/>";
    }
    out << "</testcase>\n";
    for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
      const Outcome& o = r.outcomes[i];
      out << "    <testcase classname=\"" << xml_escape(s.campaign) << ".run" << r.index << "\" name=\""
          << xml_escape(s.criteria[i]) << "\" time=\"0\">";
      if (!o.pass) out << "<failure message=\"" << xml_escape(o.why) << "\"/>";
      out << "</testcase>\n";
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
  return out.str();
}

std::string to_html(const Summary& s, const std::string& rerun) {
  std::ostringstream h;
  const std::uint64_t failed = s.failed();
  h << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>" << xml_escape(s.campaign)
    << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1100px}"
       "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
       ".fail{color:#b00}.pass{color:#070}code{background:#f4f4f4;padding:1px 4px}"
       ".plots{display:flex;flex-wrap:wrap;gap:1em}</style></head><body>\n";
  h << "<h1>Campaign " << xml_escape(s.campaign) << "</h1>\n<p>" << xml_escape(s.campaign_file) << " on "
    << xml_escape(s.scenario) << ": " << s.results.size() << " of " << s.runs << " runs, <b class=\""
    << (failed ? "fail" : "pass") << "\">" << failed << " failed</b>.</p>\n";
  // Failures first: what a reader came for.
  if (failed > 0) {
    h << "<h2 id=\"failed\">Failed runs</h2>\n<table><tr><th>run</th><th>what did not hold</th><th>re-run it exactly</th></tr>\n";
    for (const auto& r : s.results) {
      if (r.passed()) continue;
      std::string why = r.error.empty() && r.exit_code != 0 ? "devre run exited " + std::to_string(r.exit_code) : r.error;
      for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
        if (!r.outcomes[i].pass) why += (why.empty() ? "" : "; ") + s.criteria[i] + ": " + r.outcomes[i].why;
      }
      h << "<tr><td>" << r.index << "</td><td style=\"text-align:left\">" << xml_escape(why) << "</td><td><code>"
        << xml_escape(rerun + " " + std::to_string(r.index)) << "</code></td></tr>\n";
    }
    h << "</table>\n";
  }
  // Each criterion's distribution: a histogram of its value over the runs.
  h << "<h2 id=\"criteria\">Criteria</h2>\n<div class=\"plots\">\n";
  for (std::size_t i = 0; i < s.criteria.size(); ++i) {
    std::vector<double> v;
    std::size_t pass = 0;
    for (const auto& r : s.results) {
      if (i < r.outcomes.size() && std::isfinite(r.outcomes[i].value)) v.push_back(r.outcomes[i].value);
      if (i < r.outcomes.size() && r.outcomes[i].pass) ++pass;
    }
    const double w = 320, ht = 160;
    h << "<figure><svg width=\"" << w << "\" height=\"" << ht + 30 << "\" viewBox=\"0 0 " << w << ' ' << ht + 30
      << "\"><rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>";
    if (!v.empty()) {
      const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
      const int bins = 20;
      const double span = hi > lo ? hi - lo : 1.0;
      std::vector<int> count(bins, 0);
      for (double x : v) ++count[std::min(bins - 1, static_cast<int>((x - lo) / span * bins))];
      const int top = *std::max_element(count.begin(), count.end());
      for (int b = 0; b < bins; ++b) {
        const double bh = (ht - 10) * count[b] / top;
        h << "<rect x=\"" << b * w / bins + 1 << "\" y=\"" << ht - bh << "\" width=\"" << w / bins - 2 << "\" height=\""
          << bh << "\" fill=\"#4a7ab5\"/>";
      }
      h << "<text x=\"2\" y=\"" << ht + 14 << "\" font-size=\"11\">" << num(lo) << "</text><text x=\"" << w - 2
        << "\" y=\"" << ht + 14 << "\" font-size=\"11\" text-anchor=\"end\">" << num(hi) << "</text>";
    }
    h << "</svg><figcaption><b>" << xml_escape(s.criteria[i]) << "</b>: " << xml_escape(s.described[i]) << "<br>" << pass
      << " of " << s.results.size() << " passed</figcaption></figure>\n";
  }
  h << "</div>\n";
  // Each criterion whose value varies against each drawn number: where a criterion stops holding.
  std::vector<std::size_t> varying;
  for (std::size_t i = 0; i < s.criteria.size(); ++i) {
    double lo = 1e300, hi = -1e300;
    for (const auto& r : s.results) {
      if (i < r.outcomes.size() && std::isfinite(r.outcomes[i].value)) {
        lo = std::min(lo, r.outcomes[i].value);
        hi = std::max(hi, r.outcomes[i].value);
      }
    }
    if (hi > lo) varying.push_back(i);
  }
  auto number = [](const std::string& v, double& x) {
    char* end = nullptr;
    x = std::strtod(v.c_str(), &end);
    return !v.empty() && *end == '\0' && std::isfinite(x);
  };
  if (!varying.empty() && !s.results.empty() && s.results.size() > 1) {
    h << "<h2 id=\"against\">Against the drawn values</h2>\n<div class=\"plots\">\n";
    const auto& keys = s.results.front().values;
    for (std::size_t c : varying) {
      for (std::size_t k = 0; k < keys.size(); ++k) {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        bool all_numbers = true;
        for (const auto& r : s.results) {
          double x = 0;
          if (k >= r.values.size() || !number(r.values[k].second, x)) {
            all_numbers = false;
            break;
          }
          x0 = std::min(x0, x);
          x1 = std::max(x1, x);
          const double y = r.outcomes[c].value;
          if (std::isfinite(y)) {
            y0 = std::min(y0, y);
            y1 = std::max(y1, y);
          }
        }
        if (!all_numbers || !(x1 > x0) || !(y1 >= y0)) continue;
        const double w = 320, ht = 200, m = 30;
        const double ys = y1 > y0 ? y1 - y0 : 1.0;
        h << "<figure><svg width=\"" << w << "\" height=\"" << ht << "\"><rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>";
        for (const auto& r : s.results) {
          double x = 0;
          number(r.values[k].second, x);
          const double y = r.outcomes[c].value;
          if (!std::isfinite(y)) continue;
          h << "<circle r=\"3\" cx=\"" << m + (x - x0) / (x1 - x0) * (w - m - 10) << "\" cy=\""
            << ht - m - (y - y0) / ys * (ht - m - 10) << "\" fill=\"" << (r.outcomes[c].pass ? "#4a7ab5" : "#d00") << "\"/>";
        }
        h << "<text x=\"" << m << "\" y=\"" << ht - 8 << "\" font-size=\"11\">" << num(x0) << "</text><text x=\"" << w - 10
          << "\" y=\"" << ht - 8 << "\" font-size=\"11\" text-anchor=\"end\">" << num(x1) << "</text><text x=\"2\" y=\"12\" "
          << "font-size=\"11\">" << num(y1) << "</text><text x=\"2\" y=\"" << ht - m << "\" font-size=\"11\">" << num(y0)
          << "</text></svg><figcaption><b>" << xml_escape(s.criteria[c]) << "</b> against " << xml_escape(keys[k].first)
          << " (failed runs in red)</figcaption></figure>\n";
      }
    }
    h << "</div>\n";
  }
  // Every run's track (x, y as navigated) and depth against time; failed runs in red.
  bool any_track = std::any_of(s.results.begin(), s.results.end(), [](const RunResult& r) { return r.track.size() > 1; });
  if (any_track) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, t1 = 0, d1 = 0.1;
    for (const auto& r : s.results) {
      for (const auto& p : r.track) {
        x0 = std::min(x0, p[1]); x1 = std::max(x1, p[1]);
        y0 = std::min(y0, p[2]); y1 = std::max(y1, p[2]);
        t1 = std::max(t1, p[0]); d1 = std::max(d1, p[3]);
      }
    }
    const double span = std::max({x1 - x0, y1 - y0, 1.0});
    const double W = 480, H = 300;
    h << "<h2 id=\"runs\">Runs</h2>\n<div class=\"plots\"><figure><svg width=\"" << W << "\" height=\"" << W << "\">"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>";
    for (const auto& r : s.results) {
      h << "<polyline fill=\"none\" stroke-width=\"1\" stroke=\"" << (r.passed() ? "#4a7ab580" : "#d00") << "\" points=\"";
      // North (x) up, east (y) to the right.
      for (const auto& p : r.track) h << (p[2] - y0) / span * (W - 20) + 10 << ',' << W - 10 - (p[1] - x0) / span * (W - 20) << ' ';
      h << "\"/>";
    }
    h << "</svg><figcaption>track as navigated (north up, east right), " << num(span, 3)
      << " m across; failed runs in red</figcaption></figure>\n";
    h << "<figure><svg width=\"" << W << "\" height=\"" << H << "\"><rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>";
    for (const auto& r : s.results) {
      h << "<polyline fill=\"none\" stroke-width=\"1\" stroke=\"" << (r.passed() ? "#4a7ab580" : "#d00") << "\" points=\"";
      for (const auto& p : r.track) h << p[0] / std::max(t1, 1.0) * (W - 20) + 10 << ',' << p[3] / d1 * (H - 20) + 10 << ' ';
      h << "\"/>";
    }
    h << "</svg><figcaption>depth against time (down is deeper; 0 to " << num(d1, 3) << " m, 0 to " << num(t1, 4)
      << " s)</figcaption></figure></div>\n";
  }
  // Every run.
  h << "<h2 id=\"every\">Every run</h2>\n<table><tr><th>run</th><th>seed</th>";
  if (!s.results.empty()) {
    for (const auto& [k, v] : s.results.front().values) h << "<th>" << xml_escape(k) << "</th>";
  }
  for (const auto& c : s.criteria) h << "<th>" << xml_escape(c) << "</th>";
  h << "<th>faults</th></tr>\n";
  for (const auto& r : s.results) {
    h << "<tr><td class=\"" << (r.passed() ? "pass" : "fail") << "\">" << r.index << "</td><td>" << r.seed << "</td>";
    for (const auto& [k, v] : r.values) h << "<td>" << xml_escape(v) << "</td>";
    for (const auto& o : r.outcomes) h << "<td class=\"" << (o.pass ? "pass" : "fail") << "\">" << xml_escape(o.shown) << "</td>";
    std::string faults;
    for (const auto& f : r.faults) faults += (faults.empty() ? "" : "<br>") + xml_escape(f);
    h << "<td style=\"text-align:left\">" << faults << "</td></tr>\n";
  }
  h << "</table>\n</body></html>\n";
  return h.str();
}

void Summary::write(const std::filesystem::path& dir, const std::string& rerun) const {
  std::filesystem::create_directories(dir);
  nlohmann::ordered_json j;
  j["campaign"] = campaign;
  j["campaign_file"] = campaign_file;
  j["scenario"] = scenario;
  j["runs"] = runs;
  j["finished"] = results.size();
  j["failed"] = failed();
  j["criteria"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < criteria.size(); ++i) j["criteria"].push_back({{"name", criteria[i]}, {"check", described[i]}});
  j["results"] = nlohmann::ordered_json::array();
  for (const auto& r : results) {
    auto rj = r.to_json();
    rj.erase("track");
    rj.erase("wall_s");  // the machine's, not the run's: a summary is the same wherever it ran
    j["results"].push_back(rj);
  }
  write_file(dir / "summary.json", j.dump(1) + "\n");
  write_file(dir / "summary.csv", to_csv(*this));
  write_file(dir / "junit.xml", to_junit(*this));
  write_file(dir / "report.html", to_html(*this, rerun));
}

}  // namespace devre::campaign
