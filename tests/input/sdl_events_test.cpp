// The SDL event pump with events pushed by hand: no device, no window, no video driver.
#include "input/sdl_events.hpp"

#include <SDL.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <stdexcept>
#include <vector>

using pav::input::SdlEventPump;
using pav::input::SdlEvents;

namespace {

// The test's own reference on SDL's event subsystem, so it can push events before the pump starts SDL.
struct SdlEventsOnly {
  SdlEventsOnly() {
    ::unsetenv("SDL_VIDEODRIVER");
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    REQUIRE(SDL_InitSubSystem(SDL_INIT_EVENTS) == 0);
  }
  ~SdlEventsOnly() { SDL_QuitSubSystem(SDL_INIT_EVENTS); }
};

void push(Uint32 type) {
  SDL_Event e;
  SDL_zero(e);
  e.type = type;
  REQUIRE(SDL_PushEvent(&e) == 1);
}

}  // namespace

TEST_CASE("the pump hands each subscriber the events of its groups, and only those", "[functional]") {
  SdlEventsOnly sdl;
  SdlEventPump pump;
  std::vector<Uint32> pads, windows, both;
  auto a = pump.subscribe({SdlEvents::kPads}, [&](const SDL_Event& e) { pads.push_back(e.type); });
  auto b = pump.subscribe({SdlEvents::kWindow}, [&](const SDL_Event& e) { windows.push_back(e.type); });
  auto c = pump.subscribe({SdlEvents::kPads, SdlEvents::kWindow},
                          [&](const SDL_Event& e) { both.push_back(e.type); });
  for (Uint32 t : {Uint32{SDL_JOYDEVICEADDED}, Uint32{SDL_WINDOWEVENT}, Uint32{SDL_CONTROLLERAXISMOTION},
                   Uint32{SDL_KEYDOWN}, Uint32{SDL_USEREVENT}, Uint32{SDL_JOYDEVICEREMOVED}}) {
    push(t);
  }
  pump.pump();
  CHECK(pads == std::vector<Uint32>{SDL_JOYDEVICEADDED, SDL_CONTROLLERAXISMOTION, SDL_JOYDEVICEREMOVED});
  CHECK(windows == std::vector<Uint32>{SDL_WINDOWEVENT});
  CHECK(both == std::vector<Uint32>{SDL_JOYDEVICEADDED, SDL_WINDOWEVENT, SDL_CONTROLLERAXISMOTION,
                                    SDL_JOYDEVICEREMOVED});
  CHECK(pump.dropped() == 2);  // the key and the user event: nobody's
  CHECK(pump.delivered() == 8);
  SDL_Event left;
  CHECK(SDL_PeepEvents(&left, 1, SDL_PEEKEVENT, SDL_FIRSTEVENT, SDL_LASTEVENT) == 0);
}

TEST_CASE("a subscription ends with its handle, also from inside a handler, a throwing handler is counted",
          "[functional]") {
  SdlEventsOnly sdl;
  SdlEventPump pump;
  int first = 0, second = 0;
  SdlEventPump::Subscription b;
  auto a = pump.subscribe({SdlEvents::kUser}, [&](const SDL_Event&) {
    ++first;
    b.reset();  // the next subscriber must not get this event any more
  });
  b = pump.subscribe({SdlEvents::kUser}, [&](const SDL_Event&) { ++second; });
  push(SDL_USEREVENT);
  push(SDL_USEREVENT);
  pump.pump();
  CHECK(first == 2);
  CHECK(second == 0);

  a.reset();
  push(SDL_USEREVENT);
  pump.pump();  // no subscribers: SDL's queue is left alone
  SDL_Event left;
  CHECK(SDL_PeepEvents(&left, 1, SDL_PEEKEVENT, SDL_USEREVENT, SDL_USEREVENT) == 1);

  auto thrower =
      pump.subscribe({SdlEvents::kUser}, [](const SDL_Event&) { throw std::runtime_error("bad handler"); });
  int after = 0;
  auto next = pump.subscribe({SdlEvents::kUser}, [&](const SDL_Event&) { ++after; });
  CHECK_NOTHROW(pump.pump());
  CHECK(pump.handler_errors() == 1);
  CHECK(after == 1);  // the others still get the event
}
