#include "campaign/criteria.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace devre::campaign {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const char* take_name(Criterion::Take t) {
  switch (t) {
    case Criterion::Take::kMax: return "max";
    case Criterion::Take::kMin: return "min";
    case Criterion::Take::kMaxAbs: return "max_abs";
    case Criterion::Take::kMean: return "mean";
    case Criterion::Take::kFirst: return "first";
    case Criterion::Take::kLast: return "last";
    case Criterion::Take::kCount: return "count";
  }
  return "?";
}

// Splits "position_m.x" / "rpm[2]" into steps: names and indexes.
std::vector<std::string> steps_of(const std::string& field) {
  std::vector<std::string> steps;
  std::string cur;
  for (char c : field) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) steps.push_back(cur);
      cur.clear();
      if (c == '[') steps.emplace_back("[");
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) steps.push_back(cur);
  return steps;
}

// The field's type in `type`, or nullptr with `why`.
const introspect::Type* field_type(const introspect::Type* type, const std::string& field, std::string& why) {
  const auto steps = steps_of(field);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i] == "[") {
      if (type->kind != introspect::Kind::kSequence && type->kind != introspect::Kind::kArray) {
        why = "is not a list";
        return nullptr;
      }
      ++i;  // the index itself
      if (i >= steps.size() || steps[i].find_first_not_of("0123456789") != std::string::npos) {
        why = "has a list index that is not a number";
        return nullptr;
      }
      if (type->kind == introspect::Kind::kArray && std::stoul(steps[i]) >= type->bound) {
        why = "has an index past the array's " + std::to_string(type->bound);
        return nullptr;
      }
      type = type->element;
      continue;
    }
    if (type->kind != introspect::Kind::kStruct) {
      why = "goes below a field that is not a struct";
      return nullptr;
    }
    const auto m = std::find_if(type->members.begin(), type->members.end(),
                                [&](const introspect::Member& x) { return x.name == steps[i]; });
    if (m == type->members.end()) {
      std::vector<std::string> names;
      for (const auto& x : type->members) names.push_back(x.name);
      why = "has no field " + steps[i] + " (allowed: " + join(names) + ")";
      return nullptr;
    }
    type = m->type;
  }
  return type;
}

bool numeric(introspect::Kind k) {
  using introspect::Kind;
  return k != Kind::kStruct && k != Kind::kSequence && k != Kind::kArray && k != Kind::kString;
}

FieldRef read_field(const ConfigNode& node, const Contract& contract) {
  FieldRef ref;
  ref.topic = node.string("topic");
  ref.field = node.string("field");
  const introspect::Type* type = contract.type_of(ref.topic);
  if (type == nullptr) node.fail("topic", "no topic " + ref.topic + " in the contract (allowed: " + join(contract.topics) + ")");
  std::string why;
  const introspect::Type* f = field_type(type, ref.field, why);
  if (f == nullptr) node.fail("field", ref.topic + " (" + type->name + ") " + why);
  if (f->kind == introspect::Kind::kEnum) ref.enumerators = f->enumerators;
  else if (!numeric(f->kind)) node.fail("field", ref.field + " of " + ref.topic + " is not a number or an enum");
  return ref;
}

// An enumerator's index by its name or the name without its prefix ("DONE" for MISSION_DONE).
std::optional<double> enumerator(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (n == name || (n.size() > name.size() && n.compare(n.size() - name.size(), name.size(), name) == 0 &&
                      n[n.size() - name.size() - 1] == '_')) {
      return static_cast<double>(i);
    }
  }
  return std::nullopt;
}

