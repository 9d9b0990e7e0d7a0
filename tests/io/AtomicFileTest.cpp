#include "io/AtomicFile.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dockpilot::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dockpilot_atomic_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAllFilesCompletelyAndReplacesOldContent) {
  const fs::path a = dir_ / "a.json", b = dir_ / "b.svg";
  std::ofstream(a) << "old content that is longer than the new one";
  const std::string big(3 << 20, 'x');  // several write() calls
  write_files_atomically({{a.string(), "new"}, {b.string(), big}});
  EXPECT_EQ(slurp(a), "new");
  EXPECT_EQ(slurp(b), big);
  EXPECT_EQ(entries(), 2u);  // no temporaries left
  struct stat st {};
  ASSERT_EQ(::stat(b.c_str(), &st), 0);
  EXPECT_NE(st.st_mode & S_IRUSR, 0u);
}

TEST_F(AtomicFileTest, FailureLeavesNothingBehind) {
  const fs::path a = dir_ / "a.json";
  const fs::path bad = dir_ / "missing_dir" / "b.svg";
  std::ofstream(a) << "previous";
  try {
    write_files_atomically({{a.string(), "new"}, {bad.string(), "svg"}});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing_dir/b.svg"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(a), "previous");  // untouched
  EXPECT_EQ(entries(), 1u);         // the temporary of a.json was removed
  // Renaming onto a directory fails after the temporaries exist: they are removed too.
  fs::create_directory(dir_ / "adir");
  fs::create_directory(dir_ / "adir" / "sub");
  EXPECT_THROW(write_file_atomically((dir_ / "adir").string(), "x"), std::runtime_error);
  EXPECT_EQ(entries(), 2u);
  EXPECT_TRUE(fs::is_directory(dir_ / "adir"));
}

}  // namespace
}  // namespace dockpilot::io
