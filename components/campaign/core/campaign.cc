#include "campaign/campaign.h"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace devre::campaign {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t Rng::next() {
  state_ += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

std::string to_string(const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return exact_number(*d);
  return std::get<std::string>(v);
}

namespace {

Value scalar_value(const ConfigNode& n) {
  if (!n.is_scalar()) n.fail("", "a number or a name");
  const std::string text = n.as_string();
  char* end = nullptr;
  const double d = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') {
    if (!std::isfinite(d)) n.fail("", "'" + text + "' is not finite");
    return d;
  }
  return text;
}

}  // namespace

Distribution Distribution::read(const ConfigNode& node) {
  Distribution d;
  std::ostringstream desc;
  if (node.is_sequence()) {
    d.kind_ = Kind::kCycle;
    for (const auto& item : node.items()) d.items_.push_back(scalar_value(item));
    if (d.items_.empty()) node.fail("", "an empty list (give the values the runs take in turn)");
    desc << "the list of " << d.items_.size() << " in turn";
  } else if (node.is_map()) {
    const auto entries = node.entries();
    if (entries.size() != 1) node.fail("", "one distribution (uniform: [lo, hi], normal: [mean, sd], choice: [...])");
    const auto& [kind, args] = entries.front();
    if (kind == "uniform" || kind == "normal") {
      const auto ab = node.numbers(kind, 2);
      d.a_ = ab[0];
      d.b_ = ab[1];
      if (kind == "uniform") {
        d.kind_ = Kind::kUniform;
        if (!(d.a_ < d.b_)) node.fail(kind, "[" + format_number(d.a_) + ", " + format_number(d.b_) + "]: the low bound must be below the high one");
        desc << "uniform in [" << format_number(d.a_) << ", " << format_number(d.b_) << "]";
      } else {
        d.kind_ = Kind::kNormal;
        if (!(d.b_ > 0)) node.fail(kind, "the standard deviation " + format_number(d.b_) + " must be positive");
        desc << "normal (" << format_number(d.a_) << ", sd " << format_number(d.b_) << ")";
      }
    } else if (kind == "choice") {
      d.kind_ = Kind::kChoice;
      for (const auto& item : args.items()) d.items_.push_back(scalar_value(item));
      if (d.items_.empty()) node.fail(kind, "an empty choice");
      desc << "one of " << d.items_.size() << " at random";
    } else {
      node.fail(kind, "unknown distribution (allowed: uniform, normal, choice, or a list)");
    }
  } else {
    d.kind_ = Kind::kFixed;
    d.items_.push_back(scalar_value(node));
    desc << to_string(d.items_.front());
  }
  d.describe_ = desc.str();
  return d;
}

Value Distribution::draw(std::uint64_t k, Rng& rng) const {
  switch (kind_) {
    case Kind::kFixed: return items_.front();
    case Kind::kCycle: return items_[k % items_.size()];
    case Kind::kUniform: return a_ + (b_ - a_) * rng.uniform();
    case Kind::kNormal: return a_ + b_ * rng.normal();
    case Kind::kChoice: return items_[static_cast<std::size_t>(rng.uniform() * static_cast<double>(items_.size()))];
  }
  return items_.front();
}

Campaign Campaign::load(const std::filesystem::path& file, const Contract& contract) {
  const ConfigNode root = ConfigNode::load_file(file);
  if (!root.is_map()) root.fail("", "a campaign is a map (scenario, runs, seed, vary, faults, criteria)");
  root.allow_keys({"name", "description", "scenario", "runs", "seed", "duration_s", "vary", "faults", "criteria"});
  Campaign c;
  c.file_ = file;
  c.name_ = root.string_or("name", file.stem().string());
  c.scenario_ = root.file_path("scenario");
  c.runs_ = static_cast<std::uint64_t>(root.integer("runs", Range::between(1, 1'000'000)));
  c.seed_ = static_cast<std::uint64_t>(root.integer_or("seed", 1, Range::between(0, 9.0e15)));
  if (root.has("duration_s")) c.duration_s_ = root.number("duration_s", Range::positive());
  const ConfigNode scenario = ConfigNode::load_file(c.scenario_);
  if (auto vary = root.find("vary")) {
    for (const auto& [key, node] : vary->entries()) {
      if (key == "seed") vary->fail(key, "each run's seed is drawn from the campaign's seed: vary the campaign's seed: instead");
      // Every key of the path but the last must be in the scenario; the last may be new (a
      // component's key left at its default), and the component checks it (check_run).
      const auto dot = key.rfind('.');
      const std::string parent = dot == std::string::npos ? "" : key.substr(0, dot);
      if (!has_key_path(scenario, key) && !(parent.empty() || has_key_path(scenario, parent))) {
        vary->fail(key, "the scenario " + c.scenario_.filename().string() + " has no " + parent +
                            " (give it a section there to vary a key of it here)");
      }
      c.varied_.push_back({key, Distribution::read(node), node});
    }
  }
  if (auto faults = root.find("faults")) {
    for (const auto& f : faults->items()) {
      if (!f.is_map()) f.fail("", "a fault is a map (device, kind, at_s, ...; probability)");
      FaultDraw fd;
      fd.at = f;
      for (const auto& [key, node] : f.entries()) {
        if (key == "probability") {
          fd.probability = f.number("probability", Range::between(0, 1));
          continue;
        }
        fd.keys.emplace_back(key, Distribution::read(node));
      }
      c.faults_.push_back(std::move(fd));
    }
  }
  const ConfigNode criteria = root.child("criteria");
  for (const auto& [name, node] : criteria.entries()) {
    c.criteria_.push_back(Criterion::read(name, node, contract));
  }
  if (c.criteria_.empty()) root.fail("criteria", "a campaign judges its runs: give at least one criterion");
  return c;
}

std::vector<std::string> Campaign::topics() const {
  std::set<std::string> t;
  for (const auto& c : criteria_) {
    if (c.of) t.insert(c.of->topic);
    if (c.minus) t.insert(c.minus->topic);
  }
  return {t.begin(), t.end()};
}

Run Campaign::draw(std::uint64_t k) const {
  Run run;
  run.index = k;
  // The run's own stream and its scenario's seed, from the campaign's seed and k alone.
  const std::uint64_t base = mix64(seed_ ^ mix64(k + 1));
  run.seed = mix64(base) % 9'000'000'000'000'000ULL;
  Rng rng(base);
  run.overrides.set.emplace_back("seed", YAML::Node(std::to_string(run.seed)));
  if (duration_s_) run.overrides.set.emplace_back("duration_s", YAML::Node(exact_number(*duration_s_)));
  for (const auto& v : varied_) {
    const Value value = v.from.draw(k, rng);
    run.values.emplace_back(v.key, value);
    run.overrides.set.emplace_back(v.key, YAML::Node(to_string(value)));
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultDraw& f = faults_[i];
    // Every fault draws the same numbers whether it happens or not: one fault's probability
    // does not move another's values.
    const bool happens = rng.uniform() < f.probability;
    YAML::Node fault(YAML::NodeType::Map);
    for (const auto& [key, d] : f.keys) {
      const Value value = d.draw(k, rng);
      fault[key] = to_string(value);
    }
    if (!happens) continue;
    run.faults.push_back(i);
    run.overrides.faults.push_back(fault);
  }
  return run;
}

}  // namespace devre::campaign
