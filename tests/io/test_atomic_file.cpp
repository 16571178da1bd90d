// Atomic output: complete files appear only on success; failures leave nothing behind.
#include <stdexcept>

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

}  // namespace
}  // namespace granmod::io
