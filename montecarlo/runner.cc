#include "montecarlo/runner.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/output_folder.h"
#include "common/parallel.h"

namespace tricert::montecarlo {

namespace fs = std::filesystem;

namespace {

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw IoError("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Identity(const Campaign& c) {
  nlohmann::ordered_json j;
  j["schema"] = "tricert.campaign/1";
  j["name"] = c.name;
  j["hash"] = c.hash;
  j["runs"] = c.runs;
  j["seed"] = c.seed;
  j["header"] = CsvHeader(c);
  return j.dump(2) + "\n";
}

/// This process's part file, opened for appending and locked (a second live writer of the
/// same part is refused); a truncated last line is cut off first.
class PartFile {
 public:
  PartFile(const fs::path& path, const std::string& header) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError("cannot open " + path.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw IoError(path.string() + " is being written by another live campaign process: expected one writer per part");
    }
    const std::string text = Slurp(path);
    const std::size_t keep = text.empty() ? 0 : text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
    if (keep != text.size() && ::ftruncate(fd_, static_cast<off_t>(keep)) != 0) {
      throw IoError("cannot cut the truncated last line of " + path.string() + ": " + std::strerror(errno));
    }
    if (::lseek(fd_, 0, SEEK_END) < 0) throw IoError("cannot seek " + path.string());
    if (keep == 0) Append(header);
  }
  ~PartFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  PartFile(const PartFile&) = delete;
  PartFile& operator=(const PartFile&) = delete;

