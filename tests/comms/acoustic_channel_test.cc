// The acoustic channel's model against its own definition: the delay is range / c plus the air
// time, to the nanosecond; nothing arrives beyond the range; random losses match the model's
// probability within the sample's tolerance; two receptions that overlap at one receiver are both
// lost, and so is one that arrives while the receiver transmits; the same seed repeats a run.

#include <gtest/gtest.h>

#include <cmath>

#include "comms/acoustic_channel.h"
#include "comms/position_report.h"

namespace devre::comms_core {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

// Every delivery up to `until_ns`, advancing in 10 ms ticks as a 100 Hz node would.
std::vector<Delivery> run_until(AcousticChannel& channel, std::int64_t from_ns, std::int64_t until_ns) {
  std::vector<Delivery> out;
  for (std::int64_t t = from_ns; t <= until_ns; t += 10'000'000) {
    for (auto& d : channel.advance(t)) out.push_back(std::move(d));
  }
  return out;
}

ModemParams lossless() {
  ModemParams p;
  p.loss_near = 0.0;
  p.loss_far = 0.0;
  return p;
}

TEST(AcousticChannel, APacketArrivesAfterRangeOverSoundSpeedPlusItsAirTime) {
  AcousticChannel channel(lossless(), 1);
  const int a = channel.add_modem("a", {0.0, 0.0, 5.0});
  const int b = channel.add_modem("b", {900.0, 1200.0, 5.0});  // 1500 m: 1 s
  ASSERT_EQ(channel.send(a, b, std::vector<std::uint8_t>(16, 7), 2 * kSecond), AcousticChannel::Sent::kSent);
  const std::int64_t air_ns = 16 * 8 * kSecond / 1000;  // 128 ms at 1000 bit/s
  EXPECT_EQ(channel.params().air_time_ns(16), air_ns);
  // Not a nanosecond early.
  const std::int64_t due = 2 * kSecond + kSecond + air_ns;
  EXPECT_TRUE(channel.advance(due - 1).empty());
  const auto got = channel.advance(due);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].from, a);
  EXPECT_EQ(got[0].to, b);
  EXPECT_EQ(got[0].sent_ns, 2 * kSecond);
  EXPECT_EQ(got[0].received_ns, due);
  EXPECT_DOUBLE_EQ(got[0].range_m, 1500.0);
  EXPECT_EQ(got[0].payload, std::vector<std::uint8_t>(16, 7));
  EXPECT_EQ(channel.counters().delivered, 1u);
}

TEST(AcousticChannel, NothingArrivesBeyondTheRange) {
  AcousticChannel channel(lossless(), 1);
  const int a = channel.add_modem("a");
  const int b = channel.add_modem("b", {3600.0, 0.0, 0.0});
  ASSERT_EQ(channel.send(a, b, {1, 2, 3}, 0), AcousticChannel::Sent::kSent);
  EXPECT_TRUE(run_until(channel, 0, 10 * kSecond).empty());
  EXPECT_EQ(channel.counters().out_of_range, 1u);
  EXPECT_EQ(channel.params().loss_at(3600.0), 1.0);
}

TEST(AcousticChannel, LossGrowsWithRangeAsTheModelSays) {
  const ModemParams p;  // the defaults: 1% within 500 m, 50% at 3500 m, quadratic between
  EXPECT_DOUBLE_EQ(p.loss_at(100.0), 0.01);
  EXPECT_DOUBLE_EQ(p.loss_at(3500.0), 0.5);
  EXPECT_DOUBLE_EQ(p.loss_at(2000.0), 0.01 + 0.49 * 0.25);
  // The delivered fraction at three ranges, against 1 - p within four standard errors.
  for (const double range : {300.0, 2000.0, 3400.0}) {
    AcousticChannel channel(p, 42);
    const int a = channel.add_modem("a");
    const int b = channel.add_modem("b", {range, 0.0, 0.0});
    constexpr int kN = 4000;
    for (int i = 0; i < kN; ++i) {
      const std::int64_t t = static_cast<std::int64_t>(i) * 5 * kSecond;  // never two in the water at once
      ASSERT_EQ(channel.send(a, b, {static_cast<std::uint8_t>(i)}, t), AcousticChannel::Sent::kSent);
      channel.advance(t + 4 * kSecond);
    }
    const double loss = p.loss_at(range);
    const double delivered = static_cast<double>(channel.counters().delivered) / kN;
    const double tolerance = 4.0 * std::sqrt(loss * (1.0 - loss) / kN);
    EXPECT_NEAR(delivered, 1.0 - loss, tolerance) << "at " << range << " m";
    EXPECT_EQ(channel.counters().delivered + channel.counters().lost, static_cast<std::uint64_t>(kN));
    EXPECT_EQ(channel.counters().collided, 0u);
  }
}

