// The message of the ConfigError a call throws, for the tests that check what a bad input's error names.
#pragma once

#include <string>

#include "recordings/scenario/config_error.hpp"

namespace pav::test {

/// `read()`'s ConfigError message, or "(no error)" when it throws none (which no expected text contains).
template <class Read>
std::string configErrorOf(Read read) {
  try {
    (void)read();
  } catch (const recordings::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace pav::test
