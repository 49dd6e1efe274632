// Shared by the libFuzzer harnesses: the only exceptions an input may cause are the library's
// documented ones (InvalidInput for bad data, IoError for read failures). Anything else --
// InternalError, std::bad_alloc, a standard exception from deep inside -- aborts, so libFuzzer
// records the input as a finding.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fitconnect/errors.h"

namespace fitconnect::fuzz {

template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const InvalidInput&) {
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  }
}

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "fuzz: %s\n", what);
  std::abort();
}

}  // namespace fitconnect::fuzz
