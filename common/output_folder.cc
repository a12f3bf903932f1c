#include "common/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "common/atomic_file.h"
#include "common/errors.h"

namespace tricert {

namespace fs = std::filesystem;

bool IsValidName(std::string_view name) noexcept {
  if (name.empty() || name.size() > 64 || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

void ValidateName(std::string_view name, std::string_view field) {
  if (!IsValidName(name)) {
    throw ConfigError(std::string(field) + " = \"" + std::string(name) +
                      "\": expected a name of 1 to 64 characters from A-Z a-z 0-9 _ . - not starting with '.' "
                      "(it names an output folder)");
  }
}

fs::path PathUnder(const fs::path& root, const fs::path& relative) {
  if (root.empty()) throw ConfigError("--out = \"\": expected a folder");
  if (relative.is_absolute()) {
    throw ConfigError("output path '" + relative.string() + "' is absolute: expected a path inside '" + root.string() + "'");
  }
  for (const fs::path& part : relative) {
    if (part == ".." || part == "." || part.empty()) {
      throw ConfigError("output path '" + relative.string() + "' leaves or names '" + root.string() +
                        "' itself: expected a path inside it");
    }
  }
  const fs::path joined = root / relative;
  std::error_code ec;
  const fs::path r = fs::weakly_canonical(fs::absolute(root), ec);
  const fs::path j = fs::weakly_canonical(fs::absolute(joined), ec);
  const std::string rs = r.string(), js = j.string();
  if (ec || js.size() <= rs.size() || js.compare(0, rs.size(), rs) != 0 || (js[rs.size()] != '/' && rs != "/")) {
    throw ConfigError("output path '" + joined.string() + "' resolves outside '" + root.string() + "'");
  }
  return joined;
}

namespace {

bool Alive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

long ReadPid(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  char buf[32] = {};
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  ::close(fd);
  return n > 0 ? std::strtol(buf, nullptr, 10) : -1;
}

void SyncDir(const fs::path& d) {
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

OutputFolder::OutputFolder(fs::path dir) : dir_(std::move(dir)) {
  if (dir_.empty()) throw ConfigError("--out = \"\": expected a folder");
  if (dir_.filename().empty()) dir_ = dir_.parent_path();  // "out/" -> "out"
  const fs::path parent = dir_.has_parent_path() ? dir_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw IoError("cannot create folder '" + parent.string() + "': " + ec.message());
  const std::string base = dir_.filename().string();
  lock_ = parent / (base + ".lock");
  tmp_ = parent / (base + ".tmp." + std::to_string(::getpid()));
  // Locks and temporaries of processes that died (a kill, a power cut) are removed.
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd = ::open(lock_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      const bool ok = ::write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size());
      ::close(fd);
      if (!ok) {
        ::unlink(lock_.c_str());
        throw IoError("cannot write the lock file '" + lock_.string() + "'");
      }
      break;
    }
    if (errno != EEXIST) throw IoError("cannot create the lock file '" + lock_.string() + "': " + std::strerror(errno));
    const long holder = ReadPid(lock_);
    if (Alive(holder)) {
      throw IoError("'" + dir_.string() + "' is being written by another tricert (pid " + std::to_string(holder) +
                    ", lock file '" + lock_.string() + "'): expected one writer per output folder");
    }
    ::unlink(lock_.c_str());
    cleaned_.push_back(lock_);
    if (attempt == 1) throw IoError("cannot take the lock file '" + lock_.string() + "'");
  }
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    const std::string prefix = base + ".tmp.";
    if (n.size() > prefix.size() && n.compare(0, prefix.size(), prefix) == 0) {
      const long pid = std::strtol(n.c_str() + prefix.size(), nullptr, 10);
      if (!Alive(pid) || pid == ::getpid()) {
        fs::remove_all(e.path(), ec);
        if (pid != ::getpid()) cleaned_.push_back(e.path());
      }
    }
  }
  // Replace only what tricert wrote: an empty folder, or one with a manifest.
  const auto st = fs::symlink_status(dir_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) {
      ::unlink(lock_.c_str());
      throw IoError("'" + dir_.string() + "' exists and is not a folder: expected a folder for the outputs");
    }
    if (!fs::is_empty(dir_, ec) && !fs::exists(dir_ / kManifestName)) {
      ::unlink(lock_.c_str());
      throw IoError("'" + dir_.string() + "' is a folder tricert did not write (no " + kManifestName +
                    "): expected an empty or new folder, or one of tricert's output folders");
    }
  }
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  fs::remove_all(tmp_, ec);
  ::unlink(lock_.c_str());
}

void OutputFolder::Commit(const std::vector<std::pair<std::string, std::string>>& files) {
  std::error_code ec;
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec) || ec) {
    throw IoError("cannot create folder '" + tmp_.string() + "': " + (ec ? ec.message() : "exists"));
  }
  try {
    std::string manifest = "tricert output folder\n";
    for (const auto& [name, contents] : files) {
      if (!IsValidName(name)) throw IoError("output file name '" + name + "' is not a plain file name");
      WriteFileFlushed(tmp_ / name, contents);
      manifest += name + " " + std::to_string(contents.size()) + "\n";
    }
    WriteFileFlushed(tmp_ / kManifestName, manifest);  // last: a folder with it is complete
    SyncDir(tmp_);
    if (fs::exists(fs::symlink_status(dir_, ec))) {
      if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0) {
        throw IoError("cannot replace '" + dir_.string() + "' with '" + tmp_.string() + "': " + std::strerror(errno));
      }
    } else if (::rename(tmp_.c_str(), dir_.c_str()) != 0) {
      throw IoError("cannot rename '" + tmp_.string() + "' to '" + dir_.string() + "': " + std::strerror(errno));
    }
    SyncDir(dir_.has_parent_path() ? dir_.parent_path() : fs::path("."));
  } catch (...) {
    fs::remove_all(tmp_, ec);
    throw;
  }
  fs::remove_all(tmp_, ec);  // the previous set, after the exchange
}

}  // namespace tricert
