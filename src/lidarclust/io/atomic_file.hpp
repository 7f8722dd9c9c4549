#pragma once
/// Outputs are written whole or not at all: to a temporary name beside the target, then renamed.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

namespace lidarclust::io {

/// Writes a file through `write` into `path.tmp-<pid>`, flushes it and renames it to `path`.
/// On any exception the temporary file is removed and the exception propagates, so `path` is
/// either the complete new file or untouched. Throws std::runtime_error naming the path.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write);

/// Writes `contents` to `path` atomically (see WriteFileAtomically).
void WriteTextAtomically(const std::filesystem::path& path, std::string_view contents);

/// Reads a whole file into a string; throws std::runtime_error naming the path if unreadable.
[[nodiscard]] std::string ReadWholeFile(const std::filesystem::path& path);

/// A file's bytes in a buffer that was not zero-filled first.
struct FileBytes {
  /// The bytes (null for an empty file).
  std::unique_ptr<char[]> data;
  /// Number of bytes.
  std::size_t size = 0;

  /// The bytes as a view.
  [[nodiscard]] std::string_view View() const { return {data.get(), size}; }
};

/// Reads a whole file as ReadWholeFile does, into storage written only by the read (zero-filling
/// a string first was a fifth of the instructions of loading a KITTI scan).
[[nodiscard]] FileBytes ReadWholeFileBytes(const std::filesystem::path& path);

/// Reads the first `max_bytes` bytes of a file (fewer if it is shorter), to tell its format;
/// throws std::runtime_error naming the path if unreadable.
[[nodiscard]] std::string ReadFilePrefix(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace lidarclust::io
