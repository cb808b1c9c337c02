#include "registry.h"

#include "system/clock_component.h"
#include "system/monitor_component.h"

namespace devre {

void register_builtin_components(ComponentRegistry& registry) {
  registry.add("clock", Role::kControl, "publishes the scenario clock on sim/clock",
               [] { return std::make_unique<ClockComponent>(); });
  registry.add("monitor", Role::kControl, "watches every component's heartbeat and reports",
               [] { return std::make_unique<MonitorComponent>(); });
}

const ComponentRegistry& builtin_registry() {
  static const ComponentRegistry kRegistry = [] {
    ComponentRegistry r;
    register_builtin_components(r);
    return r;
  }();
  return kRegistry;
}

}  // namespace devre
