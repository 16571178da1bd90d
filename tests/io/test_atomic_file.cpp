// Atomic output: complete files appear only on success; failures leave nothing behind.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/atomic_file.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;
using test_support::slurp;

TEST(AtomicFile, WritesCompleteFileOnCommit) {
  ScratchDir dir;
  write_atomically(dir / "out.txt", [](std::ostream& os) { os << "hello\n"; });
  EXPECT_EQ(slurp(dir / "out.txt"), "hello\n");
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left
}

TEST(AtomicFile, ExceptionLeavesNoFileAndKeepsOldContent) {
  ScratchDir dir;
  const auto failing = [](std::ostream& os) {
    os << "partial";
    throw std::runtime_error("boom");
  };
  EXPECT_THROW(write_atomically(dir / "new.txt", failing), std::runtime_error);
  EXPECT_EQ(dir.entries(), 0u);
  write_atomically(dir / "old.txt", [](std::ostream& os) { os << "old"; });
  EXPECT_THROW(write_atomically(dir / "old.txt", failing), std::runtime_error);
  EXPECT_EQ(slurp(dir / "old.txt"), "old");
  EXPECT_EQ(dir.entries(), 1u);
}

TEST(AtomicFile, UncommittedFileIsDiscarded) {
  ScratchDir dir;
  {
    AtomicFile f(dir / "a.txt");
    f.stream() << "never committed";
    EXPECT_EQ(dir.entries(), 1u);  // the temporary
  }
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(AtomicFile, AppendModeStartsFromOldContent) {
  ScratchDir dir;
  write_atomically(dir / "t.txt", [](std::ostream& os) { os << "one\n"; });
  AtomicFile f(dir / "t.txt", AtomicFile::Mode::append);
  f.stream() << "two\n";
  EXPECT_EQ(slurp(dir / "t.txt"), "one\n");  // unchanged until commit
  f.commit();
  EXPECT_EQ(slurp(dir / "t.txt"), "one\ntwo\n");
}

TEST(AtomicFile, MissingDirectoryIsAnInputError) {
  ScratchDir dir;
  try {
    write_atomically(dir / "no" / "x.txt", [](std::ostream& os) { os << "x"; });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_EQ(dir.entries(), 0u);
}

// A PID that is no longer a live process: a child that has exited and been reaped.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}

TEST(AtomicFile, RemovesStaleTemporariesOfTheSameTarget) {
  ScratchDir dir;
  const auto touch = [&](const std::string& name) {
    test_support::spit(dir / name, "left by a killed writer");
    return dir / name;
  };
  const long dead = dead_pid();
  const long live = static_cast<long>(::getpid());
  const auto killed = touch(fmt::format(".out.txt.tmp-{}-1f-0", dead));
  const auto reused = touch(".out.txt.tmp-1-2f-0");  // PID 1 is live, but started after this
  std::filesystem::last_write_time(
      reused, std::filesystem::file_time_type::clock::now() - std::chrono::hours(24 * 365 * 60));
  const auto writing = touch(fmt::format(".out.txt.tmp-{}-3f-0", live));  // a live writer's
  const auto other = touch(fmt::format(".other.txt.tmp-{}-4f-0", dead));  // another target's
  write_atomically(dir / "out.txt", [](std::ostream& os) { os << "new\n"; });
  EXPECT_FALSE(std::filesystem::exists(killed));
  EXPECT_FALSE(std::filesystem::exists(reused));
  EXPECT_TRUE(std::filesystem::exists(writing));
  EXPECT_TRUE(std::filesystem::exists(other));
  EXPECT_EQ(slurp(dir / "out.txt"), "new\n");
}

}  // namespace
}  // namespace granmod::io
