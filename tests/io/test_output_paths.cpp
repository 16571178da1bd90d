// The output paths of a command, checked before any work: writable, and no two the same file.
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/output_paths.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;
using test_support::spit;
namespace fs = std::filesystem;

std::string error_of(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  try {
    check_output_paths(outputs, inputs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputPaths, SameFileThroughLinksAndSpellings) {
  ScratchDir dir;
  spit(dir / "p.data", "x");
  fs::create_hard_link(dir / "p.data", dir / "hard.data");
  fs::create_symlink("p.data", dir / "soft.data");
  fs::create_directory(dir / "sub");
  EXPECT_TRUE(same_file(dir / "p.data", dir / "hard.data"));
  EXPECT_TRUE(same_file(dir / "soft.data", dir / "p.data"));
  EXPECT_TRUE(same_file(dir / "sub" / ".." / "p.data", dir / "p.data"));
  // not there yet: the resolved directory and name
  EXPECT_TRUE(same_file(dir / "new.json", dir / "sub" / ".." / "." / "new.json"));
  EXPECT_FALSE(same_file(dir / "new.json", dir / "sub" / "new.json"));
  EXPECT_FALSE(same_file(dir / "new.json", dir / "p.data"));
  spit(dir / "copy.data", "x");
  EXPECT_FALSE(same_file(dir / "copy.data", dir / "p.data"));
}

TEST(OutputPaths, CoincidingPathsNameBothRoles) {
  ScratchDir dir;
  spit(dir / "p.data", "x");
  fs::create_hard_link(dir / "p.data", dir / "hard.data");
  const fs::path p = dir / "p.data", h = dir / "hard.data", a = dir / "a.gmp";
  EXPECT_EQ(error_of({{"--json", p}}, {{"the input packing", p}}),
            "--json and the input packing are the same file (" + p.string() + ")");
  EXPECT_EQ(
      error_of({{"--json", h}}, {{"the input packing", p}}),
      "--json and the input packing are the same file (" + h.string() + " and " + p.string() + ")");
  EXPECT_EQ(error_of({{"-o", a}, {"--json", ""}, {"--progress-file", a}}, {}),
            "-o and --progress-file are the same file (" + a.string() + ")");
  EXPECT_EQ(error_of({{"-o", a}, {"--json", dir / "a.json"}}, {{"the input packing", p}}), "");
  EXPECT_EQ(dir.entries(), 2u);  // nothing written
}

TEST(OutputPaths, UnwritableLocationsBeforeTheWork) {
  ScratchDir dir;
  fs::create_directory(dir / "sub");
  const auto message = [](const fs::path& p) { return error_of({{"--json", p}}, {}); };
  EXPECT_NE(message(dir / "no" / "x.json").find("--json: cannot write"), std::string::npos);
  EXPECT_NE(message(dir / "no" / "x.json").find("does not exist"), std::string::npos);
  EXPECT_NE(message(dir / "sub").find("is a directory"), std::string::npos);
  EXPECT_EQ(message(dir / "sub" / "x.json"), "");
  // renamed over, a FIFO (or /dev/null) would become a regular file
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  EXPECT_NE(message(dir / "fifo").find("not a regular file"), std::string::npos);
  fs::remove(dir / "fifo");
  // sysfs refuses new files even to root (whom access(2) lets write anywhere)
  std::error_code ec;
  if (fs::is_directory("/sys", ec)) {
    EXPECT_NE(message("/sys/x.json").find("directory '/sys' is not writable"), std::string::npos);
  }
  EXPECT_EQ(dir.entries(), 1u);  // the probes are gone
}

TEST(OutputPaths, DirectoryToCreate) {
  ScratchDir dir;
  spit(dir / "file", "x");
  EXPECT_NO_THROW(check_output_directory({"-o", dir / "a" / "b"}));
  EXPECT_NO_THROW(check_output_directory({"-o", dir.path()}));
  EXPECT_THROW(check_output_directory({"-o", dir / "file" / "b"}), InputError);
  EXPECT_THROW(check_output_directory({"-o", dir / "file"}), InputError);
  EXPECT_FALSE(fs::exists(dir / "a"));
}

}  // namespace
}  // namespace granmod::io
