#include "tests/test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>

namespace panopose::test {
namespace fs = std::filesystem;

std::optional<fs::path> SharedDataDir() {
  if (const char* e = std::getenv("PANOPOSE_SHARED_DATA"); e && *e && fs::is_directory(e))
    return fs::path(e);
  const fs::path p = PANOPOSE_SHARED_DATA_DIR;
  if (fs::is_directory(p)) return fs::canonical(p);
  return std::nullopt;
}

TempDir::TempDir() {
  std::random_device rd;
  for (int i = 0; i < 100; ++i) {
    path_ = fs::temp_directory_path() /
            ("panopose-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    if (fs::create_directory(path_)) return;
  }
  throw std::runtime_error("cannot create a temporary directory");
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

int RunPanopose(const std::string& args, std::string* output) {
  // coreutils timeout: a command that would block (e.g. open a window) fails the
  // test after 5 minutes instead of hanging the suite.
  const std::string cmd =
      std::string("timeout -k 10 300 '") + PANOPOSE_BINARY + "' " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf;
  std::string out;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

}  // namespace panopose::test
