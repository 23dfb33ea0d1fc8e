// The keyboard pilot's sticks (input/keyboard_pilot.hpp): rates and centring, without SDL.
#include <catch2/catch.hpp>

#include "input/keyboard_pilot.hpp"
#include "recordings/config_error.hpp"
#include "trainer/view/hud.hpp"
#include "trainer/view/live_view.hpp"
#include "trainer/view/video.hpp"

using namespace pav;

TEST_CASE("keyboard sticks move at their rate while held and spring back to centre", "[unit]") {
  input::KeyboardConfig c;
  c.rate_per_s = 2.0;
  c.centre_per_s = 4.0;
  std::array<double, 4> s{0, 0, 0, 0};
  s = input::keyboardSticks(s, {1, -1, 0, 0}, 0.25, c);
  CHECK(s[0] == Approx(0.5));
  CHECK(s[1] == Approx(-0.5));
  CHECK(s[2] == 0.0);
  s = input::keyboardSticks(s, {1, -1, 0, 0}, 1.0, c);  // held on: the stop, no further
  CHECK(s[0] == 1.0);
  CHECK(s[1] == -1.0);
  s = input::keyboardSticks(s, {0, 0, 0, 0}, 0.125, c);  // released: back toward centre at 4/s
  CHECK(s[0] == Approx(0.5));
  CHECK(s[1] == Approx(-0.5));
  s = input::keyboardSticks(s, {0, 0, 0, 0}, 1.0, c);  // and stops there, no overshoot
  CHECK(s[0] == 0.0);
  CHECK(s[1] == 0.0);
}

TEST_CASE("view modes cycle chase, first person, top-down, and bad view and video options are refused",
          "[unit]") {
  using trainer::ViewMode;
  CHECK(trainer::nextView(ViewMode::kChase) == ViewMode::kFirstPerson);
  CHECK(trainer::nextView(ViewMode::kFirstPerson) == ViewMode::kTopDown);
  CHECK(trainer::nextView(ViewMode::kTopDown) == ViewMode::kChase);
  CHECK(trainer::parseVideoSize("1280x720") == std::pair<int, int>{1280, 720});
  CHECK_THROWS_AS(trainer::parseVideoSize("1279x720"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseVideoSize("x720"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseVideoSize("20x20"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseVideoSize("-640x480"), recordings::ConfigError);
  CHECK(trainer::parseScreenshotAt("2.5:a.png") == std::pair<double, std::string>{2.5, "a.png"});
  CHECK_THROWS_AS(trainer::parseScreenshotAt("a.png"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseScreenshotAt("-1:a.png"), recordings::ConfigError);
  CHECK_THROWS_AS(trainer::parseScreenshotAt("1:a.jpg"), recordings::ConfigError);
}
