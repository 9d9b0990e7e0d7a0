#include "can/FrameCodec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "can/AliveCounterTracker.hpp"

namespace dockpilot::can {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

TEST(Crc8J1850, MatchesTheAutosarTestVectors) {
  const std::string check = "123456789";
  EXPECT_EQ(crc8_j1850({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0x4B);
  auto crc = [](std::vector<std::uint8_t> v) { return crc8_j1850(v); };
  EXPECT_EQ(crc({0x00, 0x00, 0x00, 0x00}), 0x59);
  EXPECT_EQ(crc({0xF2, 0x01, 0x83}), 0x37);
  EXPECT_EQ(crc({0x0F, 0xAA, 0x00, 0x55}), 0x79);
  EXPECT_EQ(crc({0x00, 0xFF, 0x55, 0x11}), 0xB8);
  EXPECT_EQ(crc({0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}), 0xCB);
  EXPECT_EQ(crc({0x92, 0x6B, 0x55}), 0x8C);
  EXPECT_EQ(crc({0xFF, 0xFF, 0xFF, 0xFF}), 0x74);
}

// Byte vectors worked out by hand from the DBC layout; the checksums from an independent
// implementation of CRC-8 SAE J1850 over [id low, id high, bytes 0..6].
TEST(FrameCodec, SteeringCommandHandComputedBytes) {
  const auto r = encode(SteeringCommand{0.1234, 0.5, true}, 3);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value.id, 0x110u);
  EXPECT_EQ(r.value.dlc, 8);
  // TargetAngle raw 1234 = 0x04D2, RateLimit raw 5000 = 0x1388, Enable bit 32, counter 3.
  EXPECT_EQ(r.value.data, (Bytes{0xD2, 0x04, 0x88, 0x13, 0x01, 0x00, 0x03, 0x27}));
}

TEST(FrameCodec, NegativeValuesAreTwosComplement) {
  const auto r = encode(SteeringCommand{-0.0001, 0.0, false}, 0);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value.data[0], 0xFF);
  EXPECT_EQ(r.value.data[1], 0xFF);
  const auto back = decode<SteeringCommand>(r.value);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_NEAR(back.value.target_angle, -0.0001, 1e-12);
}

TEST(FrameCodec, HeartbeatMotorolaSequenceIsBigEndianInBytesOneAndTwo) {
  const auto r = encode(Heartbeat{DaemonState::Driving, true, 0x1234}, 7);
  ASSERT_TRUE(r.ok()) << r.error;
  // DaemonState 2 in bits 0..3, EmergencyStop bit 4, Sequence MSB first at bit 15.
  EXPECT_EQ(r.value.data, (Bytes{0x12, 0x12, 0x34, 0x00, 0x00, 0x00, 0x07, 0x71}));
  const auto back = decode<Heartbeat>(r.value);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.value.sequence, 0x1234);
  EXPECT_EQ(back.value.state, DaemonState::Driving);
  EXPECT_TRUE(back.value.emergency_stop);
}

TEST(FrameCodec, LocalisationPoseUnalignedEighteenBitFields) {
  const auto r = encode(LocalisationPose{1.23, -0.01, 0.0}, 5);
  ASSERT_TRUE(r.ok()) << r.error;
  // PoseX raw 123 in bits 0..17; PoseY raw -1 = 18 ones in bits 18..35; counter 5 in 52..55.
  EXPECT_EQ(r.value.data, (Bytes{0x7B, 0x00, 0xFC, 0xFF, 0x0F, 0x00, 0x50, 0x6C}));
}

TEST(FrameCodec, LongitudinalCommandHandComputedBytes) {
  LongitudinalCommand c;
  c.mode = LongitudinalMode::Cruise;
  c.gear = Gear::Reverse;
  c.speed_setpoint = 1.39;
  c.brake_decel = 0.5;
  const auto r = encode(c, 10);
  ASSERT_TRUE(r.ok()) << r.error;
  // Mode 1 | Gear 2 << 2 = 0x9; SpeedSetpoint raw 1390 = 0x56E from bit 4; BrakeDecel raw 500
  // from bit 30 (bits 30, 31 = 0; byte 4 = 500 >> 2 = 0x7D).
  EXPECT_EQ(r.value.data, (Bytes{0xE9, 0x56, 0x00, 0x00, 0x7D, 0x00, 0x0A, 0x15}));
}

