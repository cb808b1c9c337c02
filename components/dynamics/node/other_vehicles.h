#pragma once
// The other vehicles of a fleet as one vehicle's simulated world knows them: each one's hull (its
// vehicle file's envelope box) where its sim/state last put it. The dynamics keeps its hull out
// of theirs; the sonar sees them.
//
//   OtherVehicles others;
//   others.configure(config);   // the scenario's vehicles but this instance's own
//   others.activate(ctx);       // a reader of each one's sim/state
//   others.take();              // in each step: the newest pose of each
//   for (const auto& [hull, eta] : others.posed()) ...

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "devre/runtime/node.h"
#include "dynamics/hull.h"

namespace devre {

class OtherVehicles {
 public:
  void configure(const ComponentConfig& config);
  void activate(Context& ctx);
  void take();
  bool empty() const { return others_.empty(); }
  // Each other vehicle seen so far: its hull and its pose.
  std::vector<std::pair<const dynamics::HullBox*, dynamics::Vector6d>> posed() const;
  // The name of the vehicle whose hull `hull` is.
  const std::string& name_of(const dynamics::HullBox* hull) const;

 private:
  struct Other {
    std::string vehicle;
    dynamics::HullBox hull;
    std::optional<dynamics::Vector6d> eta;
    Reader<sim::State> state_in;
  };
  std::vector<Other> others_;
};

}  // namespace devre
