// The boundary error's message: one line whatever the bad value holds, and short.
#include "recordings/scenario/config_error.hpp"

#include <catch2/catch.hpp>
#include <string>

using pav::recordings::ConfigError;

TEST_CASE("ConfigError: a bad value's control characters are escaped, so the message stays one line",
          "[unit]") {
  const ConfigError e("exp.json", "conditions[0].name", "a\nFAKE: error\r\t\x1b[31m\x7f", "not a name");
  const std::string what = e.what();
  CHECK(what == "exp.json: conditions[0].name = a\\nFAKE: error\\r\\t\\x1b[31m\\x7f: not a name");
  CHECK(what.find('\n') == std::string::npos);
  CHECK(what.find('\x1b') == std::string::npos);
  // UTF-8 passes as it is.
  CHECK(std::string(ConfigError("f", "k", "caf\xc3\xa9", "r").what()) == "f: k = caf\xc3\xa9: r");
}

TEST_CASE("ConfigError: a long value is cut to 120 characters with its length", "[unit]") {
  const std::string what = ConfigError("f", "k", std::string(1000, 'x'), "too long").what();
  CHECK(what == "f: k = " + std::string(120, 'x') + "... (1000 characters): too long");
}
