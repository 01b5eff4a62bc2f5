// PH_CHECK: broken invariants are bugs; print the condition and abort.
#pragma once

namespace ph::internal {

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line,
                              const char* message);

}  // namespace ph::internal

// Aborts with the condition, file and line when `cond` is false. Active in every build: the
// checks guard invariants whose violation would otherwise produce silently wrong motion.
#define PH_CHECK(cond)                                                 \
  do {                                                                 \
    if (!(cond)) ::ph::internal::CheckFailed(#cond, __FILE__, __LINE__, nullptr); \
  } while (false)

// As PH_CHECK, with a message (a C string) saying what was expected.
#define PH_CHECK_MSG(cond, msg)                                        \
  do {                                                                 \
    if (!(cond)) ::ph::internal::CheckFailed(#cond, __FILE__, __LINE__, (msg)); \
  } while (false)
