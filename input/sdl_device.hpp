// An SDL pad or joystick opened by device index, as the joystick pilot and the rumble sink hold one. SDL's
// headers stay in the .cpp files: its handle types are declared here as SDL declares them.
#pragma once

#include <cstdint>

struct _SDL_GameController;
struct _SDL_Joystick;

namespace pav::input {

/// A device by index (as `pavtrainer devices` numbers them): a game controller when SDL has a mapping for it,
/// else a raw joystick. The owner calls close() while SDL's joystick subsystem is up; the destructor does
/// not (an owner may quit the subsystem first, which closes what is open).
struct SdlDevice {
  _SDL_GameController* pad = nullptr;
  _SDL_Joystick* stick = nullptr;  // the raw joystick, or the pad's own
  std::int32_t instance = -1;      // SDL's instance id (SDL_JoystickID); -1: not open (unplugged)

  /// Closes what is open, then opens device `index`; false (nothing open) when SDL cannot.
  bool open(int index);
  void close();
};

}  // namespace pav::input
