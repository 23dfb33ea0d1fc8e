#include "core/names.hpp"

#include <catch2/catch.hpp>
#include <string>

namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr pav::core::EnumName<Colour> kColours[] = {
    {Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}, {Colour::kGreen, "lime"}};

}  // namespace

TEST_CASE("nameOf and valueOf read one table both ways, other spellings after the name", "[unit]") {
  using pav::core::nameOf;
  using pav::core::valueOf;
  CHECK(std::string(nameOf(kColours, Colour::kBlue)) == "blue");
  CHECK(std::string(nameOf(kColours, Colour::kGreen)) == "green");  // the first listed for it
  Colour c = Colour::kRed;
  CHECK(valueOf(kColours, "lime", c));
  CHECK(c == Colour::kGreen);
  CHECK_FALSE(valueOf(kColours, "purple", c));
  CHECK(c == Colour::kGreen);  // untouched
  // A value outside the enum: the fallback, or the first entry's name.
  CHECK(std::string(nameOf(kColours, static_cast<Colour>(7))) == "red");
  CHECK(std::string(nameOf(kColours, static_cast<Colour>(7), "blue")) == "blue");
  static_assert(nameOf(kColours, Colour::kBlue)[0] == 'b');
}