TEST(FrameCodec, MotorolaBitWalkCrossesIntoTheNextByte) {
  // Motorola start bit 3 (MSB), length 10: byte 0 bits 3..0 then byte 1 bits 7..2.
  Bytes d{};
  insert_raw(d, 3, 10, ByteOrder::Motorola, 0x3FF);
  EXPECT_EQ(d, (Bytes{0x0F, 0xFC, 0, 0, 0, 0, 0, 0}));
  d = {};
  insert_raw(d, 3, 10, ByteOrder::Motorola, 0x201);
  EXPECT_EQ(d, (Bytes{0x08, 0x04, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(extract_raw(d, 3, 10, ByteOrder::Motorola), 0x201u);
  // Intel counterpart: start bit 3 (LSB) grows upwards.
  d = {};
  insert_raw(d, 3, 10, ByteOrder::Intel, 0x201);
  EXPECT_EQ(d, (Bytes{0x08, 0x10, 0, 0, 0, 0, 0, 0}));
  EXPECT_THROW(insert_raw(d, 60, 8, ByteOrder::Intel, 1), std::out_of_range);
  EXPECT_THROW(insert_raw(d, 58, 4, ByteOrder::Motorola, 1), std::out_of_range);
}

TEST(FrameCodec, InsertLeavesOtherBitsAlone) {
  Bytes d;
  d.fill(0xFF);
  insert_raw(d, 4, 8, ByteOrder::Intel, 0x00);
  EXPECT_EQ(d, (Bytes{0x0F, 0xF0, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
}

// Round trip of every frame with random values inside each signal's range: the decoded value is
// within half a quantisation step, and re-encoding the decoded values gives the same bytes.
TEST(FrameCodec, EveryFrameRoundTripsRandomValues) {
  std::mt19937_64 rng(42);
  for (const auto& spec : message_set()) {
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<double> values;
      for (const auto& s : spec.signals) {
        if (s.role != SignalRole::Value) continue;
        std::uniform_int_distribution<std::int64_t> raw(s.raw_minimum(), s.raw_maximum());
        std::uniform_real_distribution<double> jitter(-0.49, 0.49);
        double v = (static_cast<double>(raw(rng)) + (s.length > 1 ? jitter(rng) : 0.0)) * s.factor +
                   s.offset;
        v = std::clamp(v, s.minimum, s.maximum);
        values.push_back(v);
      }
      const auto counter = static_cast<std::uint8_t>(trial % 16);
      const auto enc = encode_frame(spec, values, counter);
      ASSERT_TRUE(enc.ok()) << enc.error;
      const auto dec = decode_frame(enc.value);
      ASSERT_TRUE(dec.ok()) << dec.error;
      EXPECT_EQ(dec.value.spec, &spec);
      EXPECT_EQ(dec.value.counter, counter);
      ASSERT_EQ(dec.value.values.size(), values.size());
      std::size_t k = 0;
      for (const auto& s : spec.signals) {
        if (s.role != SignalRole::Value) continue;
        EXPECT_NEAR(dec.value.values[k], values[k], 0.5 * s.factor + 1e-12)
            << spec.name << "." << s.name;
        ++k;
      }
      const auto again = encode_frame(spec, dec.value.values, counter);
      ASSERT_TRUE(again.ok()) << again.error;
      EXPECT_EQ(again.value, enc.value) << spec.name;
    }
  }
}

TEST(FrameCodec, TypedMessagesRoundTripExactlyOnTheGrid) {
  {
    SteeringCommand m{-0.6543, 0.6, true};
    auto d = decode<SteeringCommand>(encode(m, 1).value);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(d.value.target_angle, m.target_angle, 1e-12);
    EXPECT_NEAR(d.value.rate_limit, m.rate_limit, 1e-12);
    EXPECT_TRUE(d.value.enable);
  }
  {
    LongitudinalCommand m{LongitudinalMode::Gas, Gear::Forward, 2.78, 0.75, 0.0};
    auto d = decode<LongitudinalCommand>(encode(m, 2).value);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.value.mode, LongitudinalMode::Gas);
    EXPECT_EQ(d.value.gear, Gear::Forward);
    EXPECT_NEAR(d.value.speed_setpoint, 2.78, 1e-12);
    EXPECT_NEAR(d.value.gas_request, 0.75, 1e-12);
  }
  {
    VehicleFeedback m;
    m.speed = -1.39;
    m.gear = Gear::Reverse;
    m.driver_override = true;
    m.fault_command_invalid = true;
    std::uint8_t counter = 99;
    auto d = decode<VehicleFeedback>(encode(m, 9).value, &counter);
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(counter, 9);
    EXPECT_NEAR(d.value.speed, -1.39, 1e-12);
    EXPECT_EQ(d.value.gear, Gear::Reverse);
    EXPECT_TRUE(d.value.driver_override);
    EXPECT_FALSE(d.value.standstill);
    EXPECT_TRUE(d.value.fault_command_invalid);
    EXPECT_FALSE(d.value.fault_heartbeat_lost);
  }
  {
    LocalisationPose m{-999.99, 199.99, -std::numbers::pi + 1e-9};
    auto d = decode<LocalisationPose>(encode(m, 4).value);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(d.value.x, m.x, 1e-9);
    EXPECT_NEAR(d.value.y, m.y, 1e-9);
    EXPECT_NEAR(d.value.heading, m.heading, 0.5e-4);
  }
  {
    TrailerAngle m{0.7854, std::numbers::pi};  // pi: the top of (-pi, pi]
    auto d = decode<TrailerAngle>(encode(m, 0).value);
    ASSERT_TRUE(d.ok()) << d.error;
    EXPECT_NEAR(d.value.hitch_angle, 0.7854, 1e-12);
    EXPECT_NEAR(d.value.trailer_heading, std::numbers::pi, 0.5e-4);
  }
  {
    SteeringFeedback m{0.68, -0.6, true};
    auto d = decode<SteeringFeedback>(encode(m, 15).value);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(d.value.angle, 0.68, 1e-12);
    EXPECT_NEAR(d.value.rate, -0.6, 1e-12);
  }
}

TEST(FrameCodec, OutOfRangeAndNonFiniteValuesAreRefusedNamingTheSignal) {
  auto r = encode(SteeringCommand{1.0001, 0.5, true}, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("SteeringCommand.TargetAngle"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("[-1, 1] rad"), std::string::npos) << r.error;

  r = encode(SteeringCommand{0.1, -0.1, true}, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("SteeringCommand.RateLimit"), std::string::npos) << r.error;

  r = encode(SteeringCommand{std::numeric_limits<double>::quiet_NaN(), 0.1, true}, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("not finite"), std::string::npos) << r.error;

  r = encode(LocalisationPose{std::numeric_limits<double>::infinity(), 0, 0}, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("LocalisationPose.PoseX"), std::string::npos) << r.error;

  r = encode(LocalisationPose{0, 1000.01, 0}, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("LocalisationPose.PoseY"), std::string::npos) << r.error;

  // A heading outside (-pi, pi] is refused, never wrapped.
  r = encode(LocalisationPose{0, 0, 3.2}, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("LocalisationPose.Heading"), std::string::npos) << r.error;

  LongitudinalCommand c;
  c.gear = static_cast<Gear>(3);
  r = encode(c, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("LongitudinalCommand.Gear"), std::string::npos) << r.error;

  c = {};
  c.brake_decel = 8.0011;
  EXPECT_EQ(encode(c, 0).status, CanStatus::OutOfRange);
  c.brake_decel = 8.0;  // the limit itself is valid
  EXPECT_TRUE(encode(c, 0).ok());

  VehicleFeedback f;
  f.speed = -20.5;
  r = encode(f, 0);
  EXPECT_EQ(r.status, CanStatus::OutOfRange);
  EXPECT_NE(r.error.find("VehicleFeedback.Speed"), std::string::npos);
}

TEST(FrameCodec, MisuseThrows) {
  EXPECT_THROW(encode(SteeringCommand{}, 16), std::invalid_argument);
  const std::vector<double> two{0.0, 0.0};
  EXPECT_THROW(encode_frame(message_spec(SteeringCommand::kId), two, 0), std::invalid_argument);
  EXPECT_THROW(message_spec(0x7FF), std::out_of_range);
}

TEST(FrameCodec, EverySingleBitErrorIsDetected) {
  const auto good = encode(LocalisationPose{12.34, -56.78, 1.2345}, 6).value;
  for (int byte = 0; byte < 8; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      CanFrame f = good;
      f.data[byte] ^= static_cast<std::uint8_t>(1 << bit);
      const auto d = decode_frame(f);
      EXPECT_EQ(d.status, CanStatus::BadChecksum) << "byte " << byte << " bit " << bit;
    }
  }
  EXPECT_TRUE(decode_frame(good).ok());
}

TEST(FrameCodec, TheIdentifierIsPartOfTheChecksum) {
  // SteeringCommand and SteeringFeedback share a layout up to the value ranges: the same payload
  // under the other id must not pass.
  auto f = encode(SteeringCommand{0.1, 0.2, true}, 1).value;
  f.id = SteeringFeedback::kId;
  EXPECT_EQ(decode_frame(f).status, CanStatus::BadChecksum);
}

TEST(FrameCodec, DecodeChecksDlcIdAndRange) {
  auto f = encode(SteeringCommand{0.1, 0.2, true}, 1).value;
  CanFrame shorter = f;
  shorter.dlc = 7;
  auto d = decode_frame(shorter);
  EXPECT_EQ(d.status, CanStatus::BadDlc);
  EXPECT_NE(d.error.find("SteeringCommand: DLC 7, expected 8"), std::string::npos) << d.error;

  CanFrame unknown = f;
  unknown.id = 0x555;
  EXPECT_EQ(decode_frame(unknown).status, CanStatus::UnknownId);

  CanFrame ext = f;
  ext.extended = true;
  EXPECT_EQ(decode_frame(ext).status, CanStatus::BadFormat);

  EXPECT_EQ(decode<SteeringFeedback>(f).status, CanStatus::WrongId);

  // Gear raw 3 with a correct checksum: outside [0, 2], rejected on decode.
  auto l = encode(LongitudinalCommand{}, 0).value;
  insert_raw(l.data, 2, 2, ByteOrder::Intel, 3);
  l.data[7] = frame_checksum(message_spec(LongitudinalCommand::kId), l);
  d = decode_frame(l);
  EXPECT_EQ(d.status, CanStatus::OutOfRange);
  EXPECT_NE(d.error.find("LongitudinalCommand.Gear: raw 3"), std::string::npos) << d.error;

  // TargetAngle raw 10001 (1.0001 rad), representable in 16 bits but outside [-1, 1].
  auto s = encode(SteeringCommand{}, 0).value;
  insert_raw(s.data, 0, 16, ByteOrder::Intel, 10001);
  s.data[7] = frame_checksum(message_spec(SteeringCommand::kId), s);
  EXPECT_EQ(decode_frame(s).status, CanStatus::OutOfRange);
}

TEST(FrameCodec, TableValidationRejectsOverlapsAndBadChecksums) {
  MessageSpec bad = message_spec(SteeringCommand::kId);
  EXPECT_NO_THROW(validate_spec(bad));
  bad.signals[1].start_bit = 8;  // RateLimit over TargetAngle's high byte
  EXPECT_THROW(validate_spec(bad), std::logic_error);
  bad = message_spec(SteeringCommand::kId);
  bad.signals.back().start_bit = 52;  // checksum not byte aligned
  EXPECT_THROW(validate_spec(bad), std::logic_error);
  bad = message_spec(SteeringCommand::kId);
  bad.signals[0].maximum = 4.0;  // 40000 raw does not fit a signed 16-bit field
  EXPECT_THROW(validate_spec(bad), std::logic_error);
}

TEST(AliveCounterTracker, ReportsOkRepeatedAndLostAcrossTheWrap) {
  AliveCounterTracker t;
  EXPECT_EQ(t.observe(0x210, 14).status, CounterStatus::First);
  EXPECT_EQ(t.observe(0x210, 15).status, CounterStatus::Ok);
  EXPECT_EQ(t.observe(0x210, 0).status, CounterStatus::Ok);  // wrap
  EXPECT_EQ(t.observe(0x210, 0).status, CounterStatus::Repeated);
  const auto lost = t.observe(0x210, 3);
  EXPECT_EQ(lost.status, CounterStatus::Lost);
  EXPECT_EQ(lost.lost, 2u);
  const auto wrap_lost = t.observe(0x210, 1);  // 3 -> 1: 13 frames missing
  EXPECT_EQ(wrap_lost.status, CounterStatus::Lost);
  EXPECT_EQ(wrap_lost.lost, 13u);
  // Other ids are tracked separately.
  EXPECT_EQ(t.observe(0x211, 1).status, CounterStatus::First);
  EXPECT_EQ(t.observe(0x211, 2).status, CounterStatus::Ok);
  const auto tot = t.totals(0x210);
  EXPECT_EQ(tot.frames, 6u);
  EXPECT_EQ(tot.lost, 15u);
  EXPECT_EQ(tot.repeated, 1u);
  t.reset();
  EXPECT_EQ(t.observe(0x210, 9).status, CounterStatus::First);
  EXPECT_THROW(t.observe(0x210, 16), std::invalid_argument);
}

}  // namespace
}  // namespace dockpilot::can