TEST(AcousticChannel, TwoPacketsOverlappingAtAReceiverAreBothLost) {
  AcousticChannel channel(lossless(), 1);
  const int a = channel.add_modem("a", {-750.0, 0.0, 0.0});
  const int b = channel.add_modem("b");
  const int c = channel.add_modem("c", {0.0, 750.0, 0.0});
  // At once, from the same distance: the same 0.5 s + 64 ms at b.
  ASSERT_EQ(channel.send(a, b, std::vector<std::uint8_t>(8, 1), 0), AcousticChannel::Sent::kSent);
  ASSERT_EQ(channel.send(c, b, std::vector<std::uint8_t>(8, 2), 0), AcousticChannel::Sent::kSent);
  EXPECT_TRUE(run_until(channel, 0, 5 * kSecond).empty());
  EXPECT_EQ(channel.counters().collided, 2u);
  // One air time apart, they pass (half-open: the second begins as the first ends).
  const std::int64_t t0 = 10 * kSecond, air_ns = channel.params().air_time_ns(8);
  ASSERT_EQ(channel.send(a, b, std::vector<std::uint8_t>(8, 1), t0), AcousticChannel::Sent::kSent);
  ASSERT_EQ(channel.send(c, b, std::vector<std::uint8_t>(8, 2), t0 + air_ns), AcousticChannel::Sent::kSent);
  const auto got = run_until(channel, t0, t0 + 5 * kSecond);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].from, a);
  EXPECT_EQ(got[1].from, c);
  // A packet for someone else still drowns one for b: a to c passes b as c's reply to b arrives.
  channel.move(c, {750.0, 0.0, 0.0});
  const std::int64_t t1 = 20 * kSecond;
  ASSERT_EQ(channel.send(a, c, std::vector<std::uint8_t>(8, 3), t1), AcousticChannel::Sent::kSent);
  ASSERT_EQ(channel.send(c, b, std::vector<std::uint8_t>(8, 4), t1), AcousticChannel::Sent::kSent);
  const auto third = run_until(channel, t1, t1 + 5 * kSecond);
  ASSERT_EQ(third.size(), 1u) << "c's packet drowned at b in a's, which passed b on its way to c";
  EXPECT_EQ(third[0].from, a);
  EXPECT_EQ(third[0].to, c);
  EXPECT_EQ(channel.counters().collided, 3u);
  EXPECT_EQ(channel.counters().half_duplex, 0u);
}

TEST(AcousticChannel, AModemThatTransmitsHearsNothingAndCannotSendTwiceAtOnce) {
  AcousticChannel channel(lossless(), 1);
  const int a = channel.add_modem("a");
  const int b = channel.add_modem("b", {1500.0, 0.0, 0.0});  // 1 s away
  // b starts a 64-byte packet (512 ms) just as a's arrives: a's is lost to b.
  ASSERT_EQ(channel.send(a, b, std::vector<std::uint8_t>(8, 1), 0), AcousticChannel::Sent::kSent);
  ASSERT_EQ(channel.send(b, a, std::vector<std::uint8_t>(64, 2), kSecond - 1'000'000), AcousticChannel::Sent::kSent);
  EXPECT_TRUE(channel.transmitting(b, kSecond));
  EXPECT_EQ(channel.send(b, a, {3}, kSecond), AcousticChannel::Sent::kBusy);
  const auto got = run_until(channel, 0, 5 * kSecond);
  ASSERT_EQ(got.size(), 1u) << "b's packet still reaches a";
  EXPECT_EQ(got[0].from, b);
  EXPECT_EQ(channel.counters().half_duplex, 1u);
  EXPECT_EQ(channel.send(a, b, std::vector<std::uint8_t>(65, 0), 6 * kSecond), AcousticChannel::Sent::kTooLong);
  EXPECT_EQ(channel.send(a, 7, {1}, 6 * kSecond), AcousticChannel::Sent::kNoSuchModem);
}

