#pragma once
/// @file
/// Atomic file writing: the content goes to a temporary file in the same folder, is flushed to
/// disk, then renamed over the destination, so readers see the old file or the new one, never a
/// partial one.

#include <string>
#include <string_view>

namespace mcnn::io {

/// Writes `content` to `path` atomically. A symbolic link is written through: its regular target gets
/// the content and the link stays. A `path` that exists and is not a regular file (directory, device,
/// FIFO, socket) is refused. Throws std::runtime_error naming the path and the system error on
/// failure; the destination is then unchanged and no temporary file is left behind.
void write_file_atomically(const std::string& path, std::string_view content);

/// A file written in pieces and published atomically: the pieces go to a temporary file next to the
/// target (symbolic links written through, non-regular targets refused, as above); `commit` flushes
/// it to disk and renames it over the target. Destroyed without `commit` (an error, an interruption),
/// it removes the temporary and leaves the target as it was. Memory stays flat however much is written.
class AtomicFileWriter {
 public:
  /// Creates the temporary file (std::runtime_error naming `path` on failure).
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  /// Appends `data` (std::runtime_error naming the path, e.g. for a full disk).
  void write(std::string_view data);
  /// fsync, close and rename over the target; afterwards the writer is done.
  void commit();
  /// The file that `commit` replaces.
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void fail(const char* what);
  std::string path_, tmp_;
  int fd_ = -1;
};

/// Reads the whole file. Throws std::runtime_error naming the path when it cannot be opened or read.
std::string read_file(const std::string& path);

}  // namespace mcnn::io
