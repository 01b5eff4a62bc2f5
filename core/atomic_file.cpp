// Temporary-name-then-rename output files.
#include "core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include "core/error.h"

namespace ph {

namespace fs = std::filesystem;

fs::path TemporaryPathFor(const fs::path& path) {
  const std::string name =
      "." + path.stem().string() + ".tmp" + std::to_string(getpid()) + path.extension().string();
  return path.parent_path() / name;
}

void WriteAtomically(const fs::path& path, const std::function<void(const fs::path& tmp)>& write) {
  const fs::path tmp = TemporaryPathFor(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(SourceLocation{path.string()},
                "cannot rename the finished file into place: " + ec.message());
  }
}

void WriteFileAtomically(const fs::path& path, std::string_view bytes) {
  WriteAtomically(path, [&](const fs::path& tmp) {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    // The stream keeps no reason; errno from the failing write or close usually is it.
    if (!out)
      throw Error(SourceLocation{path.string()},
                  std::string("cannot write the file") +
                      (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
  });
}

}  // namespace ph
