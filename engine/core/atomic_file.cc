#include "engine/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/core/error.h"

namespace panopose {
namespace fs = std::filesystem;
namespace {

[[noreturn]] void SysFail(const fs::path& file, const std::string& what) {
  throw Error(file.string() + ": " + what + ": " + std::strerror(errno));
}

void WriteAll(int fd, const char* data, size_t n, const fs::path& file, size_t* written,
              const AtomicWriteOptions& opt) {
  size_t off = 0;
  while (off < n) {
    const size_t len = std::min(opt.chunk_bytes, n - off);
    const ssize_t r = ::write(fd, data + off, len);
    if (r < 0) {
      if (errno == EINTR) continue;
      SysFail(file, "write failed");
    }
    off += static_cast<size_t>(r);
    *written += static_cast<size_t>(r);
    if (opt.after_chunk) opt.after_chunk(*written);
  }
}

void FsyncDir(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

// Writes `contents` to `tmp`, fsyncs and closes it.
void WriteSynced(const fs::path& tmp, std::string_view contents, const AtomicWriteOptions& opt) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) SysFail(tmp, "cannot create temporary file");
  size_t written = 0;
  try {
    WriteAll(fd, contents.data(), contents.size(), tmp, &written, opt);
    if (::fsync(fd) != 0) SysFail(tmp, "fsync failed");
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(tmp.c_str());
    SysFail(tmp, "close failed");
  }
}

}  // namespace

fs::path BackupPath(const fs::path& file) { return fs::path(file.string() + ".bak"); }

void WriteFileAtomic(const fs::path& file, std::string_view contents,
                     const AtomicWriteOptions& options) {
  const fs::path dir = file.parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw Error(file.string() + ": directory " + dir.string() + " does not exist");
  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  const fs::path tmp = fs::path(file.string() + suffix);
  WriteSynced(tmp, contents, options);

  if (options.keep_backup && fs::exists(file)) {
    // Copy the old version aside atomically as well (copy to a temp, rename), so
    // the backup itself is never half-written.
    const fs::path bak = BackupPath(file);
    const fs::path bak_tmp = fs::path(bak.string() + suffix);
    std::error_code ec;
    fs::copy_file(file, bak_tmp, fs::copy_options::overwrite_existing, ec);
    if (ec) {
      ::unlink(tmp.c_str());
      throw Error(file.string() + ": cannot write backup " + bak.string() + ": " + ec.message());
    }
    fs::rename(bak_tmp, bak, ec);
    if (ec) {
      ::unlink(tmp.c_str());
      ::unlink(bak_tmp.c_str());
      throw Error(file.string() + ": cannot write backup " + bak.string() + ": " + ec.message());
    }
  }
  if (::rename(tmp.c_str(), file.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    SysFail(file, "cannot replace file");
  }
  FsyncDir(dir);
}

std::string ReadFileToString(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(file.string() + ": read error");
  return ss.str();
}

}  // namespace panopose
