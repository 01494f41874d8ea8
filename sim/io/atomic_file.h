// sim/io/atomic_file.h — the one way skyisle writes a file (scenarios, replays
// exports, checkpoints, run-folder files, reports, PNG frames): the bytes go to
// PATH.tmp, which is renamed over PATH only when complete, so a crash, a full
// disk or an error never leaves a half-written file at PATH (README "Files").
// Sync::Durable also fsyncs the file before the rename and the directory after
// it, so the new file survives a power loss too; Sync::RenameOnly skips both for
// output that is cheap to make again (rendered frames, hundreds per second).
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <stdexcept>
#include <string_view>

namespace skyisle::sim {

// "PATH: what failed: strerror".
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Sync : uint8_t { Durable, RenameOnly };

// The call that flushes a descriptor to disk: ::fsync unless one is given. The
// seam lets a test see that Durable syncs the file and its directory and that
// RenameOnly syncs neither (a missing fsync is otherwise invisible until a
// power loss); it returns 0 or -1 with errno set, like fsync(2).
using FsyncFn = std::function<int(int fd)>;

// A file written piece by piece (a checkpoint streamed tensor by tensor).
class AtomicFile {
 public:
  // Creates PATH.tmp (truncating a stale one). Throws FileError.
  explicit AtomicFile(std::filesystem::path path, Sync sync = Sync::Durable, FsyncFn fsync = {});
  ~AtomicFile();  // without commit(): closes and removes PATH.tmp
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(const void* data, size_t n);  // all of it, or throws FileError
  void commit();                           // [fsync], close, rename over PATH, [fsync the directory]
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, tmp_;
  Sync sync_;
  FsyncFn fsync_;  // empty: ::fsync
  int fd_ = -1;
  int sync_fd(int fd) const;
  void fail(const char* what);  // closes, removes PATH.tmp, throws
};

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes, Sync sync = Sync::Durable,
                       const FsyncFn& fsync = {});
void write_file_atomic(const std::filesystem::path& path, std::span<const unsigned char> bytes,
                       Sync sync = Sync::Durable, const FsyncFn& fsync = {});

}  // namespace skyisle::sim
