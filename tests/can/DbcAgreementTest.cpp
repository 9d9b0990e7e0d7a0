#include "can/DbcParser.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "can/MessageSet.hpp"

namespace dockpilot::can {
namespace {

std::string read_dbc() {
  std::ifstream in(std::string(DOCKPILOT_SOURCE_DIR) + "/api/can/dockpilot.dbc");
  EXPECT_TRUE(in.good()) << "api/can/dockpilot.dbc not readable";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The C++ table and api/can/dockpilot.dbc describe the same bus, field for field, both ways.
TEST(DbcAgreement, EveryMessageAndSignalOfTheTableMatchesTheDbcFile) {
  const auto dbc = parse_dbc(read_dbc());
  ASSERT_TRUE(dbc.ok()) << dbc.error;
  ASSERT_EQ(dbc.value.messages.size(), message_set().size());
  for (const auto& spec : message_set()) {
    SCOPED_TRACE(std::string(spec.name));
    const DbcMessage* m = dbc.value.find(spec.id);
    ASSERT_NE(m, nullptr) << "id " << spec.id << " missing in the DBC";
    EXPECT_FALSE(m->extended);
    EXPECT_EQ(m->name, spec.name);
    EXPECT_EQ(m->dlc, spec.dlc);
    EXPECT_EQ(m->sender, spec.sender);
    ASSERT_EQ(m->signals.size(), spec.signals.size());
    for (std::size_t i = 0; i < spec.signals.size(); ++i) {
      const auto& s = spec.signals[i];
      const auto& d = m->signals[i];
      SCOPED_TRACE(std::string(s.name));
      EXPECT_EQ(d.name, s.name);
      EXPECT_EQ(d.start_bit, s.start_bit);
      EXPECT_EQ(d.length, s.length);
      EXPECT_EQ(d.order, s.order);
      EXPECT_EQ(d.is_signed, s.is_signed);
      EXPECT_DOUBLE_EQ(d.factor, s.factor);
      EXPECT_DOUBLE_EQ(d.offset, s.offset);
      EXPECT_DOUBLE_EQ(d.minimum, s.minimum);
      EXPECT_DOUBLE_EQ(d.maximum, s.maximum);
      EXPECT_EQ(d.unit, s.unit);
      EXPECT_EQ(d.receivers.size(), 1u);
    }
  }
  // Message names are unique too.
  std::set<std::string> names;
  for (const auto& m : dbc.value.messages) EXPECT_TRUE(names.insert(m.name).second) << m.name;
}

TEST(DbcAgreement, TheDbcCommentDocumentsTheChecksum) {
  const std::string text = read_dbc();
  EXPECT_NE(text.find("CRC-8 SAE J1850"), std::string::npos);
  EXPECT_NE(text.find("0x1D"), std::string::npos);
}

TEST(DbcParser, ParsesBothByteOrdersAndSignedness) {
  const auto r = parse_dbc(
      "BO_ 2147484672 Ext: 8 NODE\n"
      " SG_ A : 7|12@0- (0.5,-3) [-10|10.5] \"m\" X,Y\n"
      " SG_ B : 40|3@1+ (1,0) [0|7] \"\" Vector__XXX\n"
      "\n"
      "CM_ SG_ 1024 A \"a comment that spans\n"
      "BO_ 1 NotAMessage: 8 X\n"
      "two lines\";\n");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.value.messages.size(), 1u);
  const auto& m = r.value.messages[0];
  EXPECT_TRUE(m.extended);
  EXPECT_EQ(m.id, 1024u);
  ASSERT_EQ(m.signals.size(), 2u);
  EXPECT_EQ(m.signals[0].order, ByteOrder::Motorola);
  EXPECT_TRUE(m.signals[0].is_signed);
  EXPECT_DOUBLE_EQ(m.signals[0].offset, -3.0);
  EXPECT_DOUBLE_EQ(m.signals[0].maximum, 10.5);
  EXPECT_EQ(m.signals[0].receivers, (std::vector<std::string>{"X", "Y"}));
  EXPECT_EQ(m.signals[1].order, ByteOrder::Intel);
  EXPECT_FALSE(m.signals[1].is_signed);
}

TEST(DbcParser, MalformedLinesFailWithTheirLineNumber) {
  auto r = parse_dbc("BO_ 1 M: 8 X\n SG_ A : 0|8@2+ (1,0) [0|1] \"\" Y\n");
  EXPECT_EQ(r.status, CanStatus::BadFormat);
  EXPECT_NE(r.error.find("line 2: malformed SG_"), std::string::npos) << r.error;
  r = parse_dbc(" SG_ A : 0|8@1+ (1,0) [0|1] \"\" Y\n");
  EXPECT_NE(r.error.find("line 1: SG_ outside a BO_"), std::string::npos) << r.error;
  r = parse_dbc("BO_ 1 M: 8 X\n SG_ A M : 0|8@1+ (1,0) [0|1] \"\" Y\n");
  EXPECT_NE(r.error.find("multiplexed"), std::string::npos) << r.error;
  r = parse_dbc("BO_ x M: 8 X\n");
  EXPECT_NE(r.error.find("line 1: malformed BO_"), std::string::npos) << r.error;
}

// Found by fuzz_dbc (tests/fuzz/regressions/fuzz_dbc): numbers too large for their field threw
// std::out_of_range out of parse_dbc instead of failing with BadFormat.
TEST(DbcParser, NumbersBeyondTheirFieldFailWithBadFormat) {
  auto r = parse_dbc("BO_ 25555555555555555555555 M: 8 X\n");
  EXPECT_EQ(r.status, CanStatus::BadFormat);
  EXPECT_NE(r.error.find("line 1: BO_ id or DLC out of range"), std::string::npos) << r.error;
  r = parse_dbc("BO_ 4294967296 M: 8 X\n");
  EXPECT_EQ(r.status, CanStatus::BadFormat) << "id above 32 bits";
  r = parse_dbc("BO_ 1 M: 99999999999999999999 X\n");
  EXPECT_EQ(r.status, CanStatus::BadFormat) << "DLC";
  r = parse_dbc("BO_ 1 M: 8 X\n SG_ A : 4294967296|8@1+ (1,0) [0|1] \"\" Y\n");
  EXPECT_NE(r.error.find("line 2: start bit or length out of range"), std::string::npos) << r.error;
  r = parse_dbc("BO_ 2147483649 M: 8 X\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.value.messages.at(0).extended);
  EXPECT_EQ(r.value.messages.at(0).id, 1u);
}

}  // namespace
}  // namespace dockpilot::can
