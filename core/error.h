// Input errors that carry the place in a file where they were found.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace ph {

// A place in an input file. Line and column count from 1; 0 means "not known".
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  // "file:line:col", "file:line" or "file", depending on what is known.
  std::string ToString() const;
};

// Bad input: a score, a config file, a mesh or a flag that cannot be used. The message reads
// "file:line:col: what is wrong and what to do". Each main catches it once, prints what() and
// exits non-zero. Bugs use PH_CHECK instead; expected outcomes are values.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  Error(SourceLocation where, const std::string& message);

  const std::optional<SourceLocation>& where() const { return where_; }
  // The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  std::optional<SourceLocation> where_;
  std::string message_;
};

}  // namespace ph
