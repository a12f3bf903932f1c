// `mpirun -np 2 tricert montecarlo` on one machine against the threaded run: the merged
// rows and the summary equal byte for byte (issue 12 item 3). Registered only when built
// with MPI (TRICERT_MPI).

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/montecarlo/campaign_files.h"

namespace tricert::montecarlo {
namespace {

using tricert::testing::ReadText;

TEST(MpiCampaign, TwoRanksEqualTheThreadedRun) {
  const auto dir = tricert::testing::FreshDir("mpi");
  tricert::testing::WriteShortCase2(dir, "2.0");
  const auto c = dir / "c.toml";
  tricert::testing::WriteText(c, tricert::testing::CampaignText("runs = 24\nseed = 21\nintegration_budget = false\nattainability = false\nrecheck_worst = 4", tricert::testing::kNoiseDispersions));
  const std::string bin = TRICERT_BINARY;
  // GIVEN the campaign on 2 threads
  ASSERT_EQ(std::system((bin + " montecarlo " + c.string() + " --out " + (dir / "threads").string() + " --threads 2 >/dev/null").c_str()), 0);
  // WHEN it runs on 2 MPI ranks
  const std::string mpi = std::string(TRICERT_MPIRUN) + " --allow-run-as-root --oversubscribe -np 2 " + bin + " montecarlo " +
                          c.string() + " --out " + (dir / "mpi").string() + " --threads 1 >/dev/null";
  const int rc = std::system(mpi.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << mpi;
  // THEN rank 0 merged the same rows and wrote the same summary, with the same recheck
  EXPECT_EQ(ReadText(dir / "mpi" / "runs.csv"), ReadText(dir / "threads" / "runs.csv"));
  EXPECT_EQ(ReadText(dir / "mpi" / "summary.json"), ReadText(dir / "threads" / "summary.json"));
  EXPECT_FALSE(ReadText(dir / "mpi" / "runs.csv").empty());
  EXPECT_NE(ReadText(dir / "mpi" / "summary.json").find("\"recheck\""), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tricert::montecarlo
