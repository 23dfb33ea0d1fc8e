// The one list splitter against hand-written cases: empty pieces kept, the separator never in a piece.
#include "core/text.hpp"

#include <catch2/catch.hpp>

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
