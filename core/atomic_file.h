// Writing an output file so that it is either complete or absent, never half-written.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace ph {

// A temporary name beside `path` that keeps its extension (image writers choose the format
// by it): "dir/.stem.tmpPID.ext".
std::filesystem::path TemporaryPathFor(const std::filesystem::path& path);

// Calls `write` with a temporary path beside `path`, then renames the finished file into
// place. If `write` throws or the rename fails, the temporary file is removed and a ph::Error
// naming `path` is thrown (the writer's own ph::Error passes through).
void WriteAtomically(const std::filesystem::path& path,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

// WriteAtomically for bytes already in memory.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace ph
