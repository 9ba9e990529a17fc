#pragma once

#include <cstdio>
#include <exception>
#include <new>

#include "twintag/common/errors.h"

namespace twintag::apps {

inline constexpr int kExitOk = 0;
inline constexpr int kExitJobFailed = 1;
inline constexpr int kExitBadInput = 2;

template <typename Body>
int GuardedRun(const char* command, Body&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "twintag %s: error: %s\n", command, e.what());
    return kExitBadInput;
  } catch (const JobError& e) {
    std::fprintf(stderr, "twintag %s: failed: %s\n", command, e.what());
    return kExitJobFailed;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "twintag %s: failed: out of memory\n", command);
    return kExitJobFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "twintag %s: failed: %s\n", command, e.what());
    return kExitJobFailed;
  }
}

}  // namespace twintag::apps
