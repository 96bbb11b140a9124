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

/// Reads the whole file. Throws std::runtime_error naming the path when it cannot be opened or read.
std::string read_file(const std::string& path);

}  // namespace mcnn::io
