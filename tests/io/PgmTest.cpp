#include "io/Pgm.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/ValidationError.hpp"

namespace dockpilot {
namespace {

namespace fs = std::filesystem;

std::string error_of(const std::string& bytes) {
  try {
    (void)parse_pgm(bytes, "test");
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.pointer(), "");
    return e.reason();
  }
  return "";
}

TEST(Pgm, BinaryP5WithCommentsInTheHeader) {
  std::string b = "P5\n# made by hand\n3 # width\n2\n255\n";
  b += std::string("\x00\x80\xff\x01\x02\x03", 6);
  const PgmImage img = parse_pgm(b, "test");
  EXPECT_EQ(img.width, 3);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.max_value, 255);
  EXPECT_EQ(img.pixels, (std::vector<std::uint16_t>{0, 128, 255, 1, 2, 3}));
}

TEST(Pgm, BinaryP5SixteenBitIsBigEndian) {
  std::string b = "P5 2 1 65535\n";
  b += std::string("\x01\x02\xff\xfe", 4);
  const PgmImage img = parse_pgm(b, "test");
  EXPECT_EQ(img.pixels, (std::vector<std::uint16_t>{0x0102, 0xfffe}));
}

TEST(Pgm, AsciiP2) {
  const PgmImage img = parse_pgm("P2\n2 2\n15\n0 15\n# row two\n7 8\n", "test");
  EXPECT_EQ(img.max_value, 15);
  EXPECT_EQ(img.pixels, (std::vector<std::uint16_t>{0, 15, 7, 8}));
}

TEST(Pgm, ReadsFromAFile) {
  const fs::path f = fs::temp_directory_path() / "dockpilot_pgm_test.pgm";
  std::ofstream(f, std::ios::binary) << "P2 1 1 255 42";
  EXPECT_EQ(read_pgm(f).pixels, (std::vector<std::uint16_t>{42}));
  fs::remove(f);
  EXPECT_NE(error_of("").find("magic"), std::string::npos);
  try {
    (void)read_pgm(f);
    ADD_FAILURE();
  } catch (const ValidationError& e) {
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

TEST(Pgm, RejectsBadInput) {
  EXPECT_NE(error_of("P6\n1 1\n255\n\x00").find("magic"), std::string::npos);
  EXPECT_NE(error_of("P5\n0 1\n255\n").find("width and height must be > 0"), std::string::npos);
  EXPECT_NE(error_of("P5\n2 2\n255\nab").find("truncated raster: 2 of 4"), std::string::npos);
  EXPECT_NE(error_of("P2\n2 1\n10\n3 11\n").find("exceeds maxval"), std::string::npos);
  EXPECT_NE(error_of("P2\n2 1\n10\n3\n").find("truncated"), std::string::npos);
  EXPECT_NE(error_of("P2\nx 1\n10\n").find("expected width"), std::string::npos);
  EXPECT_NE(error_of("P2\n1 1\n70000\n1").find("maxval"), std::string::npos);
}

}  // namespace
}  // namespace dockpilot
