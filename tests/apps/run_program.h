// Runs a shell command or the pianohands program as a user would, its output into a log, for
// the tests of the subcommands. PH_PIANOHANDS (the program's path) is defined per test target.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace ph::testing {

// The command's exit status as std::system gives it (0 on success); stdout and stderr go to log.
inline int RunShell(const std::string& command, const std::filesystem::path& log) {
  return std::system((command + " > " + log.string() + " 2>&1").c_str());
}

#ifdef PH_PIANOHANDS
// `pianohands ARGS`, its output into log.
inline int RunProgram(const std::string& args, const std::filesystem::path& log) {
  return RunShell(std::string(PH_PIANOHANDS) + " " + args, log);
}
#endif

}  // namespace ph::testing
