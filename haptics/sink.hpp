// Where a cue goes besides the session record: a gamepad's rumble motors, a force-feedback stick, the UDP
// stream. A sink is fed every control tick from the haptics component and told once when the session ends.
#pragma once

#include "haptics/law.hpp"

namespace pav::haptics {

class CueSink {
 public:
  virtual ~CueSink() = default;
  /// One control tick's cue at simulated time t_s. Never throws (a device failure is counted or said once).
  virtual void send(const Cue& cue, double t_s) = 0;
  /// The session ended (completed or aborted): outputs to zero. Called once; send() is not called after it.
  virtual void end(double t_s, bool aborted) = 0;
};

}  // namespace pav::haptics
