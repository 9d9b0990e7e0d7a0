#include "can/CandumpLog.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <random>

namespace dockpilot::can {
namespace {

TEST(Candump, FormatsTheCanUtilsLogLine) {
  CandumpRecord r;
  r.time_us = 1700000000123456;
  r.interface = "vcan0";
  r.frame.id = 0x123;
  r.frame.dlc = 8;
  r.frame.data = {0xDE, 0xAD, 0xBE, 0xEF, 0x00, 0x11, 0x22, 0x33};
  EXPECT_EQ(format_candump(r), "(1700000000.123456) vcan0 123#DEADBEEF00112233");

  r.time_us = 5;  // seconds are zero-padded to 10 digits as candump -l writes them
  r.frame.id = 0x1ABCDEF;
  r.frame.extended = true;
  r.frame.dlc = 2;
  EXPECT_EQ(format_candump(r), "(0000000000.000005) vcan0 01ABCDEF#DEAD");

  r.frame = {};
  r.frame.id = 0x7FF;
  r.frame.rtr = true;
  r.frame.dlc = 4;
  EXPECT_EQ(format_candump(r), "(0000000000.000005) vcan0 7FF#R4");

  r.frame = {};
  r.frame.id = 0x040;  // CAN_ERR_BUSOFF
  r.frame.dlc = 8;
  r.error_frame = true;
  EXPECT_EQ(format_candump(r), "(0000000000.000005) vcan0 20000040#0000000000000000");
}

TEST(Candump, FormatsIntoABufferWithoutAllocatingOrNotAtAll) {
  CanFrame f;
  f.id = 0x210;
  f.dlc = 8;
  f.data = {0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  std::array<char, 128> buf;
  const std::size_t n = format_candump_line(buf, 1700000000123456, "dpbus0", f);
  EXPECT_EQ(std::string(buf.data(), n), "(1700000000.123456) dpbus0 210#0123456789ABCDEF");
  // Too short for the longest line with this interface: nothing written, 0 returned.
  std::array<char, 53> tight;
  tight.fill('x');
  EXPECT_EQ(format_candump_line(tight, 5, "dpbus0", f), 0u);
  EXPECT_EQ(tight[0], 'x');
  // An interface name too long for the writer's stack buffer still gets its full line.
  const std::string long_name(100, 'n');
  const std::string path = ::testing::TempDir() + "candump_long_name.log";
  {
    CandumpWriter w(path);
    w.write(5, long_name, f);
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "(0000000000.000005) " + long_name + " 210#0123456789ABCDEF");
  std::filesystem::remove(path);
}

TEST(Candump, ParsesWhatItFormats) {
  std::mt19937 rng(7);
  for (int i = 0; i < 500; ++i) {
    CandumpRecord r;
    r.time_us = static_cast<std::int64_t>(rng()) * 1000 + (rng() % 1000);
    r.interface = i % 2 ? "can0" : "dpbus0";
    r.frame.extended = rng() % 4 == 0;
    r.frame.id = r.frame.extended ? rng() % 0x20000000 : rng() % 0x800;
    r.frame.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (unsigned k = 0; k < r.frame.dlc; ++k) r.frame.data[k] = static_cast<std::uint8_t>(rng());
    const auto line = format_candump(r);
    const auto p = parse_candump(line + "\n");
    ASSERT_TRUE(p.ok()) << p.error;
    EXPECT_EQ(p.value.time_us, r.time_us) << line;
    EXPECT_EQ(p.value.interface, r.interface);
    EXPECT_EQ(p.value.frame, r.frame) << line;
    EXPECT_FALSE(p.value.error_frame);
  }
}

TEST(Candump, ParsesCanplayerVariants) {
  auto p = parse_candump("(1700000000.123456) vcan0 123#DE.AD.be.ef");
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.value.frame.dlc, 4);
  EXPECT_EQ(p.value.frame.data[3], 0xEF);
  p = parse_candump("(1700000000.000001) can1 321#");
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_EQ(p.value.frame.dlc, 0);
  EXPECT_EQ(p.value.frame.id, 0x321u);
  p = parse_candump("(1700000000.000001) can1 20000004#0004000000000000");
  ASSERT_TRUE(p.ok()) << p.error;
  EXPECT_TRUE(p.value.error_frame);
  EXPECT_EQ(p.value.frame.id, 0x4u);
}

TEST(Candump, RejectsMalformedLines) {
  for (const char* bad :
       {"1700000000.123456 vcan0 123#00", "(1700000000.12345) vcan0 123#00",
        "(1700000000.123456) vcan0 1234#00", "(1700000000.123456) vcan0 800#00",
        "(1700000000.123456) vcan0 123#0", "(1700000000.123456) vcan0 123#0G",
        "(1700000000.123456) vcan0 123#000102030405060708", "(1700000000.123456) vcan0 123##100",
        "(1700000000.123456) vcan0", "(1700000000.123456) vcan0 123-00"}) {
    const auto p = parse_candump(bad);
    EXPECT_EQ(p.status, CanStatus::BadFormat) << bad;
    EXPECT_NE(p.error.find(bad), std::string::npos) << p.error;
  }
}

// Found by fuzz_candump (tests/fuzz/regressions/fuzz_candump): seconds * 10^6 overflowed int64.
TEST(Candump, RejectsTimestampsBeyondInt64) {
  const auto p = parse_candump("(11111111111111111111.000000) vcan0 123#00");
  EXPECT_EQ(p.status, CanStatus::BadFormat);
  EXPECT_NE(p.error.find("out of range"), std::string::npos) << p.error;
  const auto ok = parse_candump("(999999999999.999999) vcan0 123#00");
  ASSERT_TRUE(ok.ok()) << ok.error;
  EXPECT_EQ(ok.value.time_us, 999999999999999999);
}

// Found by fuzz_candump: an error frame with 'R' parsed, but the writer prints an error frame's
// data bytes, so the record could not be written back.
TEST(Candump, RejectsRemoteErrorFrames) {
  const auto p = parse_candump("(0000000000.000005) vcan0 20000001#R4");
  EXPECT_EQ(p.status, CanStatus::BadFormat);
  EXPECT_NE(p.error.find("error frame cannot be a remote frame"), std::string::npos) << p.error;
}

TEST(CandumpWriter, WritesOneParsableLinePerFrame) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("dp_candump_" + std::to_string(::getpid()) + ".log");
  {
    CandumpWriter w(path.string());
    for (int i = 0; i < 1000; ++i) {
      CanFrame f;
      f.id = static_cast<std::uint32_t>(0x100 + i % 3);
      f.dlc = 8;
      f.data[0] = static_cast<std::uint8_t>(i);
      w.write(1700000000000000 + i * 10000, "dpbus0", f);
    }
    EXPECT_EQ(w.lines(), 1000u);
  }
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    const auto p = parse_candump(line);
    ASSERT_TRUE(p.ok()) << p.error;
    EXPECT_EQ(p.value.time_us, 1700000000000000 + n * 10000);
    EXPECT_EQ(p.value.frame.data[0], static_cast<std::uint8_t>(n));
    ++n;
  }
  EXPECT_EQ(n, 1000);
  std::filesystem::remove(path);
  EXPECT_THROW(CandumpWriter("/nonexistent-dir/x.log"), std::runtime_error);
}

}  // namespace
}  // namespace dockpilot::can
