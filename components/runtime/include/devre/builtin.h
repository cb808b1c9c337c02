#pragma once
// The factories of the component kinds built into DEVRE, one per kind, named after it: each is
// defined beside its component (in its node's source), and components/registry.cc gathers them
// into the registry. The registry so compiles no component's class: it compiled every component's
// readers and writers again, 11 s of a build.

#include <memory>

namespace devre {

class Component;

namespace builtin {
std::unique_ptr<Component> acoustic();
std::unique_ptr<Component> bottle();
std::unique_ptr<Component> clock();
std::unique_ptr<Component> compass();
std::unique_ptr<Component> console();
std::unique_ptr<Component> deliberative();
std::unique_ptr<Component> depth();
std::unique_ptr<Component> depth_log();
std::unique_ptr<Component> dynamics();
std::unique_ptr<Component> execution();
std::unique_ptr<Component> fleet_log();
std::unique_ptr<Component> leak();
std::unique_ptr<Component> lowlevel();
std::unique_ptr<Component> mapper();
std::unique_ptr<Component> monitor();
std::unique_ptr<Component> navigation();
std::unique_ptr<Component> reactive();
std::unique_ptr<Component> recorder();
std::unique_ptr<Component> replay();
std::unique_ptr<Component> safety();
std::unique_ptr<Component> setpoints();
std::unique_ptr<Component> sonar();
std::unique_ptr<Component> sources();
std::unique_ptr<Component> speed();
std::unique_ptr<Component> thrusters();
std::unique_ptr<Component> track_log();
}  // namespace builtin
}  // namespace devre