std::string shown(const Criterion& c, double v) {
  if (std::isnan(v)) return "none";
  if (c.of && !c.of->enumerators.empty() && c.take != Criterion::Take::kCount && c.take != Criterion::Take::kMean) {
    const auto i = static_cast<std::size_t>(v);
    return i < c.of->enumerators.size() ? c.of->enumerators[i] : format_number(v);
  }
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

Criterion Criterion::read(const std::string& name, const ConfigNode& node, const Contract& contract) {
  Criterion c;
  c.name = name;
  c.at = node;
  if (!node.is_map()) node.fail("", "a criterion is a map (topic, field, take and one verdict; or run: duration_s)");
  node.allow_keys({"topic", "field", "minus", "settle_s", "take", "after_s", "before_s", "run", "below", "above",
                   "at_most", "at_least", "equals", "one_of"});
  if (node.has("run")) {
    for (const char* k : {"topic", "field", "minus", "settle_s", "take"}) {
      if (node.has(k)) node.fail(k, "a criterion on the run itself (run:) takes no " + std::string(k));
    }
    c.run_key = node.choice("run", {"duration_s"});
  } else {
    c.of = read_field(node, contract);
    if (auto m = node.find("minus")) {
      m->allow_keys({"topic", "field"});
      c.minus = read_field(*m, contract);
      if (!c.minus->enumerators.empty()) m->fail("field", "the reference must be a number, not an enum");
      if (!c.of->enumerators.empty()) node.fail("minus", "an enum field has no difference");
    }
    c.settle_s = node.number_or("settle_s", 0.0, Range::at_least(0));
    if (node.has("settle_s") && !c.minus) node.fail("settle_s", "settles after a change of the reference: give minus:");
    const std::string take = node.choice_or("take", "max", {"max", "min", "max_abs", "mean", "first", "last", "count"});
    for (Take t : {Take::kMax, Take::kMin, Take::kMaxAbs, Take::kMean, Take::kFirst, Take::kLast, Take::kCount}) {
      if (take == take_name(t)) c.take = t;
    }
    if (c.take == Take::kMaxAbs && !c.of->enumerators.empty()) node.fail("take", "max_abs of an enum");
  }
  c.after_s = node.number_or("after_s", 0.0, Range::at_least(0));
  c.before_s = node.number_or("before_s", std::numeric_limits<double>::infinity(), Range::positive());
  if (c.before_s <= c.after_s) node.fail("before_s", "must be after after_s (" + format_number(c.after_s) + ")");
  int verdicts = 0;
  const bool by_name = c.of && !c.of->enumerators.empty() && c.take != Take::kCount && c.take != Take::kMean;
  auto bound = [&](const ConfigNode& v, const std::string& key) -> double {
    if (by_name) {
      const auto i = enumerator(c.of->enumerators, v.as_string());
      if (!i) v.fail("", "'" + v.as_string() + "' is not a value of " + c.of->field + " (allowed: " + join(c.of->enumerators) + ")");
      return *i;
    }
    (void)key;
    return v.as_number();
  };
  const std::pair<const char*, Verdict> kinds[] = {{"below", Verdict::kBelow},     {"above", Verdict::kAbove},
                                                   {"at_most", Verdict::kAtMost},  {"at_least", Verdict::kAtLeast},
                                                   {"equals", Verdict::kEquals},   {"one_of", Verdict::kOneOf}};
  for (const auto& [key, v] : kinds) {
    if (!node.has(key)) continue;
    ++verdicts;
    c.verdict = v;
    const ConfigNode b = node.child(key);
    if (v == Verdict::kOneOf) {
      for (const auto& item : b.items()) c.bounds.push_back(bound(item, key));
      if (c.bounds.empty()) node.fail(key, "an empty list");
    } else {
      c.bounds.push_back(bound(b, key));
    }
  }
  if (verdicts != 1) {
    node.fail("", verdicts == 0 ? "no verdict (give one of: below, above, at_most, at_least, equals, one_of)"
                                : "more than one verdict (give one of: below, above, at_most, at_least, equals, one_of)");
  }
  return c;
}

std::string Criterion::describe() const {
  std::ostringstream s;
  if (!of) {
    s << run_key;
  } else {
    s << take_name(take) << "(" << of->topic << "." << of->field;
    if (minus) s << " - " << minus->topic << "." << minus->field;
    s << ")";
  }
  static const char* ops[] = {"<", ">", "<=", ">=", "==", "in"};
  s << " " << ops[static_cast<int>(verdict)] << " ";
  for (std::size_t i = 0; i < bounds.size(); ++i) s << (i ? ", " : "") << shown(*this, bounds[i]);
  if (after_s > 0 || std::isfinite(before_s)) {
    s << " in [" << after_s << ", " << (std::isfinite(before_s) ? format_number(before_s) : std::string("end")) << ") s";
  }
  if (settle_s > 0) s << ", " << settle_s << " s after each change";
  return s.str();
}

std::optional<double> field_value(const nlohmann::ordered_json& decoded, const FieldRef& ref) {
  const nlohmann::ordered_json* v = &decoded;
  const auto steps = steps_of(ref.field);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (steps[i] == "[") {
      const std::size_t k = std::stoul(steps[++i]);
      if (!v->is_array() || k >= v->size()) return std::nullopt;
      v = &(*v)[k];
    } else {
      if (!v->is_object() || !v->contains(steps[i])) return std::nullopt;
      v = &(*v)[steps[i]];
    }
  }
  if (v->is_number()) return v->get<double>();
  if (v->is_boolean()) return v->get<bool>() ? 1.0 : 0.0;
  if (v->is_string() && !ref.enumerators.empty()) {
    const auto it = std::find(ref.enumerators.begin(), ref.enumerators.end(), v->get<std::string>());
    if (it != ref.enumerators.end()) return static_cast<double>(it - ref.enumerators.begin());
  }
  return std::nullopt;
}

