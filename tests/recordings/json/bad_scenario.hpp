// The check of a table of bad scenario files, for the scenario readers' tests.
#pragma once

#include <catch2/catch.hpp>
#include <string>

#include "recordings/json/scenario_file.hpp"
#include "recordings/scenario/config_error.hpp"

namespace pav::test {

// Every case (name, text, field, value) written by `write(name, text)` fails to load with a ConfigError
// whose message names the file, the field and the value.
template <class Cases, class Write>
void requireBadScenarios(const Cases& cases, Write write) {
  using Catch::Contains;
  for (const auto& c : cases) {
    const std::string path = write(c.name, c.text);
    INFO(c.name);
    REQUIRE_THROWS_AS(pav::recordings::loadScenario(path), pav::recordings::ConfigError);
    REQUIRE_THROWS_WITH(pav::recordings::loadScenario(path),
                        Contains(path) && Contains(c.field) && Contains(c.value));
  }
}

}  // namespace pav::test
