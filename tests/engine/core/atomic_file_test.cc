#include "engine/core/atomic_file.h"

#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/test_util.h"

namespace panopose {
namespace {
namespace fs = std::filesystem;

TEST(AtomicFile, WritesAndKeepsOneBackup) {
  test::TempDir tmp;
  const fs::path f = tmp / "p.json";
  WriteFileAtomic(f, "one");
  EXPECT_EQ(ReadFileToString(f), "one");
  EXPECT_FALSE(fs::exists(BackupPath(f)));
  WriteFileAtomic(f, "two");
  EXPECT_EQ(ReadFileToString(f), "two");
  EXPECT_EQ(ReadFileToString(BackupPath(f)), "one");
  WriteFileAtomic(f, "three");
  EXPECT_EQ(ReadFileToString(BackupPath(f)), "two");
  // No temporary files left behind.
  int n = 0;
  for (const auto& e : fs::directory_iterator(tmp.path())) (void)e, ++n;
  EXPECT_EQ(n, 2);
}

TEST(AtomicFile, SurvivesACrashMidWrite) {
  test::TempDir tmp;
  const fs::path f = tmp / "project.json";
  const std::string old_text(100000, 'o');
  WriteFileAtomic(f, old_text);
  const std::string new_text(300000, 'n');

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    AtomicWriteOptions opt;
    opt.chunk_bytes = 4096;
    opt.after_chunk = [](size_t written) {
      if (written >= 150000) ::_exit(42);  // the process dies half-way through
    };
    WriteFileAtomic(f, new_text, opt);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 42) << "the simulated crash did not happen";
  EXPECT_EQ(ReadFileToString(f), old_text) << "the old file must be intact";
  // The next save still works and replaces the file.
  WriteFileAtomic(f, new_text);
  EXPECT_EQ(ReadFileToString(f), new_text);
}

TEST(AtomicFile, FailureLeavesTargetUntouchedAndNamesTheFile) {
  test::TempDir tmp;
  try {
    WriteFileAtomic(tmp / "no-such-dir" / "x.json", "data");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no-such-dir/x.json"));
  }
  EXPECT_THROW(ReadFileToString(tmp / "absent"), Error);
}

}  // namespace
}  // namespace panopose
