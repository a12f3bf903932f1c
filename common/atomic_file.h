#pragma once
/// @file
/// Files are written atomically: to a temporary beside the target, flushed, then renamed,
/// so a reader never sees half a file and a killed run leaves the previous one intact.

#include <filesystem>
#include <string_view>

namespace tricert {

/// Writes `contents` to `path` (created or truncated) and flushes it to the disk (fsync).
/// Not atomic by itself: the building block of WriteFileAtomically and of OutputFolder.
/// Throws IoError.
void WriteFileFlushed(const std::filesystem::path& path, std::string_view contents);

/// Writes `contents` to `path` atomically; creates the parent folder. Throws IoError.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace tricert
