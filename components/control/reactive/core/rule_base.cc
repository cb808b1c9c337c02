#include "reactive/rule_base.h"

#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "devre/runtime/config.h"
#include "devre/runtime/pattern.h"

namespace devre::reactive_core {
namespace {

std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string first_line_of(const std::string& message) {
  const auto end = message.find('\n');
  std::string s = message.substr(0, end);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

// The FLL key of a line ("term", "rule", "range"...), or "" for a blank line.
std::string key_of(const std::string& line) {
  const auto start = line.find_first_not_of(" \t");
  if (start == std::string::npos) return "";
  const auto colon = line.find(':', start);
  return line.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
}

// The first line (1-based) holding one of the <tokens> of a fuzzylite message, or 1.
int line_of_tokens(const std::vector<std::string>& lines, const std::string& message) {
  static const Pattern token("<([^<>]+)>");
  std::vector<std::string> wanted;
  for (const std::string& t : token.find_all(message, 1)) {
    wanted.push_back(t);
    const auto colon = t.find(':');
    if (colon != std::string::npos) wanted.push_back(t.substr(0, colon));
  }
  for (const auto& w : wanted) {
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].find(w) != std::string::npos) return static_cast<int>(i) + 1;
    }
  }
  return 1;
}

int line_of_variable(const std::vector<std::string>& lines, const char* kind, const std::string& name) {
  const Pattern re(std::string("^\\s*") + kind + ":\\s*" + name + "\\s*$");
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (re.matches(lines[i])) return static_cast<int>(i) + 1;
  }
  return 1;
}

int line_of_rule(const std::vector<std::string>& lines, const std::string& text) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (key_of(lines[i]) == "rule" && lines[i].find(text) != std::string::npos) return static_cast<int>(i) + 1;
  }
  return 1;
}

std::string allowed(const std::map<std::string, std::string>& names) {
  std::vector<std::string> v;
  for (const auto& [n, what] : names) v.push_back(n);
  return join(v);
}

}  // namespace

const Vocabulary& reactive_vocabulary() {
  static const Vocabulary v{
      {
          {"heading_error_deg", "goal heading minus navigation heading, [-180, 180) [deg]"},
          {"depth_error_m", "goal depth minus navigation depth, positive: go deeper [m]"},
          {"depth_m", "navigation depth [m]"},
          {"speed_mps", "navigation speed through the water [m/s]"},
          {"bearing_error_deg", "bearing to the goal point minus heading, [-180, 180) [deg]"},
          {"distance_m", "horizontal distance to the goal point [m]"},
          {"range_forward_m", "forward sonar range (its maximum when no echo) [m]"},
          {"range_port_m", "port sonar range [m]"},
          {"range_starboard_m", "starboard sonar range [m]"},
          {"range_down_m", "down-looking sonar range (altitude) [m]"},
          {"standoff_error_m", "distance to the followed wall minus the standoff, positive: too far [m]"},
          {"wall_angle_deg", "heading relative to the followed wall, positive: closing on it [deg]"},
          {"clearance_forward_m", "forward sonar range minus the avoidance distance [m]"},
          {"clearance_port_m", "port sonar range minus the avoidance distance [m]"},
          {"clearance_starboard_m", "starboard sonar range minus the avoidance distance [m]"},
          {"side_balance_m", "starboard minus port sonar range, positive: more room to starboard [m]"},
          {"speed_goal_mps", "the behaviour's speed parameter [m/s]"},
          {"deadman", "1 while the operator holds the deadman and teleop samples keep coming, else 0"},
          {"joy_surge", "joystick surge demand, forward + [-1, 1]"},
          {"joy_yaw", "joystick yaw demand, clockwise + [-1, 1]"},
          {"joy_heave", "joystick heave demand, down + [-1, 1]"},
      },
      {
          {"turn_deg", "heading change: heading set point = navigation heading + turn [deg]"},
          {"surge_mps", "surge speed set point [m/s]"},
          {"dive_m", "depth change: depth set point = navigation depth + dive [m]"},
      }};
  return v;
}

