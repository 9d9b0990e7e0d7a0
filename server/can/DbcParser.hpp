#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "can/CanFrame.hpp"
#include "can/MessageSet.hpp"

namespace dockpilot::can {

struct DbcSignal {
  std::string name;
  unsigned start_bit = 0;
  unsigned length = 0;
  ByteOrder order = ByteOrder::Intel;  ///< @1 Intel, @0 Motorola
  bool is_signed = false;              ///< '-' signed, '+' unsigned
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
};

struct DbcMessage {
  std::uint32_t id = 0;   ///< identifier without the extended flag
  bool extended = false;  ///< DBC id had bit 31 set
  std::string name;
  unsigned dlc = 0;
  std::string sender;
  std::vector<DbcSignal> signals;
};

struct DbcFile {
  std::vector<DbcMessage> messages;
  const DbcMessage* find(std::uint32_t id) const;
};

/// Parses the BO_ (message) and SG_ (signal) lines of a DBC file; every other section is skipped
/// (including multi-line quoted comments). Multiplexed signals are rejected. A malformed BO_/SG_
/// line fails with BadFormat and "line N: why".
CanResult<DbcFile> parse_dbc(std::string_view text);

}  // namespace dockpilot::can
