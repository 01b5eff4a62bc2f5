// UTF-16 and Latin-1 to UTF-8 conversion and line:column lookup for score documents.
#include "scores/text_encoding.h"

#include <algorithm>
#include <cstdint>

namespace ph::scores {
namespace {

void AppendUtf8(std::uint32_t cp, std::string* out) {
  if (cp < 0x80) {
    out->push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

std::string FromUtf16(std::string_view bytes, bool little_endian) {
  std::string out;
  out.reserve(bytes.size() / 2 + 16);
  const auto unit = [&](std::size_t i) -> std::uint32_t {
    const auto a = static_cast<unsigned char>(bytes[i]);
    const auto b = static_cast<unsigned char>(bytes[i + 1]);
    return little_endian ? (a | (b << 8)) : ((a << 8) | b);
  };
  constexpr std::uint32_t kReplacement = 0xFFFD;
  std::size_t i = 0;
  while (i + 1 < bytes.size()) {
    std::uint32_t u = unit(i);
    i += 2;
    if (u >= 0xD800 && u < 0xDC00) {
      if (i + 1 < bytes.size() && unit(i) >= 0xDC00 && unit(i) < 0xE000) {
        u = 0x10000 + ((u - 0xD800) << 10) + (unit(i) - 0xDC00);
        i += 2;
      } else {
        u = kReplacement;
      }
    } else if (u >= 0xDC00 && u < 0xE000) {
      u = kReplacement;
    }
    AppendUtf8(u, &out);
  }
  if (i < bytes.size()) AppendUtf8(kReplacement, &out);
  return out;
}

bool IsValidUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int extra = c < 0x80           ? 0
                      : (c >> 5) == 0x6  ? 1
                      : (c >> 4) == 0xE  ? 2
                      : (c >> 3) == 0x1E ? 3
                                         : -1;
    if (extra < 0 || i + extra >= s.size() + (extra == 0 ? 1 : 0)) return false;
    for (int k = 1; k <= extra; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return false;
    }
    i += 1 + extra;
  }
  return true;
}

std::string FromLatin1(std::string_view s) {
  std::string out;
  out.reserve(s.size() + s.size() / 8);
  for (char c : s)
    AppendUtf8(static_cast<unsigned char>(c), &out);
  return out;
}

}  // namespace

std::string ToUtf8(std::string_view bytes) {
  const auto at = [&](std::size_t i) {
    return i < bytes.size() ? static_cast<unsigned char>(bytes[i]) : 0x100u;
  };
  if (at(0) == 0xEF && at(1) == 0xBB && at(2) == 0xBF) bytes.remove_prefix(3);
  if (at(0) == 0xFF && at(1) == 0xFE) return FromUtf16(bytes.substr(2), true);
  if (at(0) == 0xFE && at(1) == 0xFF) return FromUtf16(bytes.substr(2), false);
  // UTF-16 without a byte-order mark: the document starts with '<' (or white space).
  if (bytes.size() >= 2 && at(0) != 0 && at(1) == 0) return FromUtf16(bytes, true);
  if (bytes.size() >= 2 && at(0) == 0 && at(1) != 0) return FromUtf16(bytes, false);
  if (IsValidUtf8(bytes)) return std::string(bytes);
  return FromLatin1(bytes);
}

LineIndex::LineIndex(std::string_view text) : text_(text) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') line_starts_.push_back(i + 1);
  }
}

void LineIndex::Locate(std::ptrdiff_t offset, int* line, int* column) const {
  if (offset < 0) {
    *line = 0;
    *column = 0;
    return;
  }
  const auto pos = std::min(static_cast<std::size_t>(offset), text_.size());
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), pos);
  const std::size_t start = *(it - 1);
  *line = static_cast<int>(it - line_starts_.begin());
  int col = 1;
  // Columns count characters: skip UTF-8 continuation bytes.
  for (std::size_t i = start; i < pos; ++i) {
    if ((static_cast<unsigned char>(text_[i]) >> 6) != 0x2) ++col;
  }
  *column = col;
}

}  // namespace ph::scores
