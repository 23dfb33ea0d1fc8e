// The one list splitter against hand-written cases: empty pieces kept, the separator never in a piece.
#include "core/text.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>

using pav::core::exactText;
using pav::core::splitAt;
using V = std::vector<std::string>;

TEST_CASE("splitAt: every piece between separators, empty ones kept", "[unit]") {
  CHECK(splitAt("10,20,30", ',') == V{"10", "20", "30"});
  CHECK(splitAt("a,,b", ',') == V{"a", "", "b"});
  CHECK(splitAt("", ',') == V{""});
  CHECK(splitAt("a,", ',') == V{"a", ""});
  CHECK(splitAt(",a", ',') == V{"", "a"});
  CHECK(splitAt("no separator", ',') == V{"no separator"});
  CHECK(splitAt("/usr/bin::/bin", ':') == V{"/usr/bin", "", "/bin"});
}

TEST_CASE("exactText: the shortest text that reads back as the same double", "[unit]") {
  for (const double v : {0.1, 12.345678901234567, 1e300, -0.0, 30.0, 5e-324}) {
    const std::string t = exactText(v);
    CHECK(std::strtod(t.c_str(), nullptr) == v);  // stod refuses a subnormal (ERANGE)
  }
  CHECK(exactText(30.0) == "30");
  CHECK(exactText(0.1) == "0.1");
}
