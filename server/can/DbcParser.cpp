#include "can/DbcParser.hpp"

#include <charconv>
#include <regex>
#include <sstream>

namespace dockpilot::can {

// A decimal field of at most `max`: false when it does not fit (std::stoul threw out_of_range on
// those, escaping the CanResult contract, and narrowed silently to unsigned beyond 32 bits).
static bool parse_uint(const std::string& digits, std::uint64_t max, std::uint64_t& out) {
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
  return ec == std::errc() && end == digits.data() + digits.size() && out <= max;
}

const DbcMessage* DbcFile::find(std::uint32_t id) const {
  for (const auto& m : messages) {
    if (m.id == id) return &m;
  }
  return nullptr;
}

CanResult<DbcFile> parse_dbc(std::string_view text) {
  using R = CanResult<DbcFile>;
  static const std::regex bo(R"(^BO_\s+(\d+)\s+([A-Za-z_][A-Za-z0-9_]*)\s*:\s*(\d+)\s+(\S+)\s*$)");
  static const std::regex sg(
      R"(^\s+SG_\s+([A-Za-z_][A-Za-z0-9_]*)\s*(\S*)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*)"
      R"(\(\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\)\s*\[\s*([-+0-9.eE]+)\s*\|\s*([-+0-9.eE]+)\s*\])"
      R"re(\s*"([^"]*)"\s*(.*)$)re");
  DbcFile out;
  std::istringstream in{std::string(text)};
  std::string line;
  int n = 0;
  bool in_string = false;  // inside a quoted string that spans lines
  DbcMessage* current = nullptr;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const bool was_in_string = in_string;
    for (char c : line) in_string ^= (c == '"');
    if (was_in_string) continue;
    const std::string where = "line " + std::to_string(n) + ": ";
    std::smatch m;
    if (line.rfind("BO_ ", 0) == 0) {
      if (!std::regex_match(line, m, bo))
        return R::failure(CanStatus::BadFormat, where + "malformed BO_");
      DbcMessage msg;
      std::uint64_t raw_id = 0, dlc = 0;
      if (!parse_uint(m[1].str(), 0xFFFFFFFFULL, raw_id) || !parse_uint(m[3].str(), 0xFFFF, dlc))
        return R::failure(CanStatus::BadFormat, where + "BO_ id or DLC out of range");
      msg.extended = (raw_id & 0x80000000ULL) != 0;
      msg.id = static_cast<std::uint32_t>(raw_id & 0x1FFFFFFFULL);
      msg.name = m[2].str();
      msg.dlc = static_cast<unsigned>(dlc);
      msg.sender = m[4].str();
      out.messages.push_back(std::move(msg));
      current = &out.messages.back();
      continue;
    }
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, 4, "SG_ ") == 0) {
      if (!current) return R::failure(CanStatus::BadFormat, where + "SG_ outside a BO_");
      if (!std::regex_match(line, m, sg))
        return R::failure(CanStatus::BadFormat, where + "malformed SG_");
      if (!m[2].str().empty()) {
        return R::failure(CanStatus::BadFormat,
                          where + "multiplexed signal " + m[1].str() + " not supported");
      }
      DbcSignal s;
      s.name = m[1].str();
      std::uint64_t start = 0, length = 0;
      if (!parse_uint(m[3].str(), 0xFFFF, start) || !parse_uint(m[4].str(), 0xFFFF, length))
        return R::failure(CanStatus::BadFormat,
                          where + "start bit or length out of range in SG_ " + s.name);
      s.start_bit = static_cast<unsigned>(start);
      s.length = static_cast<unsigned>(length);
      s.order = m[5].str() == "1" ? ByteOrder::Intel : ByteOrder::Motorola;
      s.is_signed = m[6].str() == "-";
      try {
        s.factor = std::stod(m[7].str());
        s.offset = std::stod(m[8].str());
        s.minimum = std::stod(m[9].str());
        s.maximum = std::stod(m[10].str());
      } catch (const std::exception&) {
        return R::failure(CanStatus::BadFormat, where + "bad number in SG_ " + s.name);
      }
      s.unit = m[11].str();
      std::string rx = m[12].str();
      std::istringstream rs(rx);
      for (std::string r; std::getline(rs, r, ',');) {
        const auto a = r.find_first_not_of(" \t");
        const auto b = r.find_last_not_of(" \t");
        if (a != std::string::npos) s.receivers.push_back(r.substr(a, b - a + 1));
      }
      current->signals.push_back(std::move(s));
      continue;
    }
    if (first == std::string::npos) current = nullptr;  // blank line ends a BO_ block
  }
  return R::success(std::move(out));
}

}  // namespace dockpilot::can
