// tests/sim/test_atomic_file.cpp — the one atomic writer: complete files only,
// nothing left behind on failure or when abandoned, errors that name the path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/io/atomic_file.h"

namespace skyisle::sim {
namespace {
namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("skyisle_atomic_file_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporary) {
  const fs::path d = fresh("write");
  for (Sync s : {Sync::Durable, Sync::RenameOnly}) {
    write_file_atomic(d / "a.txt", "first");
    write_file_atomic(d / "a.txt", std::string("second\n"), s);
    EXPECT_EQ(read(d / "a.txt"), "second\n");
    const std::vector<unsigned char> bytes = {0, 1, 2, 255};
    write_file_atomic(d / "b.bin", bytes, s);
    EXPECT_EQ(read(d / "b.bin"), std::string("\0\1\2\xff", 4));
  }
  EXPECT_FALSE(fs::exists(d / "a.txt.tmp"));
  EXPECT_FALSE(fs::exists(d / "b.bin.tmp"));
}

TEST(AtomicFile, StreamedPiecesAppearOnlyOnCommit) {
  const fs::path d = fresh("stream");
  write_file_atomic(d / "c.txt", "old");
  {
    AtomicFile f(d / "c.txt");
    f.write("ne", 2);
    f.write("w", 1);
    EXPECT_EQ(read(d / "c.txt"), "old");  // the old file stays until commit
    f.commit();
    EXPECT_THROW(f.write("x", 1), FileError);
  }
  EXPECT_EQ(read(d / "c.txt"), "new");
  {
    AtomicFile f(d / "c.txt");
    f.write("half", 4);
  }  // abandoned: no commit
  EXPECT_EQ(read(d / "c.txt"), "new");
  EXPECT_FALSE(fs::exists(d / "c.txt.tmp"));
}

TEST(AtomicFile, ErrorsNameThePathAndLeaveNothing) {
  const fs::path d = fresh("errors");
  const fs::path missing = d / "no_such_dir" / "x.json";
  try {
    write_file_atomic(missing, "x");
    FAIL() << "expected a FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string() + ": cannot create temporary file"), std::string::npos)
        << e.what();
  }
  // Renaming over a directory fails after the data was written: no temporary is left.
  fs::create_directories(d / "dir_target");
  fs::create_directories(d / "dir_target" / "occupied");
  EXPECT_THROW(write_file_atomic(d / "dir_target", "x"), FileError);
  EXPECT_FALSE(fs::exists(d / "dir_target.tmp"));
}

}  // namespace
}  // namespace skyisle::sim
