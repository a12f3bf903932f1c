// Tests of common/output_folder.h: names that are data, paths kept under --out, one writer
// per folder, and a flight's files replaced as one set.

#include "common/output_folder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/errors.h"
#include "tests/common/files.h"

namespace tricert {
namespace {

namespace fs = std::filesystem;
using ::tricert::testing::ReadText;

fs::path Fresh(const std::string& tag) {
  const fs::path d = fs::path(::testing::TempDir()) / ("tricert_outfolder_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(OutputFolderTest, NamesAreAPortableCharacterSet) {
  for (const char* ok : {"paper_case1", "IAOBS", "a.b-c_9", "x"}) EXPECT_TRUE(IsValidName(ok)) << ok;
  for (const char* bad : {"", ".", "..", ".hidden", "a/b", "/tmp/elsewhere", "../escape", "a b", "a\\b", "é"}) {
    EXPECT_FALSE(IsValidName(bad)) << bad;
  }
  EXPECT_FALSE(IsValidName(std::string(65, 'a')));
  try {
    ValidateName("../escape", "scenario.name");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.name = \"../escape\""), std::string::npos) << e.what();
  }
}

TEST(OutputFolderTest, PathsStayUnderTheRoot) {
  const fs::path root = Fresh("paths");
  EXPECT_EQ(PathUnder(root, "case1/IAOBS-sampled"), root / "case1/IAOBS-sampled");
  for (const char* bad : {"..", "../x", "a/../../x", "/tmp/elsewhere", ".", "a/./b"}) {
    EXPECT_THROW(PathUnder(root, bad), ConfigError) << bad;
  }
  EXPECT_THROW(PathUnder("", "a"), ConfigError);
  // a link inside the root that points outside it is refused too
  fs::create_directory_symlink(fs::temp_directory_path(), root / "link");
  EXPECT_THROW(PathUnder(root, "link/x"), ConfigError);
}

TEST(OutputFolderTest, CommitReplacesTheWholeSet) {
  const fs::path dir = Fresh("commit") / "flight";
  {
    OutputFolder f(dir);
    f.Commit({{"a.txt", "one"}, {"b.txt", "two"}});
  }
  EXPECT_EQ(ReadText(dir / "a.txt"), "one");
  EXPECT_TRUE(fs::exists(dir / kManifestName));
  {
    OutputFolder f(dir);
    f.Commit({{"a.txt", "three"}});
  }
  // THEN the new set, and nothing of the old one
  EXPECT_EQ(ReadText(dir / "a.txt"), "three");
  EXPECT_FALSE(fs::exists(dir / "b.txt"));
  // AND no temporary or lock is left beside it
  for (const auto& e : fs::directory_iterator(dir.parent_path())) EXPECT_EQ(e.path().filename(), "flight");
}

TEST(OutputFolderTest, ASecondWriterIsRefusedWithThePidThatHoldsTheFolder) {
  const fs::path dir = Fresh("lock") / "flight";
  OutputFolder first(dir);
  try {
    OutputFolder second(dir);
    FAIL() << "a second writer was allowed";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(::getpid())), std::string::npos) << e.what();
  }
}

TEST(OutputFolderTest, LocksAndTemporariesOfDeadProcessesAreCleaned) {
  const fs::path parent = Fresh("stale");
  // GIVEN the lock and the temporary of a process that no longer runs (a forked child)
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  std::ofstream(parent / "flight.lock") << child << "\n";
  fs::create_directories(parent / ("flight.tmp." + std::to_string(child)));
  // WHEN the folder is taken THEN both are removed and reported
  OutputFolder f(parent / "flight");
  EXPECT_EQ(f.cleaned().size(), 2u);
  EXPECT_FALSE(fs::exists(parent / ("flight.tmp." + std::to_string(child))));
}

TEST(OutputFolderTest, AFolderTricertDidNotWriteIsNeverReplaced) {
  const fs::path dir = Fresh("foreign") / "mine";
  fs::create_directories(dir);
  std::ofstream(dir / "thesis.tex") << "precious";
  EXPECT_THROW(OutputFolder f(dir), IoError);
  EXPECT_EQ(ReadText(dir / "thesis.tex"), "precious");
  // AND a file where the folder should be
  std::ofstream(dir.parent_path() / "file") << "x";
  EXPECT_THROW(OutputFolder g(dir.parent_path() / "file"), IoError);
  EXPECT_THROW(OutputFolder h(""), ConfigError);
}

}  // namespace
}  // namespace tricert
