// Shared helpers for the test suite.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace panopose::test {

// ../shared/data when present (or $PANOPOSE_SHARED_DATA), else nullopt.
std::optional<std::filesystem::path> SharedDataDir();

// Skips the current test with a clear message when the shared data is absent.
#define PANOPOSE_REQUIRE_SHARED_DATA(var)                                                  \
  auto var##_opt = ::panopose::test::SharedDataDir();                                      \
  if (!var##_opt) GTEST_SKIP() << "../shared/data is absent: skipping real-data test";     \
  const std::filesystem::path var = *var##_opt

// A fresh empty directory, removed at destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Runs the panopose binary with `args`; returns the exit status and fills `output`
// with stdout+stderr.
int RunPanopose(const std::string& args, std::string* output);

void WriteText(const std::filesystem::path& file, const std::string& text);

}  // namespace panopose::test
