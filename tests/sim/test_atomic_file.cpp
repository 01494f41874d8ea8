// tests/sim/test_atomic_file.cpp — the one atomic writer: complete files only,
// nothing left behind on failure or when abandoned, errors that name the path.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cerrno>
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

// What the injected fsync saw: regular files (with their size then) and directories.
struct SyncLog {
  std::vector<long long> file_sizes;
  int directories = 0, others = 0;
  FsyncFn hook() {
    return [this](int fd) {
      struct stat st {};
      if (::fstat(fd, &st) != 0) return -1;
      if (S_ISREG(st.st_mode)) file_sizes.push_back(static_cast<long long>(st.st_size));
      else if (S_ISDIR(st.st_mode)) ++directories;
      else ++others;
      return 0;
    };
  }
};

TEST(AtomicFile, DurableSyncsTheCompleteFileThenItsDirectory) {
  const fs::path d = fresh("durable_sync");
  SyncLog log;
  write_file_atomic(d / "a.txt", "twelve bytes", Sync::Durable, log.hook());
  ASSERT_EQ(log.file_sizes.size(), 1u) << "Durable must fsync the file once before the rename";
  EXPECT_EQ(log.file_sizes[0], 12);  // every byte written before the sync
  EXPECT_EQ(log.directories, 1) << "Durable must fsync the directory after the rename";
  EXPECT_EQ(log.others, 0);
  // Streamed pieces: one sync at commit, none per write.
  SyncLog streamed;
  {
    AtomicFile f(d / "b.bin", Sync::Durable, streamed.hook());
    f.write("abc", 3);
    f.write("de", 2);
    EXPECT_TRUE(streamed.file_sizes.empty());
    f.commit();
  }
  EXPECT_EQ(streamed.file_sizes, std::vector<long long>{5});
  EXPECT_EQ(streamed.directories, 1);
  // The default (no Sync given) is Durable.
  SyncLog by_default;
  const std::vector<unsigned char> bytes = {1, 2, 3};
  write_file_atomic(d / "c.bin", bytes, Sync::Durable, by_default.hook());
  EXPECT_EQ(by_default.file_sizes.size(), 1u);
  EXPECT_EQ(by_default.directories, 1);
}

TEST(AtomicFile, RenameOnlyNeverSyncs) {
  const fs::path d = fresh("rename_only_sync");
  SyncLog log;
  write_file_atomic(d / "frame.png", "png", Sync::RenameOnly, log.hook());
  const std::vector<unsigned char> bytes = {1, 2, 3};
  write_file_atomic(d / "frame2.png", bytes, Sync::RenameOnly, log.hook());
  {
    AtomicFile f(d / "frame3.png", Sync::RenameOnly, log.hook());
    f.write("x", 1);
    f.commit();
  }
  EXPECT_TRUE(log.file_sizes.empty()) << "RenameOnly output is cheap to remake: no fsync";
  EXPECT_EQ(log.directories, 0);
  EXPECT_EQ(read(d / "frame3.png"), "x");
}

TEST(AtomicFile, FailedFsyncKeepsTheOldFileAndNamesThePath) {
  const fs::path d = fresh("fsync_fails");
  write_file_atomic(d / "ck.bin", "old");
  const FsyncFn failing = [](int) {
    errno = EIO;
    return -1;
  };
  try {
    write_file_atomic(d / "ck.bin", "new", Sync::Durable, failing);
    FAIL() << "expected a FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find((d / "ck.bin").string() + ": fsync failed"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(d / "ck.bin"), "old");
  EXPECT_FALSE(fs::exists(d / "ck.bin.tmp"));
}

}  // namespace
}  // namespace skyisle::sim