RuleBase::RuleBase(RuleBase&&) noexcept = default;
RuleBase& RuleBase::operator=(RuleBase&&) noexcept = default;
RuleBase::~RuleBase() = default;

RuleBase RuleBase::load(const std::filesystem::path& fll, const Vocabulary& vocabulary) {
  const std::string file = fll.string();
  if (!std::filesystem::is_regular_file(fll)) throw ConfigError(file, 1, 1, "", "no such rule file");
  const auto lines = read_lines(fll);
  fl::fuzzylite::setLogging(false);  // its complaints become our errors below
  RuleBase rb;
  rb.file_ = fll;
  try {
    rb.engine_.reset(fl::FllImporter().fromFile(file));
  } catch (const std::exception& e) {
    const std::string why = first_line_of(e.what());
    const int line = line_of_tokens(lines, why);
    throw ConfigError(file, line, 1, key_of(lines.empty() ? "" : lines[static_cast<std::size_t>(line - 1)]),
                      "does not parse: " + why);
  }
  fl::Engine& e = *rb.engine_;
  rb.name_ = e.getName();
  // Each variable the file declares must be one the reactive layer knows, in its role.
  const auto variables = [&](const char* section, const std::vector<std::string>& names, const auto& known,
                             const char* role, std::vector<std::string>& into) {
    for (const std::string& n : names) {
      if (!known.count(n)) {
        throw ConfigError(file, line_of_variable(lines, section, n), 1, section,
                          "'" + n + "' is not " + role + " (allowed: " + allowed(known) + ")");
      }
      into.push_back(n);
    }
  };
  std::vector<std::string> inputs, outputs;
  for (const fl::InputVariable* v : e.inputVariables()) inputs.push_back(v->getName());
  for (const fl::OutputVariable* v : e.outputVariables()) outputs.push_back(v->getName());
  variables("InputVariable", inputs, vocabulary.inputs, "an input the reactive layer feeds", rb.inputs_);
  variables("OutputVariable", outputs, vocabulary.outputs, "an output the reactive layer applies", rb.outputs_);
  if (rb.outputs_.empty()) throw ConfigError(file, 1, 1, "OutputVariable", "the rule base has no output variable");
  std::size_t rules = 0;
  for (std::size_t b = 0; b < e.numberOfRuleBlocks(); ++b) {
    for (fl::Rule* r : e.getRuleBlock(b)->rules()) {
      if (!r->isLoaded()) {
        std::string why = "does not load";
        try {
          std::unique_ptr<fl::Rule>(fl::Rule::parse(r->getText(), &e));
        } catch (const std::exception& ex) {
          why = first_line_of(ex.what());
        }
        throw ConfigError(file, line_of_rule(lines, r->getText()), 1, "rule", "'" + r->getText() + "': " + why);
      }
      ++rules;
    }
  }
  if (rules == 0) throw ConfigError(file, 1, 1, "RuleBlock", "the rule base has no rules");
  std::string status;
  if (!e.isReady(&status)) throw ConfigError(file, 1, 1, "Engine", "not ready: " + first_line_of(status));
  return rb;
}

RuleBase::Result RuleBase::evaluate(const std::map<std::string, double>& inputs) {
  fl::Engine& e = *engine_;
  for (const auto& n : inputs_) {
    const auto it = inputs.find(n);
    if (it == inputs.end()) throw std::invalid_argument(name_ + ": input " + n + " missing");
    if (!std::isfinite(it->second)) throw std::invalid_argument(name_ + ": input " + n + " not finite");
    fl::InputVariable* v = e.getInputVariable(n);
    v->setValue(std::clamp(it->second, v->getMinimum(), v->getMaximum()));
  }
  e.process();
  Result r;
  for (const auto& n : outputs_) r.outputs[n] = e.getOutputVariable(n)->getValue();
  for (std::size_t b = 0; b < e.numberOfRuleBlocks(); ++b) {
    for (const fl::Rule* rule : e.getRuleBlock(b)->rules()) r.activation = std::max(r.activation, rule->getActivationDegree());
  }
  return r;
}

}  // namespace devre::reactive_core
