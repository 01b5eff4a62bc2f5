// ph::Error and SourceLocation formatting.
#include "core/error.h"

namespace ph {

std::string SourceLocation::ToString() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

Error::Error(const std::string& message) : std::runtime_error(message), message_(message) {}

Error::Error(SourceLocation where, const std::string& message)
    : std::runtime_error(where.ToString() + ": " + message),
      where_(std::move(where)),
      message_(message) {}

}  // namespace ph
