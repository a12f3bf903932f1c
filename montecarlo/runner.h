#pragma once
/// @file
/// The campaign runner (doc 04, issue 12 item 2): a pool of threads takes run indices from
/// one queue, each flies its run (FlyRun) and appends the row to this process's part file as
/// soon as it ends (one write(2) per row: a killed campaign loses only the runs in flight);
/// at the end the parts are merged into DIR/runs.csv sorted by run index, so the file is the
/// same byte for byte whatever the thread count, the rank split or the resumes.
///
/// The folder --out (everything written stays inside it):
///   DIR/campaign.json      the campaign's identity (name, hash of the campaign and base
///                          files, runs, seed, CSV header); --resume refuses another campaign
///   DIR/parts/part-R.csv   rows as they finish, process (rank) R; a truncated last line (a
///                          kill mid-write) is cut off when the part is reopened
///   DIR/runs.csv           the merged rows, sorted (written atomically; the parts are then
///                          removed)
/// A fresh campaign refuses a folder that holds one (use --resume, or another folder).
/// Interrupts (SIGINT, SIGTERM: common/interrupt.h): no new run starts, the runs in flight
/// stop and write nothing, the rows written stay, and InterruptedError says how to resume.
///
/// Distributed (montecarlo/distributed.h): rank R of S takes the pending indices i with
/// i mod S = R, writes its own part; after a barrier rank 0 merges.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "montecarlo/campaign.h"
#include "montecarlo/run_record.h"

namespace tricert::montecarlo {

/// Flies the runs `indices` on up to `threads` threads (0: every hardware thread), each
/// worker taking the next index; `sink` gets each record as its run ends (under a lock, in
/// completion order). A run's exception stops new runs; it is rethrown after the workers end.
void ForEachRun(const Campaign& c, const std::vector<std::uint64_t>& indices, int threads,
                const std::atomic<bool>* cancel, const std::function<void(RunRecord&&)>& sink);

struct RunnerOptions {
  std::filesystem::path out;   ///< --out
  int threads{0};              ///< --threads (0: every hardware thread of this process's share)
  bool resume{false};          ///< --resume
  bool progress{false};        ///< a progress line on stderr (the CLI: when it is a terminal)
  const std::atomic<bool>* cancel{nullptr};
  int rank{0}, size{1};        ///< this process among `size` (MPI ranks; 1 without MPI)
  std::function<void()> barrier;  ///< waits for every rank (empty: one process)
};

struct CampaignRun {
  std::vector<RunRecord> records;  ///< rank 0: every run, sorted by index (other ranks: empty)
  std::uint64_t flown_here{0};     ///< runs this process flew now (not resumed)
  std::uint64_t resumed{0};        ///< runs found done in the folder
  double wall_s{0};
};

/// Runs (or completes) the campaign into options.out. Throws IoError (folder, files),
/// InterruptedError.
CampaignRun RunCampaign(const Campaign& c, const RunnerOptions& options);

/// Reads DIR/runs.csv and the parts: the rows found, by index (tolerating a truncated last
/// line of a part). Throws IoError for a malformed complete row.
std::vector<RunRecord> ReadCampaignRows(const Campaign& c, const std::filesystem::path& out);

/// The merged file's text: header and rows sorted by index.
std::string MergedCsv(const Campaign& c, const std::vector<RunRecord>& sorted);

}  // namespace tricert::montecarlo