Judge::Judge(const std::vector<Criterion>& criteria) : criteria_(criteria), state_(criteria.size()) {}

void Judge::sample(const std::string& topic, double t_s, const nlohmann::ordered_json& decoded) {
  for (std::size_t i = 0; i < criteria_.size(); ++i) {
    const Criterion& c = criteria_[i];
    State& st = state_[i];
    if (c.minus && topic == c.minus->topic) {
      if (const auto r = field_value(decoded, *c.minus); r && *r != st.reference) {
        st.reference = *r;
        st.reference_since_s = t_s;
      }
    }
    if (!c.of || topic != c.of->topic || t_s < c.after_s || t_s >= c.before_s) continue;
    auto v = field_value(decoded, *c.of);
    if (!v) continue;
    if (c.minus) {
      if (std::isnan(st.reference) || t_s - st.reference_since_s < c.settle_s) continue;
      *v -= st.reference;
    }
    const double x = c.take == Criterion::Take::kMaxAbs ? std::fabs(*v) : *v;
    const bool first = st.n == 0;
    switch (c.take) {
      case Criterion::Take::kMax:
      case Criterion::Take::kMaxAbs: st.acc = first ? x : std::max(st.acc, x); break;
      case Criterion::Take::kMin: st.acc = first ? x : std::min(st.acc, x); break;
      case Criterion::Take::kFirst: if (first) st.acc = x; break;
      case Criterion::Take::kLast: st.acc = x; break;
      case Criterion::Take::kMean:
      case Criterion::Take::kCount: break;
    }
    st.sum += x;
    ++st.n;
  }
}

std::vector<Outcome> Judge::judge(double duration_s) const {
  std::vector<Outcome> out;
  for (std::size_t i = 0; i < criteria_.size(); ++i) {
    const Criterion& c = criteria_[i];
    const State& st = state_[i];
    Outcome o;
    if (!c.of) o.value = duration_s;
    else if (c.take == Criterion::Take::kCount) o.value = static_cast<double>(st.n);
    else if (c.take == Criterion::Take::kMean) o.value = st.n > 0 ? st.sum / static_cast<double>(st.n) : kNaN;
    else o.value = st.acc;
    o.shown = shown(c, o.value);
    const double v = o.value;
    const double b = c.bounds.front();
    if (std::isnan(v)) {
      o.pass = false;
      o.why = c.of ? "no sample of " + c.of->topic + "." + c.of->field + " in the window" : "no value";
    } else {
      switch (c.verdict) {
        case Criterion::Verdict::kBelow: o.pass = v < b; break;
        case Criterion::Verdict::kAbove: o.pass = v > b; break;
        case Criterion::Verdict::kAtMost: o.pass = v <= b; break;
        case Criterion::Verdict::kAtLeast: o.pass = v >= b; break;
        case Criterion::Verdict::kEquals: o.pass = v == b; break;
        case Criterion::Verdict::kOneOf: o.pass = std::find(c.bounds.begin(), c.bounds.end(), v) != c.bounds.end(); break;
      }
      if (!o.pass) o.why = o.shown + " against " + c.describe();
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace devre::campaign
