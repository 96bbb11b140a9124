#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace mcnn::io {

namespace {

/// The file a write to `path` replaces: `path` itself, or for a symbolic link (a chain of them) the
/// regular file it points to, so that the link survives and its target gets the content. Throws
/// std::runtime_error when that file exists and is not a regular file: replacing a device, FIFO,
/// socket or directory by a regular file would destroy it.
std::string write_target(const std::string& path) {
  std::string target = path;
  struct stat st {};
  for (int depth = 0; ::lstat(target.c_str(), &st) == 0 && S_ISLNK(st.st_mode); ++depth) {
    if (depth == 40)
      throw std::runtime_error(fmt::format("cannot write '{}': too many levels of symbolic links", path));
    std::string link(4096, '\0');
    const ssize_t n = ::readlink(target.c_str(), link.data(), link.size());
    if (n < 0) throw std::runtime_error(fmt::format("cannot write '{}' (readlink): {}", path, std::strerror(errno)));
    link.resize(static_cast<std::size_t>(n));
    if (!link.empty() && link[0] != '/') {
      const std::size_t slash = target.rfind('/');
      if (slash != std::string::npos) link = target.substr(0, slash + 1) + link;
    }
    target = link;
  }
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    throw std::runtime_error(
        fmt::format("cannot write '{}': it exists and is not a regular file (a directory, device, FIFO or socket); "
                    "refusing to replace it",
                    path));
  }
  return target;
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(write_target(path)), tmp_(path_ + ".tmp.XXXXXX") {
  fd_ = ::mkstemp(tmp_.data());
  if (fd_ < 0)
    throw std::runtime_error(
        fmt::format("cannot create a temporary file next to '{}': {}", path_, std::strerror(errno)));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::fail(const char* what) {
  const int err = errno;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(tmp_.c_str());
  throw std::runtime_error(fmt::format("cannot write '{}' ({}): {}", path_, what, std::strerror(err)));
}

void AtomicFileWriter::write(std::string_view data) {
  if (fd_ < 0) throw std::logic_error(fmt::format("'{}': written after commit or failure", path_));
  const char* p = data.data();
  std::size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw std::logic_error(fmt::format("'{}': committed twice or after a failure", path_));
  if (::fchmod(fd_, 0644) != 0) fail("chmod");
  if (::fsync(fd_) != 0) fail("fsync");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw std::runtime_error(fmt::format("cannot write '{}' (close): {}", path_, std::strerror(err)));
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    throw std::runtime_error(fmt::format("cannot write '{}' (rename): {}", path_, std::strerror(err)));
  }
}

void write_file_atomically(const std::string& path, std::string_view content) {
  AtomicFileWriter out(path);
  out.write(content);
  out.commit();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}': {}", path, std::strerror(errno)));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error(fmt::format("cannot read '{}'", path));
  return ss.str();
}

}  // namespace mcnn::io
