// Tests of common/atomic_file.h: a file appears whole or not at all.

#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <iterator>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/errors.h"

namespace tricert {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("tricert_atomic_" + std::string(::testing::UnitTest::GetInstance()
                                                 ->current_test_info()
                                                 ->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(AtomicFileTest, CreatesParentsAndWritesExactBytes) {
  // GIVEN a target two folders deep that do not exist, and contents with a NUL byte
  const fs::path target = dir_ / "a" / "b" / "out.json";
  const std::string contents("{\"x\": 1}\n\0tail", 14);
  // WHEN written
  WriteFileAtomically(target, contents);
  // THEN the file holds exactly those bytes and no temporary is left beside it
  EXPECT_EQ(ReadAll(target), contents);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(target.parent_path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.json");
  }
  EXPECT_EQ(entries, 1);
}

TEST_F(AtomicFileTest, ReplacesAnExistingFile) {
  // GIVEN an existing, longer file
  const fs::path target = dir_ / "out.txt";
  WriteFileAtomically(target, "a much longer previous content\n");
  // WHEN rewritten with shorter contents THEN only the new contents remain (no tail)
  WriteFileAtomically(target, "new\n");
  EXPECT_EQ(ReadAll(target), "new\n");
}

TEST_F(AtomicFileTest, UnwritableTargetThrowsIoErrorAndKeepsNothing) {
  // GIVEN a "folder" that is a regular file
  fs::create_directories(dir_);
  const fs::path blocker = dir_ / "blocker";
  WriteFileAtomically(blocker, "x");
  // WHEN a file is written beneath it THEN IoError, naming the folder
  try {
    WriteFileAtomically(blocker / "out.txt", "y");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("blocker"), std::string::npos) << e.what();
  }
  // AND the blocker is untouched
  EXPECT_EQ(ReadAll(blocker), "x");
}

TEST_F(AtomicFileTest, RenameOntoAFolderFailsAndRemovesTheTemporary) {
  // GIVEN a target path that is an existing non-empty folder
  const fs::path target = dir_ / "taken";
  fs::create_directories(target / "inside");
  // WHEN written THEN IoError, and the temporary beside it was removed
  EXPECT_THROW(WriteFileAtomically(target, "z"), IoError);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "taken");
  }
  EXPECT_EQ(entries, 1);
}

}  // namespace
}  // namespace tricert

namespace tricert {
namespace {

TEST(AtomicFileStaleTest, TemporariesOfDeadProcessesAreRemoved) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / ("tricert_atomic_stale_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // GIVEN the temporary of a process that died (a forked child) beside summary.json
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  const fs::path stale = dir / ("summary.json.tmp." + std::to_string(child));
  std::ofstream(stale) << "half";
  // WHEN summary.json is written THEN the stale temporary is gone, the file is whole
  WriteFileAtomically(dir / "summary.json", "{}\n");
  EXPECT_FALSE(fs::exists(stale));
  std::ifstream in(dir / "summary.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{}\n");
}

}  // namespace
}  // namespace tricert
