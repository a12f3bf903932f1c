#pragma once
/// @file
/// Output folders: names that are data, paths that stay under --out, and a flight's files
/// replaced as one set (issue 9).
///
/// A flight writes several files (trajectory.csv, result.json, verdict.json) that only mean
/// something together. OutputFolder takes the folder for this process before the flight
/// (a lock file DIR.lock beside it; a second live writer is refused with the pid that holds
/// it), and Commit writes the files into a temporary folder DIR.tmp.<pid> beside the target
/// (each flushed), a manifest last, and then swaps it with DIR in one rename
/// (renameat2 RENAME_EXCHANGE): a reader sees the old set or the new set, never a mix, and a
/// kill at any instant leaves one of the two. Temporaries and locks of dead processes are
/// removed when the folder is next taken.

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tricert {

/// A name that becomes a path component (a scenario or gain-set name): 1 to 64 of
/// [A-Za-z0-9_.-], not "." or "..", not starting with '.'.
bool IsValidName(std::string_view name) noexcept;
/// Throws ConfigError "FIELD = "NAME": expected 1 to 64 of A-Z a-z 0-9 _ . - ...".
void ValidateName(std::string_view name, std::string_view field);

/// `root / relative`, checked to stay inside root (lexically and after resolving the
/// links that exist). Throws ConfigError when it would not, or when root is empty.
std::filesystem::path PathUnder(const std::filesystem::path& root, const std::filesystem::path& relative);

/// The name of the manifest a committed folder holds (a tricert output folder has it).
inline constexpr const char* kManifestName = ".tricert-manifest";

class OutputFolder {
 public:
  /// Takes `dir` for this process. Throws IoError if another live process holds it, if
  /// `dir` exists and is not a folder, or if it is a non-empty folder without a manifest
  /// (tricert replaces only folders it wrote).
  explicit OutputFolder(std::filesystem::path dir);
  /// Releases the lock and removes this process's temporary, if any.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// Replaces the folder's contents with `files` (name, contents) as one set. Names are
  /// plain file names. Throws IoError (the previous set is then intact).
  void Commit(const std::vector<std::pair<std::string, std::string>>& files);

  const std::filesystem::path& path() const { return dir_; }
  /// Temporaries and locks of dead processes removed when the folder was taken.
  const std::vector<std::filesystem::path>& cleaned() const { return cleaned_; }

 private:
  std::filesystem::path dir_, lock_, tmp_;
  std::vector<std::filesystem::path> cleaned_;
};

}  // namespace tricert
