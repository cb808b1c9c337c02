// A fleet (the scenario's vehicles:): each vehicle's instances named <vehicle>/<name>, its topics
// <vehicle>/<topic>, the shared ones once; and on the bus, in lockstep, a command to one vehicle
// that never reaches the other and a source that switches for one vehicle alone.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "devre/runtime/bus.h"
#include "devre/runtime/config.h"
#include "devre/runtime/scenario.h"
#include "lockstep_run.h"
#include "registry.h"

namespace devre {
namespace {

const std::filesystem::path kSource(DEVRE_SOURCE_DIR);

TEST(FleetTopics, AVehiclesTopicIsItsNameBeforeTheDeclaredOneAndSharedTopicsAreOne) {
  const std::string nav_state(topics::kNavState.info.name), sim_state(topics::kSimState.info.name);
  const TopicInfo nav = topics::of_vehicle(topics::kNavState.info, "alpha");
  EXPECT_EQ(nav.name, "alpha/" + nav_state);
  EXPECT_EQ(nav.type_name, topics::kNavState.info.type_name);
  EXPECT_EQ(nav.profile, topics::kNavState.info.profile);
  EXPECT_EQ(topics::of_vehicle(nav, "bravo").name, "alpha/" + nav_state) << "already a vehicle's";
  EXPECT_EQ(topics::of_vehicle(topics::kNavState.info, "").name, nav_state);
  for (const TopicInfo* shared : {&topics::kSimClock.info, &topics::kHealth.info, &topics::kLockstep.info,
                                  &topics::kSources.info, &topics::kFaults.info, &topics::kRecorderCommand.info}) {
    EXPECT_EQ(topics::of_vehicle(*shared, "alpha").name, shared->name);
  }
  // A name as a user types it.
  const auto named = topics::resolve("bravo/" + sim_state);
  ASSERT_TRUE(named.has_value());
  EXPECT_EQ(named->vehicle, "bravo");
  EXPECT_EQ(named->declared, topics::find(sim_state));
  EXPECT_EQ(named->info.name, "bravo/" + sim_state);
  EXPECT_EQ(topics::resolve(nav_state)->vehicle, "");
  // A vehicle named like a topic's first part is still unambiguous: one slash or two.
  EXPECT_EQ(topics::resolve("nav/" + nav_state)->vehicle, "nav");
  EXPECT_FALSE(topics::resolve("alpha/" + std::string(topics::kHealth.info.name)).has_value()) << "shared: no vehicle has its own";
  EXPECT_FALSE(topics::resolve("alpha/nav/nothing").has_value());
  EXPECT_FALSE(topics::resolve("Alpha/" + nav_state).has_value());
  const std::string local_map = "alpha/" + std::string(topics::kLocalMap.info.name);
  EXPECT_EQ(topics::declared_name(local_map), topics::kLocalMap.info.name);
  EXPECT_EQ(topics::find_named(local_map), topics::find_named(local_map)) << "one per name";
  // Every topic of a fleet of two: the declared ones, then each vehicle's own.
  std::size_t shared = 0;
  for (const auto& t : topics::all()) shared += t.shared ? 1 : 0;
  EXPECT_EQ(topics::of_fleet({"alpha", "bravo"}).size(), topics::all().size() + 2 * (topics::all().size() - shared));
}

TEST(FleetScenario, EachVehiclesInstancesAreQualifiedAndKeepTheirKindsAndStart) {
  const auto s = Scenario::load(kSource / "scenarios/fleet_dock.yaml", builtin_registry());
  ASSERT_EQ(s->vehicle_names(), (std::vector<std::string>{"alpha", "bravo"}));
  const ComponentConfig* nav = s->instance("bravo/navigation");
  ASSERT_NE(nav, nullptr);
  EXPECT_EQ(nav->kind, "navigation");
  EXPECT_EQ(nav->vehicle, "bravo");
  const ComponentConfig* compass = s->instance("alpha/compass2");
  ASSERT_NE(compass, nullptr);
  EXPECT_EQ(compass->kind, "compass");
  EXPECT_EQ(compass->role, Role::kSensor);
  EXPECT_EQ(s->instance("acoustic")->vehicle, "");
  EXPECT_EQ(s->instance("navigation"), nullptr) << "no vehicle-less navigation";
  const VehicleSpec* bravo = s->vehicle_spec("bravo");
  ASSERT_NE(bravo, nullptr);
  ASSERT_TRUE(bravo->start_position_m.has_value());
  EXPECT_EQ((*bravo->start_position_m)[0], -5.0);
  EXPECT_EQ((*bravo->start_position_m)[1], 40.0);
  ASSERT_TRUE(s->mission_of(*nav).has_value());
  EXPECT_EQ(s->mission_of(*nav)->file().filename(), "fleet_bravo.yaml");
  EXPECT_EQ(s->mission_of(*s->instance("alpha/execution"))->file().filename(), "fleet_alpha.yaml");
  EXPECT_EQ(output_dir_of(*s->instance("alpha/mapper"), "x"), "out/fleet_dock/alpha");
  // Different noise for the same sensor on two vehicles.
  EXPECT_NE(s->seed_for("alpha/compass1"), s->seed_for("bravo/compass1"));
}

class FleetFile : public ::testing::Test {
 protected:
  std::string error_of(const std::string& text) {
    const auto p = std::filesystem::temp_directory_path() / ("devre_fleet_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(p) << text;
    try {
      Scenario::load(p, builtin_registry());
      std::filesystem::remove(p);
      return "";
    } catch (const ConfigError& e) {
      std::filesystem::remove(p);
      return e.what();
    }
  }
};

TEST_F(FleetFile, BadVehiclesAreOneLineErrorsAtTheirKey) {
  const std::string head = "name: f\nmode: virtual\n";
  std::string e = error_of(head + "vehicles:\n  Alpha: {components: {clock: {}}}\n");
  EXPECT_NE(e.find(":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("not a valid vehicle name"), std::string::npos) << e;
  e = error_of(head + "vehicles:\n  alpha: {colour: red}\n");
  EXPECT_NE(e.find(":4:"), std::string::npos) << e;
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
  e = error_of(head + "vehicles:\n  alpha:\n    site: onboard\n    components: {clock: {}}\n"
                      "deploy: {sites: {sim: {host: localhost, components: []}}}\n");
  EXPECT_NE(e.find(":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown site 'onboard' (allowed: sim)"), std::string::npos) << e;
  e = error_of(head + "vehicles:\n  alpha:\n    site: onboard\n    components: {clock: {}}\n");
  EXPECT_NE(e.find(":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("no deploy.sites to put 'onboard' in"), std::string::npos) << e;
  e = error_of(head + "vehicles:\n  alpha:\n    start: {position_m: [0, 0]}\n    components: {clock: {}}\n");
  EXPECT_NE(e.find(":5:"), std::string::npos) << e;
  e = error_of(head + "components:\n  acoustic:\n    modems: {a: {vehicle: alpha}, s: {position_m: [0, 0, 0]}}\n");
  EXPECT_EQ(e, "") << "the acoustic section is the component's to check (devre check)";
}

TEST(FleetBus, ACommandToOneVehicleNeverReachesTheOtherAndItsSourceSwitchesAlone) {
  test::LockstepRun run("tests/data/scenarios/fleet_pair.yaml");
  Writer<actuators::ThrusterCommand> alpha_cmd;
  Writer<system::SourceSelection> sources;
  Reader<sim::AppliedThrusters> alpha_applied, bravo_applied;
  Reader<sim::State> alpha_state, bravo_state;
  double alpha_max_omega = 0.0, bravo_max_omega = 0.0;
  std::optional<sim::State> alpha_last, bravo_last;
  std::int64_t alpha_last_ns = -1, bravo_last_ns = -1;
  constexpr std::uint64_t kSwitchAt = 40;  // 2 s at 20 Hz
  run.probe(
      20.0,
      [&](Context& ctx) {
        alpha_cmd = ctx.bus().writer(topics::of_vehicle(topics::kThrusterCommand, "alpha"), ctx.identity());
        sources = ctx.bus().writer(topics::kSources, ctx.identity());
        alpha_applied = ctx.bus().reader(topics::of_vehicle(topics::kSimThrusters, "alpha"), 256);
        bravo_applied = ctx.bus().reader(topics::of_vehicle(topics::kSimThrusters, "bravo"), 256);
        alpha_state = ctx.bus().reader(topics::of_vehicle(topics::kSimState, "alpha"), 1024);
        bravo_state = ctx.bus().reader(topics::of_vehicle(topics::kSimState, "bravo"), 1024);
      },
      [&](Context& ctx, std::uint64_t k) {
        actuators::ThrusterCommand c;
        c.omega_radps({150.0, 150.0, 0.0, 0.0});  // ahead on both horizontal propellers
        alpha_cmd.write(c);
        if (k == kSwitchAt) {
          system::SourceSelection sel;
          sel.mode("custom");
          system::SourceEntry e;
          e.device_id("alpha/thrusters");
          e.mode(system::SOURCE_MODE_OFF);
          sel.entries().push_back(e);
          sources.write(sel);
        }
        for (const auto& a : alpha_applied.take()) {
          for (double w : a.omega_radps()) alpha_max_omega = std::max(alpha_max_omega, std::abs(w));
        }
        for (const auto& a : bravo_applied.take()) {
          for (double w : a.omega_radps()) bravo_max_omega = std::max(bravo_max_omega, std::abs(w));
        }
        for (auto& s : alpha_state.take()) {
          alpha_last_ns = s.header().stamp_ns();
          alpha_last = std::move(s);
        }
        for (auto& s : bravo_state.take()) {
          bravo_last_ns = s.header().stamp_ns();
          bravo_last = std::move(s);
        }
        (void)ctx;
      });
  ASSERT_TRUE(run.run(4.0));
  ASSERT_TRUE(alpha_last && bravo_last);
  EXPECT_GT(alpha_max_omega, 100.0) << "alpha's propellers took alpha's command";
  EXPECT_EQ(bravo_max_omega, 0.0) << "bravo's never saw it";
  EXPECT_GT(alpha_last->position_E_m().x(), 0.1) << "alpha went ahead";
  EXPECT_NEAR(bravo_last->position_E_m().x(), 0.0, 1e-6) << "bravo stayed where it started";
  EXPECT_NEAR(bravo_last->position_E_m().y(), 20.0, 1e-6);
  EXPECT_NEAR(bravo_last->orientation().yaw_rad(), M_PI / 2, 1e-6);
  // alpha's propellers off at 2 s: its simulated vehicle idles (no more state); bravo's goes on.
  EXPECT_LT(alpha_last_ns, s_to_ns(2.2));
  EXPECT_GT(bravo_last_ns, s_to_ns(3.8));
}

TEST(FleetWorld, EachSonarSeesTheOtherHullAndAHullStopsAtTheOther) {
  test::LockstepRun run("tests/data/scenarios/fleet_hulls.yaml");
  Writer<actuators::ThrusterCommand> alpha_cmd;
  Reader<sensors::SonarRange> alpha_sonar, bravo_sonar;
  Reader<sim::State> alpha_state, bravo_state;
  Reader<sim::Contact> alpha_contact;
  std::vector<double> alpha_ahead, bravo_ahead;  // the forward transducer's echoes in the first second
  std::vector<sim::Contact> contacts;
  std::optional<sim::State> a, b;
  double closest = 1e9;
  run.probe(
      50.0,
      [&](Context& ctx) {
        alpha_cmd = ctx.bus().writer(topics::of_vehicle(topics::kThrusterCommand, "alpha"), ctx.identity());
        alpha_sonar = ctx.bus().reader(topics::of_vehicle(topics::kSonar, "alpha"), 256);
        bravo_sonar = ctx.bus().reader(topics::of_vehicle(topics::kSonar, "bravo"), 256);
        alpha_state = ctx.bus().reader(topics::of_vehicle(topics::kSimState, "alpha"), 256);
        bravo_state = ctx.bus().reader(topics::of_vehicle(topics::kSimState, "bravo"), 256);
        alpha_contact = ctx.bus().reader(topics::of_vehicle(topics::kSimContact, "alpha"), 16);
      },
      [&](Context& ctx, std::uint64_t k) {
        const bool first_second = ctx.now_ns() < s_to_ns(1.0);
        if (!first_second) {  // then alpha ahead on both horizontal propellers
          actuators::ThrusterCommand c;
          c.omega_radps({150.0, 150.0, 0.0, 0.0});
          alpha_cmd.write(c);
        }
        const auto ahead = [](Reader<sensors::SonarRange>& r, std::vector<double>& out, bool keep) {
          for (const auto& m : r.take()) {
            if (keep && m.transducer() == 0 && m.status() == sensors::RANGE_ECHO) out.push_back(m.range_m());
          }
        };
        ahead(alpha_sonar, alpha_ahead, first_second);
        ahead(bravo_sonar, bravo_ahead, first_second);
        for (auto& s : alpha_state.take()) a = std::move(s);
        for (auto& s : bravo_state.take()) b = std::move(s);
        for (auto& c : alpha_contact.take()) contacts.push_back(std::move(c));
        if (a && b) {
          closest = std::min(closest, std::hypot(a->position_E_m().x() - b->position_E_m().x(),
                                                 a->position_E_m().y() - b->position_E_m().y()));
        }
        (void)k;
      });
  ASSERT_TRUE(run.run(20.0));
  std::printf("forward echoes: alpha %zu (first %.3f m), bravo %zu (first %.3f m); %zu contacts, closest %.3f m\n",
              alpha_ahead.size(), alpha_ahead.empty() ? 0.0 : alpha_ahead[0], bravo_ahead.size(),
              bravo_ahead.empty() ? 0.0 : bravo_ahead[0], contacts.size(), closest);
  // Bow to bow 6 m apart: the other's bow 6 - 0.65 m from each centre, the forward transducer
  // 0.65 m ahead of it: 4.70 m plus Table 1's noise (sigma 0.057 m): each reading within 4 sigma,
  // their mean within 4 sigma / sqrt(n).
  for (const auto* echoes : {&alpha_ahead, &bravo_ahead}) {
    ASSERT_GE(echoes->size(), 5u);
    double sum = 0.0;
    for (const double r : *echoes) {
      EXPECT_NEAR(r, 4.70, 4 * 0.057);
      sum += r;
    }
    EXPECT_NEAR(sum / static_cast<double>(echoes->size()), 4.70, 4 * 0.057 / std::sqrt(static_cast<double>(echoes->size())));
  }
  // alpha met bravo's hull: a contact, and it stopped there (bow to bow at 1.3 m, less at most
  // one integration step's advance).
  ASSERT_EQ(contacts.size(), 1u) << "one contact: alpha met bravo's hull and stayed there";
  EXPECT_EQ(contacts.front().surface(), "hull of bravo");
  EXPECT_GT(closest, 1.3 - 0.05);
  EXPECT_LT(closest, 1.5) << "it was pushing into bravo when it stopped";
}

}  // namespace
}  // namespace devre
