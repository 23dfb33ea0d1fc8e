#include "input/sdl_events.hpp"

#include <SDL.h>

#include <algorithm>
#include <cassert>
#include <stdexcept>
#include <string>

namespace pav::input {
namespace {

struct TypeRange {
  Uint32 first, last;  // inclusive
};

// SDL numbers its event types in blocks (SDL_events.h); a group is one or two blocks.
std::vector<TypeRange> rangesOf(SdlEvents group) {
  switch (group) {
    case SdlEvents::kPads:
      return {{SDL_JOYAXISMOTION, 0x6FF}};  // joystick 0x600.., controller 0x650..
    case SdlEvents::kWindow:
      return {{SDL_DISPLAYEVENT, 0x2FF}};  // display 0x150.., window and syswm 0x200..
    case SdlEvents::kKeyboard:
      return {{SDL_KEYDOWN, 0x3FF}};
    case SdlEvents::kMouse:
      return {{SDL_MOUSEMOTION, 0x4FF}};
    case SdlEvents::kApp:
      return {{SDL_QUIT, SDL_DISPLAYEVENT - 1}};
    case SdlEvents::kUser:
      return {{SDL_USEREVENT, SDL_LASTEVENT}};
  }
  return {};
}

}  // namespace

struct SdlEventPump::Entry {
  std::uint64_t id;
  std::vector<TypeRange> ranges;
  Handler handler;
  bool active = true;

  bool wants(Uint32 type) const {
    return std::any_of(ranges.begin(), ranges.end(),
                       [&](const TypeRange& r) { return type >= r.first && type <= r.last; });
  }
};

SdlEventPump::Subscription::Subscription(Subscription&& other) noexcept : pump_(other.pump_), id_(other.id_) {
  other.pump_ = nullptr;
}

SdlEventPump::Subscription& SdlEventPump::Subscription::operator=(Subscription&& other) noexcept {
  if (this != &other) {
    reset();
    pump_ = other.pump_;
    id_ = other.id_;
    other.pump_ = nullptr;
  }
  return *this;
}

SdlEventPump::Subscription::~Subscription() {
  reset();
}

void SdlEventPump::Subscription::reset() {
  if (pump_) pump_->unsubscribe(id_);
  pump_ = nullptr;
}

SdlEventPump::SdlEventPump() = default;

SdlEventPump::~SdlEventPump() {
  assert(entries_.empty() && "a subscription outlived its SdlEventPump");
  if (sdl_started_) SDL_QuitSubSystem(SDL_INIT_EVENTS);
}

SdlEventPump::Subscription SdlEventPump::subscribe(std::initializer_list<SdlEvents> groups, Handler handler) {
  if (!sdl_started_) {
    // SDL installs SIGINT/SIGTERM handlers with its event subsystem unless told not to.
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    if (SDL_InitSubSystem(SDL_INIT_EVENTS) != 0) {
      throw std::runtime_error(std::string("SDL could not start its event subsystem: ") + SDL_GetError());
    }
    sdl_started_ = true;
  }
  auto entry = std::make_shared<Entry>();
  entry->id = next_id_++;
  for (const SdlEvents g : groups) {
    const auto r = rangesOf(g);
    entry->ranges.insert(entry->ranges.end(), r.begin(), r.end());
  }
  entry->handler = std::move(handler);
  entries_.push_back(entry);
  return Subscription(this, entry->id);
}

void SdlEventPump::unsubscribe(std::uint64_t id) {
  for (auto& e : entries_) {
    if (e->id == id) e->active = false;  // a pump() in progress holds its own copy and skips it
  }
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e->id == id; }),
                 entries_.end());
}

void SdlEventPump::pump() {
  if (entries_.empty()) return;
  SDL_Event e;
  if (!SDL_PollEvent(&e)) return;  // most control ticks: nothing queued, nothing copied
  // A handler may subscribe or unsubscribe: deliver to the subscribers as they were when the pump began.
  const auto snapshot = entries_;
  do {
    bool wanted = false;
    for (const auto& entry : snapshot) {
      if (!entry->active || !entry->wants(e.type)) continue;
      wanted = true;
      ++delivered_;
      try {
        entry->handler(e);
      } catch (...) {
        ++handler_errors_;
      }
    }
    if (!wanted) ++dropped_;
  } while (SDL_PollEvent(&e));
}

}  // namespace pav::input
