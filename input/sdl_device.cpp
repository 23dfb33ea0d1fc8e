#include "input/sdl_device.hpp"

#include <SDL.h>

namespace pav::input {

bool SdlDevice::open(int index) {
  close();
  if (SDL_IsGameController(index)) {
    pad = SDL_GameControllerOpen(index);
    stick = pad ? SDL_GameControllerGetJoystick(pad) : nullptr;
  } else {
    stick = SDL_JoystickOpen(index);
  }
  if (!stick) {
    close();
    return false;
  }
  instance = SDL_JoystickInstanceID(stick);
  return true;
}

void SdlDevice::close() {
  if (pad)
    SDL_GameControllerClose(pad);
  else if (stick)
    SDL_JoystickClose(stick);
  pad = nullptr;
  stick = nullptr;
  instance = -1;
}

}  // namespace pav::input
