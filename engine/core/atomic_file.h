// Crash-safe file writes: write a temporary file beside the target, fsync it,
// keep one backup of the previous version (<file>.bak), rename over the target and
// fsync the directory. A crash at any point leaves either the old or the new file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace panopose {

struct AtomicWriteOptions {
  bool keep_backup = true;  // copy the previous version to <file>.bak first
  size_t chunk_bytes = 1 << 16;
  // Test hook: called after each chunk with the number of bytes written so far.
  // A test makes it _exit() to simulate a crash mid-write.
  std::function<void(size_t)> after_chunk;
};

// Throws Error naming the file and the system error on failure; the target is
// untouched in that case.
void WriteFileAtomic(const std::filesystem::path& file, std::string_view contents,
                     const AtomicWriteOptions& options = {});

// Reads a whole file; throws Error naming the file when it cannot.
std::string ReadFileToString(const std::filesystem::path& file);

// The backup path kept by WriteFileAtomic.
std::filesystem::path BackupPath(const std::filesystem::path& file);

}  // namespace panopose
