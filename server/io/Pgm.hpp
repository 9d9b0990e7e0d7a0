#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dockpilot {

/// Grey image as read from a PGM file: row 0 is the TOP row of the picture (file order).
struct PgmImage {
  int width = 0;
  int height = 0;
  int max_value = 255;                ///< maxval of the header (1..65535)
  std::vector<std::uint16_t> pixels;  ///< row-major, width * height values in [0, max_value]
};

/// Reads a PGM image, binary (P5, 8 or 16 bit big-endian) or ASCII (P2), with '#' comments in
/// the header. Throws ValidationError (pointer "") naming the file and the problem: unreadable,
/// wrong magic, bad header, truncated data, value above maxval.
PgmImage read_pgm(const std::filesystem::path& file);

/// Parses PGM bytes already in memory; `what` names the source in error messages.
PgmImage parse_pgm(const std::string& bytes, const std::string& what);

}  // namespace dockpilot
