#pragma once
// The registry of every component kind built into DEVRE.

#include "devre/runtime/component.h"

namespace devre {

// Adds every built-in component kind to `registry`.
void register_builtin_components(ComponentRegistry& registry);

// A registry holding every built-in kind.
const ComponentRegistry& builtin_registry();

}  // namespace devre