TEST(AcousticChannel, ABroadcastReachesEveryModemInRange) {
  AcousticChannel channel(lossless(), 1);
  const int surface = channel.add_modem("surface");
  channel.add_modem("near", {300.0, 0.0, 10.0});
  channel.add_modem("far", {0.0, 3000.0, 20.0});
  channel.add_modem("gone", {5000.0, 0.0, 0.0});
  ASSERT_EQ(channel.send(surface, kBroadcast, {9}, 0), AcousticChannel::Sent::kSent);
  const auto got = run_until(channel, 0, 5 * kSecond);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(channel.name(got[0].to), "near");  // in the order of arrival
  EXPECT_EQ(channel.name(got[1].to), "far");
  EXPECT_EQ(channel.counters().out_of_range, 1u);
}

TEST(AcousticChannel, TheSameSeedRepeatsARun) {
  auto run = [](std::uint64_t seed) {
    AcousticChannel channel(ModemParams{}, seed);
    const int a = channel.add_modem("a");
    const int b = channel.add_modem("b", {3000.0, 0.0, 0.0});
    std::vector<std::int64_t> arrivals;
    for (int i = 0; i < 200; ++i) {
      channel.send(a, b, {1}, static_cast<std::int64_t>(i) * 3 * kSecond);
      for (const auto& d : channel.advance(static_cast<std::int64_t>(i) * 3 * kSecond + 2 * kSecond)) arrivals.push_back(d.sent_ns);
    }
    return arrivals;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(AcousticChannel, AModemSectionIsCheckedWithItsFileAndKey) {
  const auto ok = ConfigNode::load_string("modem: {range_m: 1000, bit_rate_bps: 80, max_packet_bytes: 32}\n", "s.yaml");
  const ModemParams p = read_modem(ok.child("modem"));
  EXPECT_EQ(p.range_m, 1000.0);
  EXPECT_EQ(p.air_time_ns(32), 32 * 8 * kSecond / 80);
  const auto bad = ConfigNode::load_string("modem:\n  range_m: 1000\n  near_m: 2000\n", "s.yaml");
  try {
    read_modem(bad.child("modem"));
    FAIL() << "near_m beyond range_m was taken";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("near_m"), std::string::npos) << e.what();
  }
  const auto typo = ConfigNode::load_string("modem: {rnage_m: 1000}\n", "s.yaml");
  EXPECT_THROW(read_modem(typo.child("modem")), ConfigError);
}

}  // namespace
TEST(PositionReport, ItsTextRoundTripsToTheCentimetreAndAnythingElseIsNoFix) {
  const std::vector<std::uint8_t> bytes = encode(PositionReport{35.124, -10.2, 3.0});
  EXPECT_EQ(std::string(bytes.begin(), bytes.end()), "POS 35.12 -10.20 3.00");
  EXPECT_LE(bytes.size(), 40u);
  const auto back = decode_position(bytes);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->x_m, 35.12, 1e-9);
  EXPECT_NEAR(back->y_m, -10.20, 1e-9);
  EXPECT_NEAR(back->depth_m, 3.0, 1e-9);
  for (const std::string bad : {"alpha at rendezvous", "POS 1 2", "POS 1 2 3 4", "POS a b c", "POS 1 2 nan", ""}) {
    EXPECT_FALSE(decode_position({bad.begin(), bad.end()}).has_value()) << bad;
  }
  EXPECT_EQ(payload_text({'h', 'i', 0, 200}), "hi??");
}

}  // namespace devre::comms_core
