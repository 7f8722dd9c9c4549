#include "lidarclust/io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <string>

namespace lidarclust::io {

void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write) {
  std::filesystem::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw std::runtime_error(path.string() + ": write failed (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error(path.string() + ": cannot rename into place: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void WriteTextAtomically(const std::filesystem::path& path, std::string_view contents) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  });
}

namespace {

// Opens `path` positioned at its end and returns its size: the one sized read of ReadWholeFile
// and ReadWholeFileBytes. Throws std::runtime_error naming the path.
std::streamoff OpenForWholeRead(std::ifstream& in, const std::filesystem::path& path) {
  in.open(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::runtime_error(path.string() + ": cannot tell the file size");
  in.seekg(0);
  return size;
}

// Reads exactly `size` bytes into `dst`, or throws naming the path.
void ReadExactly(std::ifstream& in, char* dst, std::streamoff size,
                 const std::filesystem::path& path) {
  in.read(dst, size);
  if (in.gcount() != size) throw std::runtime_error(path.string() + ": read failed");
}

}  // namespace

std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in;
  const std::streamoff size = OpenForWholeRead(in, path);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  ReadExactly(in, bytes.data(), size, path);
  return bytes;
}

FileBytes ReadWholeFileBytes(const std::filesystem::path& path) {
  std::ifstream in;
  const std::streamoff size = OpenForWholeRead(in, path);
  FileBytes bytes;
  bytes.size = static_cast<std::size_t>(size);
  if (bytes.size == 0) return bytes;
  bytes.data = std::make_unique_for_overwrite<char[]>(bytes.size);
  ReadExactly(in, bytes.data.get(), size, path);
  return bytes;
}

std::string ReadFilePrefix(const std::filesystem::path& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  std::string bytes(max_bytes, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(max_bytes));
  if (in.bad()) throw std::runtime_error(path.string() + ": read failed");
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return bytes;
}

}  // namespace lidarclust::io
