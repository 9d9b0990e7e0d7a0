#include "io/Pgm.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

#include "io/ValidationError.hpp"

namespace dockpilot {

namespace {

class Reader {
 public:
  Reader(const std::string& b, const std::string& what) : b_(b), what_(what) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw ValidationError("", "PGM " + what_ + ": " + why);
  }

  void skip_space_and_comments() {
    while (pos_ < b_.size()) {
      const char c = b_[pos_];
      if (c == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else {
        break;
      }
    }
  }

  long number(const char* name) {
    skip_space_and_comments();
    const std::size_t start = pos_;
    long v = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      v = v * 10 + (b_[pos_] - '0');
      if (v > 1000000000L) fail(std::string(name) + " is too large");
      ++pos_;
    }
    if (pos_ == start) fail(std::string("expected ") + name + " (a non-negative integer)");
    return v;
  }

  std::size_t& pos() { return pos_; }
  const std::string& bytes() const { return b_; }

 private:
  const std::string& b_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace

PgmImage parse_pgm(const std::string& bytes, const std::string& what) {
  Reader r(bytes, what);
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    r.fail("not a PGM image (magic must be P5 or P2)");
  }
  const bool binary = bytes[1] == '5';
  r.pos() = 2;
  PgmImage img;
  const long w = r.number("width"), h = r.number("height"), maxv = r.number("maxval");
  if (w <= 0 || h <= 0) r.fail("width and height must be > 0");
  if (maxv <= 0 || maxv > 65535) r.fail("maxval must be in 1..65535");
  if (w * h > 400L * 1000 * 1000) r.fail("image too large");
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.max_value = static_cast<int>(maxv);
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  img.pixels.resize(n);
  if (binary) {
    // Exactly one whitespace byte separates the header from the raster.
    std::size_t& p = r.pos();
    if (p >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[p]))) {
      r.fail("missing whitespace after maxval");
    }
    ++p;
    const std::size_t bpp = maxv > 255 ? 2 : 1;
    if (bytes.size() - p < n * bpp) {
      r.fail("truncated raster: " + std::to_string((bytes.size() - p) / bpp) + " of " +
             std::to_string(n) + " pixels");
    }
    for (std::size_t i = 0; i < n; ++i) {
      unsigned v = static_cast<unsigned char>(bytes[p + i * bpp]);
      if (bpp == 2) v = (v << 8) | static_cast<unsigned char>(bytes[p + i * bpp + 1]);
      if (v > static_cast<unsigned>(maxv)) {
        r.fail("pixel " + std::to_string(i) + " value " + std::to_string(v) + " exceeds maxval");
      }
      img.pixels[i] = static_cast<std::uint16_t>(v);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      r.skip_space_and_comments();
      if (r.pos() >= bytes.size()) {
        r.fail("truncated raster: " + std::to_string(i) + " of " + std::to_string(n) + " pixels");
      }
      const long v = r.number("pixel value");
      if (v > maxv) {
        r.fail("pixel " + std::to_string(i) + " value " + std::to_string(v) + " exceeds maxval");
      }
      img.pixels[i] = static_cast<std::uint16_t>(v);
    }
  }
  return img;
}

PgmImage read_pgm(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ValidationError("", "cannot open PGM image '" + file.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_pgm(ss.str(), "'" + file.string() + "'");
}

}  // namespace dockpilot
