#pragma once
// A behaviour's fuzzy IF-THEN rules, read from an FLL file (fuzzylite's language, fuzzylite 6)
// that a user reads and edits (scenarios/rules/*.fll), evaluated by fuzzylite's engine. No DDS.
//
// Loading checks what fuzzylite alone does not: every input and output variable must be one the
// reactive component can feed or apply (the Vocabulary), and every rule must load (fuzzylite
// only logs a rule that names an unknown variable or term, and drops it). Errors are ConfigError
// "FILE:LINE:1: KEY: problem" at the line in the FLL file.

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fl {
class Engine;
}

namespace devre::reactive_core {

// What the reactive component can feed a rule base (inputs) and what it applies from one
// (outputs); name -> meaning with its unit.
struct Vocabulary {
  std::map<std::string, std::string> inputs;
  std::map<std::string, std::string> outputs;
};

// The reactive component's vocabulary (docs/ARCHITECTURE.md lists it).
const Vocabulary& reactive_vocabulary();

class RuleBase {
 public:
  // Throws ConfigError (file, line, key) for a file that does not parse, a variable outside
  // `vocabulary`, a rule that does not load, or a rule base without rules or outputs.
  static RuleBase load(const std::filesystem::path& fll, const Vocabulary& vocabulary);

  RuleBase(RuleBase&&) noexcept;
  RuleBase& operator=(RuleBase&&) noexcept;
  ~RuleBase();

  const std::string& name() const { return name_; }
  const std::filesystem::path& file() const { return file_; }
  const std::vector<std::string>& inputs() const { return inputs_; }
  const std::vector<std::string>& outputs() const { return outputs_; }

  struct Result {
    std::map<std::string, double> outputs;  // NaN where no rule fired for that output
    double activation = 0.0;                // the largest firing degree of the rules, [0, 1]
  };
  // Each input is clamped to its variable's range (so that the universe's edges hold beyond
  // it). Throws std::invalid_argument for a missing or non-finite input.
  Result evaluate(const std::map<std::string, double>& inputs);

 private:
  RuleBase() = default;
  std::unique_ptr<fl::Engine> engine_;
  std::filesystem::path file_;
  std::string name_;
  std::vector<std::string> inputs_, outputs_;
};

}  // namespace devre::reactive_core
