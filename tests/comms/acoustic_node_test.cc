// The acoustic component on the bus, in lockstep: a packet handed to the vehicle's modem reaches
// the surface station's after range / c plus its air time, stamped with that arrival, within one
// of the channel's steps; the vehicle's modem follows sim/state; a packet the channel cannot take
// is rejected and counted, and the component goes on.

#include <gtest/gtest.h>

#include "lockstep_run.h"

namespace devre {
namespace {

constexpr std::int64_t kMs = 1'000'000;

comms::AcousticPacket packet(const std::string& from, const std::string& to, std::size_t bytes) {
  comms::AcousticPacket p;
  p.from_modem(from);
  p.to_modem(to);
  p.payload(std::vector<std::uint8_t>(bytes, 0x5a));
  return p;
}

sim::State at(double x, double y, double z) {
  sim::State s;
  s.position_E_m().x(x);
  s.position_E_m().y(y);
  s.position_E_m().z(z);
  return s;
}

TEST(AcousticNode, APacketArrivesAfterTheWaterAndItsAirTimeAndFollowsTheVehicle) {
  test::LockstepRun run("tests/data/scenarios/acoustic_pair.yaml");
  Writer<sim::State> state;
  Writer<comms::AcousticPacket> tx;
  Reader<comms::AcousticReception> rx;
  std::vector<comms::AcousticReception> got;
  std::vector<std::int64_t> seen_ns;  // the probe's step that took each
  run.probe(
      100.0,
      [&](Context& ctx) {
        state = ctx.bus().writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"});
        tx = ctx.bus().writer(topics::kAcousticTx, {common::SOURCE_REAL, "probe"});
        rx = ctx.bus().reader(topics::kAcousticRx, 64);
      },
      [&](Context& ctx, std::uint64_t k) {
        // 1500 m from the station until t = 2 s, then 3000 m.
        auto s = k < 200 ? at(900.0, 1200.0, 0.0) : at(1800.0, 2400.0, 0.0);
        state.write(s);
        if (k == 10) {
          auto p = packet("garbi", "surface", 16);  // 128 ms at 1000 bit/s
          tx.write(p);
        }
        if (k == 11) {
          auto unknown = packet("nobody", "surface", 4);
          tx.write(unknown);
          auto big = packet("garbi", "surface", 65);
          tx.write(big);
        }
        if (k == 250) {
          auto p = packet("surface", "garbi", 8);  // 64 ms
          tx.write(p);
          auto again = packet("surface", "garbi", 8);  // while it sends: refused
          tx.write(again);
        }
        for (auto& r : rx.take()) {
          got.push_back(std::move(r));
          seen_ns.push_back(ctx.now_ns());
        }
      });
  ASSERT_TRUE(run.run(6.0));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].from_modem(), "garbi");
  EXPECT_EQ(got[0].to_modem(), "surface");
  EXPECT_EQ(got[0].sent_ns(), 100 * kMs);
  EXPECT_EQ(got[0].header().stamp_ns(), 100 * kMs + 1000 * kMs + 128 * kMs) << "sent + 1500 m / 1500 m/s + air time";
  EXPECT_DOUBLE_EQ(got[0].range_m(), 1500.0);
  EXPECT_EQ(got[0].payload(), std::vector<std::uint8_t>(16, 0x5a));
  // Written at the channel's first step after the arrival (10 ms), taken at the probe's next.
  EXPECT_LE(seen_ns[0] - got[0].header().stamp_ns(), 20 * kMs);
  // The vehicle moved to 3000 m: 2 s of water.
  EXPECT_EQ(got[1].from_modem(), "surface");
  EXPECT_EQ(got[1].sent_ns(), 2500 * kMs);
  EXPECT_EQ(got[1].header().stamp_ns(), 2500 * kMs + 2000 * kMs + 64 * kMs);
  EXPECT_DOUBLE_EQ(got[1].range_m(), 3000.0);
  const HealthBook& health = run.health("acoustic");
  EXPECT_EQ(health.rejected(), 3u) << "an unknown modem, a packet too long, one while its modem sends";
}

}  // namespace
}  // namespace devre
