#pragma once
// What a node header includes: the component model (component.h) and the declaration of the
// hooks every node overrides, written once. A node with more hooks (deactivate, shutdown,
// rate_hz) declares those after it:
//
//   class ClockComponent final : public Component {
//     DEVRE_NODE_HOOKS;
//    private:
//     Writer<system::Clock> writer_;
//   };

#include "devre/runtime/component.h"

// configure, activate and step, public (component.h says what each does).
#define DEVRE_NODE_HOOKS                                  \
 public:                                                  \
  void configure(const ComponentConfig& config) override; \
  void activate(Context& ctx) override;                   \
  void step(Context& ctx) override
