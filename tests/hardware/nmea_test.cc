// The hardware bridge's wire formats and links, without DDS: NMEA 0183 sentences (checksum,
// framing, the decoders of each device), DEVRE's thruster frames, the `driver:` section, and the
// DeviceLink over real pseudo-terminals and UDP sockets: every line counted exactly once, a
// device that disappears reported and reconnected.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "eventually.h"
#include "hardware/driver.h"
#include "hardware/link.h"
#include "hardware/nmea.h"

namespace devre::hardware {
namespace {

using test::eventually;

TEST(Nmea, ChecksumIsTheXorBetweenDollarAndStar) {
  // Figures computed independently (Python) for these bodies.
  EXPECT_EQ(checksum("HEHDT,274.07,T"), 0x19);
  EXPECT_EQ(checksum("VWVHW,,T,,M,3.5,N,6.5,K"), 0x51);
  EXPECT_EQ(make_sentence("YXXDR,P,1.31500,B,DEPTH"), "$YXXDR,P,1.31500,B,DEPTH*38\r\n");
}

TEST(Nmea, ParsesAValidSentenceIntoTalkerTypeAndFields) {
  const Parsed p = parse_sentence("$HEHDT,274.07,T*19\r\n");
  ASSERT_EQ(p.status, LineStatus::kGood) << p.why;
  EXPECT_EQ(p.sentence.talker, "HE");
  EXPECT_EQ(p.sentence.type, "HDT");
  ASSERT_EQ(p.sentence.fields.size(), 2u);
  EXPECT_EQ(p.sentence.fields[0], "274.07");
  const Parsed lower = parse_sentence("$HEHDT,274.07,T*19");  // no CR LF, as a framer hands it
  EXPECT_EQ(lower.status, LineStatus::kGood);
  const Parsed prop = parse_sentence("$PDVRTS,7,2,1.5,-2.0,W*42");
  ASSERT_EQ(prop.status, LineStatus::kGood) << prop.why;
  EXPECT_EQ(prop.sentence.talker, "P");
  EXPECT_EQ(prop.sentence.type, "DVRTS");
}

TEST(Nmea, EveryKindOfBadLineHasItsOwnStatus) {
  EXPECT_EQ(parse_sentence("$HEHDT,274.07,T*18").status, LineStatus::kBadChecksum);
  EXPECT_EQ(parse_sentence("$HEHDT,274.07,T").status, LineStatus::kNoChecksum);
  EXPECT_EQ(parse_sentence("$HEHDT,274.07,T*1").status, LineStatus::kMalformed) << "one hex digit";
  EXPECT_EQ(parse_sentence("$HEHDT,274.07,T*XY").status, LineStatus::kMalformed);
  EXPECT_EQ(parse_sentence("HEHDT,274.07,T*19").status, LineStatus::kMalformed) << "no $";
  EXPECT_EQ(parse_sentence("").status, LineStatus::kMalformed);
  EXPECT_EQ(parse_sentence("$").status, LineStatus::kNoChecksum);
  EXPECT_EQ(parse_sentence("$*00").status, LineStatus::kMalformed) << "no address";
  EXPECT_EQ(parse_sentence(make_sentence("HEHD,1,T")).status, LineStatus::kMalformed) << "4-character address";
  EXPECT_EQ(parse_sentence(make_sentence("hehdt,1,T")).status, LineStatus::kMalformed) << "lower case";
  std::string binary = "$HEHDT,27\x01" "4.07,T*19";
  EXPECT_EQ(parse_sentence(binary).status, LineStatus::kMalformed);
  EXPECT_EQ(parse_sentence("$HEHDT," + std::string(90, '1') + ",T*00").status, LineStatus::kOverlong);
  // 82 characters with CR LF is the longest a sentence may be: '$', 76 of body, "*HH", CR LF.
  const std::string longest = "HEHDT," + std::string(68, '1') + ",T";
  ASSERT_EQ(make_sentence(longest).size(), 82u);
  EXPECT_EQ(parse_sentence(make_sentence(longest)).status, LineStatus::kGood);
  EXPECT_EQ(parse_sentence(make_sentence(longest + "1")).status, LineStatus::kOverlong);
}

TEST(Nmea, NumbersAreStrict) {
  EXPECT_EQ(parse_number("12.5"), 12.5);
  EXPECT_EQ(parse_number("-0.25"), -0.25);
  EXPECT_FALSE(parse_number(""));
  EXPECT_FALSE(parse_number("12.5x"));
  EXPECT_FALSE(parse_number("nan"));
  EXPECT_FALSE(parse_number("inf"));
  EXPECT_FALSE(parse_number("1e999"));
  EXPECT_FALSE(parse_number(" 1"));
}

Sentence sentence(const std::string& body) {
  const Parsed p = parse_sentence(make_sentence(body));
  EXPECT_EQ(p.status, LineStatus::kGood) << body << ": " << p.why;
  return p.sentence;
}

TEST(Nmea, HeadingFromHdtAndFromHdgWithDeviationAndVariation) {
  const Reading t = decode_heading_deg(sentence("HEHDT,274.07,T"), "HDT");
  ASSERT_EQ(t.status, LineStatus::kGood);
  EXPECT_DOUBLE_EQ(t.value, 274.07);
  // Magnetic sensor heading 98.3, deviation 0, variation 12.6 W: true = 85.7.
  const Reading g = decode_heading_deg(sentence("HCHDG,98.3,0.0,E,12.6,W"), "HDG");
  ASSERT_EQ(g.status, LineStatus::kGood);
  EXPECT_NEAR(g.value, 85.7, 1e-9);
  const Reading wrap = decode_heading_deg(sentence("HCHDG,359.0,2.0,E,,"), "HDG");
  ASSERT_EQ(wrap.status, LineStatus::kGood) << wrap.why;
  EXPECT_NEAR(wrap.value, 1.0, 1e-9);
  EXPECT_EQ(decode_heading_deg(sentence("HEHDT,274.07,T"), "HDG").status, LineStatus::kDropped) << "the other one";
  EXPECT_EQ(decode_heading_deg(sentence("GPGGA,1,2"), "HDT").status, LineStatus::kDropped);
  EXPECT_EQ(decode_heading_deg(sentence("HEHDT,,T"), "HDT").status, LineStatus::kMalformed);
  EXPECT_EQ(decode_heading_deg(sentence("HEHDT,12,M"), "HDT").status, LineStatus::kMalformed);
  EXPECT_EQ(decode_heading_deg(sentence("HCHDG,98.3,1.0,X,,"), "HDG").status, LineStatus::kMalformed);
  EXPECT_EQ(decode_heading_deg(sentence("HEHDT,9999,T"), "HDT").status, LineStatus::kMalformed);
}

TEST(Nmea, WaterSpeedFromKnotsElseKilometresPerHour) {
  const Reading kn = decode_water_speed_mps(sentence("VWVHW,,T,,M,3.5,N,6.5,K"));
  ASSERT_EQ(kn.status, LineStatus::kGood);
  EXPECT_NEAR(kn.value, 3.5 * 1852.0 / 3600.0, 1e-12);
  const Reading kmh = decode_water_speed_mps(sentence("VWVHW,,T,,M,,N,7.2,K"));
  ASSERT_EQ(kmh.status, LineStatus::kGood);
  EXPECT_NEAR(kmh.value, 2.0, 1e-12);
  EXPECT_EQ(decode_water_speed_mps(sentence("VWVHW,,T,,M,,N,,K")).status, LineStatus::kMalformed);
  EXPECT_EQ(decode_water_speed_mps(sentence("VWVHW,1,T")).status, LineStatus::kMalformed);
  EXPECT_EQ(decode_water_speed_mps(sentence("HEHDT,1,T")).status, LineStatus::kDropped);
}

TEST(Nmea, PressureOfTheNamedTransducerInBarOrPascal) {
  const Reading bar = decode_pressure_bar(sentence("YXXDR,P,1.31500,B,DEPTH"), "DEPTH");
  ASSERT_EQ(bar.status, LineStatus::kGood);
  EXPECT_DOUBLE_EQ(bar.value, 1.315);
  // Several quadruplets; the pressure in pascal.
  const Reading pa = decode_pressure_bar(sentence("YXXDR,C,12.5,C,TEMP,P,131500,P,DEPTH"), "DEPTH");
  ASSERT_EQ(pa.status, LineStatus::kGood) << pa.why;
  EXPECT_DOUBLE_EQ(pa.value, 1.315);
  EXPECT_EQ(decode_pressure_bar(sentence("YXXDR,P,1.3,B,DEPTH"), "BOTTLE").status, LineStatus::kDropped);
  EXPECT_EQ(decode_pressure_bar(sentence("YXXDR,C,1.3,C,DEPTH"), "DEPTH").status, LineStatus::kMalformed);
  EXPECT_EQ(decode_pressure_bar(sentence("YXXDR,P,1.3,X,DEPTH"), "DEPTH").status, LineStatus::kMalformed);
  EXPECT_EQ(decode_pressure_bar(sentence("YXXDR,P,1.3,B"), "DEPTH").status, LineStatus::kMalformed);
  EXPECT_EQ(decode_pressure_bar(sentence("YXXDR,P,-1,B,DEPTH"), "DEPTH").status, LineStatus::kMalformed);
}

TEST(Nmea, TheLeakDetectorsSwitchOfTheNamedTransducer) {
  const Reading dry = decode_switch(sentence("YXXDR,C,12.5,C,TEMP,S,0,,LEAK"), "LEAK");
  ASSERT_EQ(dry.status, LineStatus::kGood) << dry.why;
  EXPECT_EQ(dry.value, 0.0);
  EXPECT_EQ(decode_switch(sentence("YXXDR,S,1,,LEAK"), "LEAK").value, 1.0);
  EXPECT_EQ(decode_switch(sentence("YXXDR,S,1,,LEAK"), "BILGE").status, LineStatus::kDropped);
  EXPECT_EQ(decode_switch(sentence("YXXDR,P,1,B,LEAK"), "LEAK").why, "XDR LEAK: not a switch (S)");
  EXPECT_EQ(decode_switch(sentence("YXXDR,S,2,,LEAK"), "LEAK").why, "XDR LEAK: switch value not 0 or 1");
  EXPECT_EQ(decode_switch(sentence("YXXDR,S,1,LEAK"), "LEAK").status, LineStatus::kMalformed) << "not in fours";
}

TEST(ThrusterFrames, CommandAndStatusRoundTrip) {
  ThrusterFrame f;
  f.seq = 65543;  // wraps to 7
  f.omega_radps = {10.0, -20.54, 0.0, 0.0, 300.0};
  const std::string wire = make_thruster_command(f);
  EXPECT_EQ(wire, "$PDVRTC,7,5,10.0,-20.5,0.0,0.0,300.0*2F\r\n");
  const ThrusterReading r = decode_thruster_command(parse_sentence(wire).sentence);
  ASSERT_EQ(r.status, LineStatus::kGood) << r.why;
  EXPECT_EQ(r.frame.seq, 7u);
  ASSERT_EQ(r.frame.omega_radps.size(), 5u);
  EXPECT_DOUBLE_EQ(r.frame.omega_radps[1], -20.5);
  ThrusterFrame st;
  st.seq = 7;
  st.omega_radps = {1.5, -2.0};
  st.watchdog_stopped = true;
  EXPECT_EQ(make_thruster_status(st), "$PDVRTS,7,2,1.5,-2.0,W*42\r\n");
  const ThrusterReading s = decode_thruster_status(parse_sentence(make_thruster_status(st)).sentence);
  ASSERT_EQ(s.status, LineStatus::kGood) << s.why;
  EXPECT_TRUE(s.frame.watchdog_stopped);
  EXPECT_EQ(decode_thruster_status(parse_sentence(wire).sentence).status, LineStatus::kDropped) << "a command";
}

TEST(ThrusterFrames, BadFramesAreMalformedAndBadCommandsAreRefused) {
  for (const char* body : {"PDVRTC,1,2,1.0", "PDVRTC,1,2,1.0,2.0,3.0", "PDVRTC,1,0", "PDVRTC,1,7,1,1,1,1,1,1,1",
                           "PDVRTC,-1,1,1.0", "PDVRTC,70000,1,1.0", "PDVRTC,1.5,1,1.0", "PDVRTC,1,1,x", "PDVRTC"}) {
    EXPECT_EQ(decode_thruster_command(sentence(body)).status, LineStatus::kMalformed) << body;
  }
  EXPECT_EQ(decode_thruster_status(sentence("PDVRTS,1,1,1.0,Q")).status, LineStatus::kMalformed);
  ThrusterFrame seven;
  seven.omega_radps.assign(7, 1.0);
  EXPECT_THROW(make_thruster_command(seven), std::invalid_argument);
  ThrusterFrame nan;
  nan.omega_radps = {std::nan("")};
  EXPECT_THROW(make_thruster_command(nan), std::invalid_argument);
  ThrusterFrame big;
  big.omega_radps = {1e9, -1e9, 1.0, 2.0, 3.0, 4.0};
  const std::string wire = make_thruster_command(big);
  EXPECT_LE(wire.size(), kMaxSentenceChars) << wire;
  EXPECT_EQ(parse_sentence(wire).status, LineStatus::kGood);
}

// A byte stream with one of each kind of line; what a framer and the parser make of it.
struct Mixed {
  std::string bytes;
  std::uint64_t good = 0, bad_checksum = 0, malformed = 0, dropped = 0;
};

Mixed mixed_stream() {
  Mixed m;
  auto add = [&](const std::string& s, std::uint64_t Mixed::*counter) {
    m.bytes += s;
    ++(m.*counter);
  };
  add(make_sentence("HEHDT,10.0,T"), &Mixed::good);
  add("$HEHDT,11.0,T*00\r\n", &Mixed::bad_checksum);
  add("$HEHDT,12.0,T\r\n", &Mixed::malformed);                     // no checksum
  add("$HEHDT,13.", &Mixed::malformed);                            // cut short by the next '$'
  add(make_sentence("HEHDT,14.0,T"), &Mixed::good);
  add("$HEHDT," + std::string(200, '7') + "*00\r\n", &Mixed::malformed);  // overlong
  add(make_sentence("HEHDT,15.0,T"), &Mixed::good);
  std::string garbage;
  std::mt19937 rng(7);
  for (int i = 0; i < 40; ++i) {
    char c = static_cast<char>(rng() % 256);
    if (c == '$' || c == '\n') c = 0x01;
    garbage.push_back(c);
  }
  add(garbage + "\n", &Mixed::malformed);                          // binary garbage
  add(make_sentence("HEHDT,,T"), &Mixed::malformed);               // a bad field
  add(make_sentence("HCHDG,1.0,,,,"), &Mixed::dropped);            // valid, another sentence
  add(make_sentence("HEHDT,16.0,T"), &Mixed::good);
  return m;
}

TEST(LineFramer, CutsLinesResynchronisesOnDollarAndBoundsLength) {
  LineFramer f;
  const Mixed m = mixed_stream();
  std::vector<LineFramer::Line> lines;
  // Byte by byte: framing must not depend on how reads split the stream.
  for (const char c : m.bytes) {
    for (auto& l : f.feed(std::string_view(&c, 1))) lines.push_back(l);
  }
  EXPECT_EQ(lines.size(), m.good + m.bad_checksum + m.malformed + m.dropped);
  int overlong = 0;
  for (const auto& l : lines) overlong += l.overlong ? 1 : 0;
  EXPECT_EQ(overlong, 1);
  for (const auto& l : lines) EXPECT_LE(l.text.size(), kMaxSentenceChars);
}

std::filesystem::path tmp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("devre-hw-" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(d);
  return d;
}

std::uint64_t total(const LinkCounts& c) { return c.good + c.bad_checksum + c.malformed + c.dropped; }

TEST(DeviceLink, OverAPseudoTerminalCountsEveryLineOnce) {
  const auto port = (tmp_dir("count") / "compass").string();
  Pty pty(port);
  std::vector<double> headings;
  std::mutex mutex;
  DriverConfig cfg;
  cfg.sentence = "HDT";
  DeviceLink link({port, 4800, 0.05}, sensor_decoder(DeviceKind::kCompass, cfg, [&](double v) {
                    std::lock_guard<std::mutex> lock(mutex);
                    headings.push_back(v);
                  }));
  link.start();
  ASSERT_TRUE(eventually([&] { return link.counts().connected; }));
  const Mixed m = mixed_stream();
  ASSERT_TRUE(pty.write(m.bytes));
  const std::uint64_t expected = m.good + m.bad_checksum + m.malformed + m.dropped;
  ASSERT_TRUE(eventually([&] { return total(link.counts()) >= expected; })) << total(link.counts());
  const LinkCounts c = link.counts();
  EXPECT_EQ(c.good, m.good);
  EXPECT_EQ(c.bad_checksum, m.bad_checksum);
  EXPECT_EQ(c.malformed, m.malformed);
  EXPECT_EQ(c.dropped, m.dropped);
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(headings, (std::vector<double>{10.0, 14.0, 15.0, 16.0}));
}

TEST(DeviceLink, ReportsACablePulledAndReconnectsWhenItIsBack) {
  const auto port = (tmp_dir("replug") / "depth").string();
  auto pty = std::make_unique<Pty>(port);
  std::atomic<int> readings{0};
  DriverConfig cfg;
  cfg.transducer = "DEPTH";
  std::atomic<int> downs{0};
  DeviceLink link({port, 9600, 0.1}, sensor_decoder(DeviceKind::kDepth, cfg, [&](double) { ++readings; }),
                  [&](bool up, const std::string&) { downs += up ? 0 : 1; });
  link.start();
  ASSERT_TRUE(eventually([&] { return link.counts().connected; }));
  ASSERT_TRUE(pty->write(make_sentence("YXXDR,P,1.1,B,DEPTH")));
  ASSERT_TRUE(eventually([&] { return readings.load() == 1; }));
  const auto pulled = std::chrono::steady_clock::now();
  pty.reset();  // the cable: the device side closes, the path disappears
  ASSERT_TRUE(eventually([&] { return !link.counts().connected; }, std::chrono::seconds(2)));
  EXPECT_LT(std::chrono::steady_clock::now() - pulled, std::chrono::seconds(1)) << "the loss is seen within a second";
  EXPECT_EQ(link.counts().disconnects, 1u);
  // The link tells its owner after it has updated its counts (close_port): the callback may run
  // a moment after the counts say so (seen once in a full ctest -j2 run: 0 downs at this line).
  EXPECT_TRUE(eventually([&] { return downs.load() >= 1; }, std::chrono::seconds(1)));
  EXPECT_EQ(downs.load(), 1);
  // While it is away the link keeps trying and says why.
  ASSERT_TRUE(eventually([&] { return !link.counts().last_error.empty(); }));
  pty = std::make_unique<Pty>(port);  // plugged in again: a new terminal behind the same path
  ASSERT_TRUE(eventually([&] { return link.counts().connected; }, std::chrono::seconds(3)));
  ASSERT_TRUE(pty->write(make_sentence("YXXDR,P,1.2,B,DEPTH")));
  ASSERT_TRUE(eventually([&] { return readings.load() == 2; }));
  EXPECT_EQ(link.counts().good, 2u);
}

TEST(DeviceLink, ReceivesSentencesAsUdpDatagrams) {
  // A port the kernel picks, then given to the link.
  const int probe = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  ASSERT_EQ(::bind(probe, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::getsockname(probe, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const int port = ntohs(a.sin_port);
  ::close(probe);
  std::atomic<int> n{0};
  std::atomic<double> last{0.0};
  DeviceLink link({"udp://0.0.0.0:" + std::to_string(port), 4800, 0.05},
                  sensor_decoder(DeviceKind::kSpeed, {}, [&](double v) {
                    last = v;
                    ++n;
                  }));
  link.start();
  ASSERT_TRUE(eventually([&] { return link.counts().connected; }));
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  const std::string two = make_sentence("VWVHW,,T,,M,,N,3.6,K") + "$VWVHW,bad*00\r\n";
  ASSERT_TRUE(eventually([&] {
    ::sendto(s, two.data(), two.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    return n.load() > 0;
  }));
  ::close(s);
  EXPECT_NEAR(last.load(), 1.0, 1e-12);
  EXPECT_GE(link.counts().bad_checksum, 1u);
}

TEST(DeviceLink, APortThatIsNotATerminalIsRefusedWithTheReason) {
  const auto file = tmp_dir("plain") / "file";
  { std::ofstream(file) << "x"; }
  DeviceLink link({file.string(), 4800, 0.05}, [](const Sentence&) { return LineStatus::kGood; });
  link.start();
  ASSERT_TRUE(eventually([&] { return !link.counts().last_error.empty(); }));
  EXPECT_NE(link.counts().last_error.find("not a serial port"), std::string::npos) << link.counts().last_error;
  EXPECT_FALSE(link.counts().connected);
  EXPECT_FALSE(link.send("x")) << "nothing to send to";
  EXPECT_EQ(link.counts().dropped, 1u);
}

ConfigNode yaml(const std::string& text) { return ConfigNode::load_string(text, "driver.yaml"); }

TEST(DriverSection, DefaultsAndErrorsNameTheKey) {
  const DriverConfig c = parse_driver(yaml("port: /dev/ttyUSB0\n"), DeviceKind::kCompass);
  EXPECT_EQ(c.link.port, "/dev/ttyUSB0");
  EXPECT_EQ(c.link.baud, 4800);
  EXPECT_EQ(c.sentence, "HDT");
  EXPECT_DOUBLE_EQ(timeout_for(c, 10.0), 0.5);
  EXPECT_DOUBLE_EQ(timeout_for(c, 1.0), 3.0);
  EXPECT_EQ(parse_driver(yaml("port: a\n"), DeviceKind::kThrusters).link.baud, 115200);
  EXPECT_EQ(parse_driver(yaml("port: a\n"), DeviceKind::kBottle).transducer, "BOTTLE");
  auto key_of = [](const std::string& text, DeviceKind kind) {
    try {
      parse_driver(yaml(text), kind);
    } catch (const ConfigError& e) {
      return e.key() + "@" + std::to_string(e.line());
    }
    return std::string("no error");
  };
  EXPECT_EQ(key_of("baud: 9600\n", DeviceKind::kDepth), "port@1");
  EXPECT_EQ(key_of("port: a\nbaud: 1234\n", DeviceKind::kDepth), "baud@2");
  EXPECT_EQ(key_of("port: a\nsentence: HDT\n", DeviceKind::kSpeed), "sentence@2");
  EXPECT_EQ(key_of("port: a\nsentence: GGA\n", DeviceKind::kCompass), "sentence@2");
  EXPECT_EQ(key_of("port: a\ntransducer: 'A,B'\n", DeviceKind::kDepth), "transducer@2");
  EXPECT_EQ(key_of("port: a\ntimeout_s: 0\n", DeviceKind::kDepth), "timeout_s@2");
  EXPECT_EQ(key_of("port: a\nwatchdog_s: -1\n", DeviceKind::kThrusters), "watchdog_s@2");
}

}  // namespace
}  // namespace devre::hardware
