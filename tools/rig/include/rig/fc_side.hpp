#pragma once
/// @file
/// The seam of the closed-loop rig: what answers on the firmware's FC port.
///
/// Each main-loop turn the rig sets the clock, then calls advance_to() with
/// the turn's time, then runs the firmware's turn: the FC side takes what the
/// firmware wrote to its port and puts the FC's bytes on it, up to that time.
/// Implementations: the FC model alone (sim::FcModel), the FC model flying the
/// vehicle of a scenario (sim::FlightPlant), the FC's recorded bytes of a
/// session (tools/radavoid/session.hpp), the loopback FC that answers inside
/// write() (LoopbackFcSide), nothing at all; and, for a bench on hardware, a
/// real serial link relayed to the port. Heap-free.
#include <cstdint>

namespace radavoid::rig {

class FcSide {
 public:
  FcSide(const FcSide&) = delete;
  FcSide& operator=(const FcSide&) = delete;
  /// The FC's side of the wire advanced to now_us (monotonic), before the
  /// firmware's turn at now_us.
  virtual void advance_to(std::uint64_t now_us) = 0;

 protected:
  FcSide() = default;
  ~FcSide() = default;  // never deleted through the seam (no operator delete in the heap-free images)
};

/// An FC that answers inside the port's write() (rig::LoopbackFcPort): nothing
/// happens between turns.
class LoopbackFcSide final : public FcSide {
 public:
  void advance_to(std::uint64_t /*now_us*/) override {}
};

}  // namespace radavoid::rig
