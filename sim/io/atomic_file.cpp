// sim/io/atomic_file.cpp — see atomic_file.h. POSIX calls (open/write/fsync/rename)
// rather than iostreams: errors keep their errno, and fsync needs the descriptor.
#include "sim/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace skyisle::sim {

AtomicFile::AtomicFile(std::filesystem::path path, Sync sync, FsyncFn fsync)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp"), sync_(sync), fsync_(std::move(fsync)) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw FileError(path_.string() + ": cannot create temporary file " + tmp_.filename().string() + ": " +
                    std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

int AtomicFile::sync_fd(int fd) const { return fsync_ ? fsync_(fd) : ::fsync(fd); }

void AtomicFile::fail(const char* what) {
  const std::string err = std::strerror(errno);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw FileError(path_.string() + ": " + what + ": " + err);
}

void AtomicFile::write(const void* data, size_t n) {
  if (fd_ < 0) throw FileError(path_.string() + ": write after commit");
  const auto* p = static_cast<const uint8_t*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    p += w;
    n -= size_t(w);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw FileError(path_.string() + ": committed twice");
  if (sync_ == Sync::Durable && sync_fd(fd_) != 0) fail("fsync failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw FileError(path_.string() + ": close failed: " + err);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw FileError(path_.string() + ": cannot rename " + tmp_.filename().string() + " into place: " + err);
  }
  if (sync_ == Sync::Durable) {
    // Make the rename itself durable.
    const std::filesystem::path dir = path_.has_parent_path() ? path_.parent_path() : ".";
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      sync_fd(dfd);
      ::close(dfd);
    }
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view bytes, Sync sync,
                       const FsyncFn& fsync) {
  AtomicFile f(path, sync, fsync);
  f.write(bytes.data(), bytes.size());
  f.commit();
}

void write_file_atomic(const std::filesystem::path& path, std::span<const unsigned char> bytes, Sync sync,
                       const FsyncFn& fsync) {
  AtomicFile f(path, sync, fsync);
  f.write(bytes.data(), bytes.size());
  f.commit();
}

}  // namespace skyisle::sim
