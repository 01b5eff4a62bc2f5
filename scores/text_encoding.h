// Turning the bytes of an XML document (UTF-8, UTF-16 with or without BOM, Latin-1) into UTF-8,
// and byte offsets in that text into line:column.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ph::scores {

// The document as UTF-8 without a byte-order mark. UTF-16 (LE/BE) is recognised by its BOM or
// by a leading "<" and a zero byte; a document that declares UTF-16 but holds single-byte text
// (some Sibelius exports) is read as it is. Bytes that are not valid UTF-8 are read as
// Latin-1. Throws nothing: an odd-length or broken UTF-16 sequence becomes U+FFFD.
std::string ToUtf8(std::string_view bytes);

// Line and column (both from 1; the column counts characters, not bytes) of byte offsets into
// one UTF-8 text.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  // offset < 0 gives {0, 0} ("unknown"); an offset past the end gives the last position.
  void Locate(std::ptrdiff_t offset, int* line, int* column) const;

 private:
  std::string_view text_;
  std::vector<std::size_t> line_starts_;
};

}  // namespace ph::scores