  /// One row, one write(2): in the kernel when it returns, so a killed process keeps it.
  void Append(const std::string& line) {
    const std::string s = line + "\n";
    std::size_t done = 0;
    while (done < s.size()) {
      const ssize_t n = ::write(fd_, s.data() + done, s.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw IoError("cannot append to " + path_.string() + ": " + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  fs::path path_;
  int fd_{-1};
};

/// The rows of one CSV file (header first); an incomplete last line is skipped.
void ReadRows(const Campaign& c, const fs::path& p, std::map<std::uint64_t, RunRecord>* rows) {
  const std::string text = Slurp(p);
  std::size_t pos = 0;
  int line_no = 0;
  const std::string header = CsvHeader(c);
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a kill mid-write: the run is flown again
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (line_no == 1) {
      if (line != header) {
        throw IoError(p.string() + ":1: the header differs from this campaign's: expected the columns of " + c.name);
      }
      continue;
    }
    RunRecord r = ParseCsvRow(c, line, p.string() + ":" + std::to_string(line_no));
    if (r.index >= c.runs) throw IoError(p.string() + ":" + std::to_string(line_no) + ": run " + std::to_string(r.index) + " is not below runs = " + std::to_string(c.runs));
    rows->insert_or_assign(r.index, std::move(r));
  }
}

std::string Duration(double s) {
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

}  // namespace

void ForEachRun(const Campaign& c, const std::vector<std::uint64_t>& indices, int threads,
                const std::atomic<bool>* cancel, const std::function<void(RunRecord&&)>& sink) {
  std::mutex m;
  std::size_t next = 0;
  bool stop = false;
  std::exception_ptr first;
  const auto worker = [&] {
    for (;;) {
      std::uint64_t idx = 0;
      {
        const std::lock_guard<std::mutex> lock(m);
        if (stop || next == indices.size() || (cancel != nullptr && cancel->load(std::memory_order_relaxed))) return;
        idx = indices[next++];
      }
      try {
        RunRecord r = FlyRun(c, idx, cancel);
        const std::lock_guard<std::mutex> lock(m);
        sink(std::move(r));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(m);
        if (!first) first = std::current_exception();
        stop = true;
      }
    }
  };
  const int n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(ThreadCount(threads)), std::max<std::size_t>(1, indices.size())));
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

std::vector<RunRecord> ReadCampaignRows(const Campaign& c, const fs::path& out) {
  std::map<std::uint64_t, RunRecord> rows;
  if (fs::exists(out / "runs.csv")) ReadRows(c, out / "runs.csv", &rows);
  if (fs::is_directory(out / "parts")) {
    std::vector<fs::path> parts;
    for (const auto& e : fs::directory_iterator(out / "parts")) {
      if (e.path().extension() == ".csv") parts.push_back(e.path());
    }
    std::sort(parts.begin(), parts.end());
    for (const auto& p : parts) ReadRows(c, p, &rows);
  }
  std::vector<RunRecord> v;
  v.reserve(rows.size());
  for (auto& [k, r] : rows) v.push_back(std::move(r));
  return v;
}

std::string MergedCsv(const Campaign& c, const std::vector<RunRecord>& sorted) {
  std::string s = CsvHeader(c) + "\n";
  for (const auto& r : sorted) s += CsvRow(c, r) + "\n";
  return s;
}

CampaignRun RunCampaign(const Campaign& c, const RunnerOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out.empty()) throw ConfigError("--out = \"\": expected a folder");
  const fs::path identity = PathUnder(o.out, "campaign.json");
  const fs::path parts = PathUnder(o.out, "parts");
  const fs::path merged = PathUnder(o.out, "runs.csv");
  const auto barrier = [&o] {
    if (o.barrier) o.barrier();
  };
  if (o.rank == 0) {
    const bool holds = fs::exists(identity) || fs::exists(parts) || fs::exists(merged);
    if (holds && !o.resume) {
      throw IoError(o.out.string() + " holds a campaign (campaign.json, parts/ or runs.csv): expected --resume to complete it, "
                    "or another --out");
    }
    if (o.resume && fs::exists(identity) && Slurp(identity) != Identity(c)) {
      throw IoError(identity.string() + " belongs to another campaign (or another version of this one): expected the campaign "
                    "file and base scenario it was started with (" + c.hash + " now)");
    }
    std::error_code ec;
    fs::create_directories(parts, ec);
    if (ec) throw IoError("cannot create " + parts.string() + ": " + ec.message());
    if (!fs::exists(identity)) WriteFileAtomically(identity, Identity(c));
  }
  barrier();

  CampaignRun result;
  std::vector<std::uint64_t> pending;
  {
    PartFile part(PathUnder(parts, "part-" + std::to_string(o.rank) + ".csv"), CsvHeader(c));
    const std::vector<RunRecord> done = ReadCampaignRows(c, o.out);
    std::vector<bool> is_done(c.runs, false);
    for (const auto& r : done) is_done[r.index] = true;
    result.resumed = done.size();
    for (std::uint64_t i = static_cast<std::uint64_t>(o.rank); i < c.runs; i += static_cast<std::uint64_t>(o.size)) {
      if (!is_done[i]) pending.push_back(i);
    }
    std::uint64_t failures = 0;
    for (const auto& r : done) failures += r.Violated() ? 1 : 0;
    const std::uint64_t total = c.runs;
    std::uint64_t finished = done.size();
    auto last_print = std::chrono::steady_clock::now() - std::chrono::seconds(1);
    const auto start = std::chrono::steady_clock::now();
    std::uint64_t flown = 0;
    ForEachRun(c, pending, o.threads, o.cancel, [&](RunRecord&& r) {
      part.Append(CsvRow(c, r));
      ++flown;
      ++finished;
      failures += r.Violated() ? 1 : 0;
      if (o.progress) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_print > std::chrono::milliseconds(200) || flown == pending.size()) {
          last_print = now;
          const double el = std::chrono::duration<double>(now - start).count();
          const double eta = el / static_cast<double>(flown) * static_cast<double>(pending.size() - flown);
          std::fprintf(stderr, "\r  runs %llu/%llu, barrier failures %llu, ETA %s   ", static_cast<unsigned long long>(finished),
                       static_cast<unsigned long long>(total), static_cast<unsigned long long>(failures), Duration(eta).c_str());
          std::fflush(stderr);
        }
      }
    });
    if (o.progress && !pending.empty()) std::fputs("\n", stderr);
    result.flown_here = flown;
    if (o.cancel != nullptr && o.cancel->load() && flown < pending.size()) {
      throw InterruptedError("interrupted after " + std::to_string(finished) + " of " + std::to_string(total) +
                             " runs (rows kept in " + parts.string() + "; --resume completes the campaign)");
    }
  }
  barrier();
  if (o.rank == 0) {
    result.records = ReadCampaignRows(c, o.out);
    if (result.records.size() != c.runs) {
      throw IoError(o.out.string() + ": " + std::to_string(result.records.size()) + " of " + std::to_string(c.runs) +
                    " runs found after the campaign: expected every run (a rank ended early?); --resume completes it");
    }
    WriteFileAtomically(merged, MergedCsv(c, result.records));
    std::error_code ec;
    fs::remove_all(parts, ec);  // runs.csv holds every row now
  }
  barrier();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace tricert::montecarlo
