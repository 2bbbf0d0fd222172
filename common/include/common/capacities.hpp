#pragma once
/// @file
/// Every fixed capacity of the firmware, in one place. Buffers anywhere in the
/// code are sized from these constants; nothing else fixes a size. Changing a
/// value here changes RAM use (see the README's memory table).

#include <cstddef>

namespace radavoid {

// --- Frame geometry (run-time configuration inside these bounds) -----------
inline constexpr std::size_t kMinChirpsPerFrame = 8;
inline constexpr std::size_t kMaxChirpsPerFrame = 64;
inline constexpr std::size_t kMinSamplesPerChirp = 32;
inline constexpr std::size_t kMaxSamplesPerChirp = 256;
/// Receive antennas of the BGT24MTR12 (Position2Go has two).
inline constexpr std::size_t kNumRx = 2;
/// Real ADC channels per chirp: RX1 I, RX1 Q, RX2 I, RX2 Q.
inline constexpr std::size_t kNumAdcChannels = 2 * kNumRx;
/// Largest raw frame in ADC codes.
inline constexpr std::size_t kMaxFrameCodes = kMaxChirpsPerFrame * kMaxSamplesPerChirp * kNumAdcChannels;

// --- Detection, tracking ----------------------------------------------------
/// Detections reported per frame (the tracker's input list).
inline constexpr std::size_t kMaxDetections = 32;
// --- Part "near" of issue 16: the TX-to-RX leakage guard (dsp/range_stage.hpp)
/// Range bins from 0 whose zero-Doppler detections the leakage guard checks:
/// the remainder of a 0.25 m path after the per-chirp mean is 12, 22, 11 and
/// -4 dB over its chirp mean's power in bins 0..3 (Hann, 64 samples).
inline constexpr std::size_t kLeakageGuardBins = 4;
/// Range bins from 0 out of whose Doppler 0 and +-1 cells the predicted
/// leakage is subtracted before the CFAR scan (part "leak" of issue 16): that
/// remainder in bins 4 and 5 is still -13 and -19 dB from bin 1's (12 and 6 dB
/// over the board's noise with f763d0d2's chirp means).
inline constexpr std::size_t kLeakageMapBins = 6;
/// Tracks kept by the tracker (tentative and confirmed together).
inline constexpr std::size_t kMaxTracks = 16;

// --- DSP (dsp/) ---------------------------------------------------------------
/// Largest FFT (range FFT with zero padding: samples x padding <= this).
inline constexpr std::size_t kMaxRangeFftPoints = 512;
/// Zero padding factors of the range FFT: 1, 2 or 4.
inline constexpr std::size_t kMaxRangeZeroPadding = 4;
/// Smallest Doppler FFT (fewer chirps are zero-padded to it).
inline constexpr std::size_t kMinDopplerFftPoints = 16;
/// Range bins kept for the Doppler stage (min..max range plus one margin bin
/// each side); bounds the range-Doppler cube.
inline constexpr std::size_t kMaxDetectorRangeBins = 128;
/// CFAR training cells around a cell under test.
inline constexpr std::size_t kMaxCfarTrainingCells = 32;
// --- Tracking (tracking/) -------------------------------------------------
/// Rows of the association problem: one per track.
inline constexpr std::size_t kMaxAssignmentRows = kMaxTracks;
/// Columns of the association cost matrix (docs/method.md section 3): every
/// detection, then one missed-detection column per track.
inline constexpr std::size_t kMaxAssignmentCols = kMaxDetections + kMaxTracks;
/// RANSAC hypotheses of the radar-only ego-velocity estimator (upper bound of
/// its run-time configuration).
inline constexpr std::size_t kMaxEgoRansacIterations = 64;

// --- Flight-controller link -------------------------------------------------
/// RC channels in one MSP_SET_RAW_RC (Betaflight rejects more than 18).
inline constexpr std::size_t kMaxRcChannels = 18;
/// Largest MSP payload accepted from the flight controller (Betaflight's
/// input buffer is 192 bytes; jumbo replies larger than this are rejected).
inline constexpr std::size_t kMaxMspPayload = 192;
/// Largest MSP frame the link ever writes (v2 over v1 around the largest
/// request payload, MSP_SET_RAW_RC with kMaxRcChannels channels: 6 + 9 + 36).
inline constexpr std::size_t kMaxMspTxFrame = 64;
/// Upper bound of the configurable frame budget (frames per second to the FC;
/// a real FC handles one MSP frame per 10 ms serial task run).
inline constexpr std::size_t kMaxMspFramesPerSecond = 100;
/// Characters kept of the FC's version string (Betaflight's MSP_FC_VERSION).
inline constexpr std::size_t kMaxFcVersionString = 24;
// part msp (issue 18: the override switch on every FC layout)
/// Boxes (modes) the link can read the state of: positions in MSP_BOXIDS
/// beyond this are not read (iNav 9 lists up to 64 boxes, its
/// MSP2_INAV_STATUS carries 64 bits; Betaflight's MSP_STATUS carries up to
/// 32 + 15 x 8 = 152 flight-mode bits).
inline constexpr std::size_t kMaxFcBoxes = 152;

// --- Log stream -------------------------------------------------------------
/// Health counters in one health record.
inline constexpr std::size_t kMaxHealthCounters = 44;
/// Characters of one event message (handshake result, fault reason, ...).
inline constexpr std::size_t kMaxLogEventChars = 120;

// --- Configuration text (key = value) --------------------------------------
/// Longest configuration text accepted in one load (file or serial command).
inline constexpr std::size_t kMaxConfigTextBytes = 8192;
/// Longest line; longer lines are rejected, not cut.
inline constexpr std::size_t kMaxConfigLineChars = 160;
/// Errors kept in one report (more are counted).
inline constexpr std::size_t kMaxConfigErrors = 8;

// --- World model (tracking/world_model.hpp), issue 17 ----------------------
/// Objects (remembered tracks) kept in the world frame, in view or not.
inline constexpr std::size_t kMaxWorldObjects = 16;
/// World-aligned polar sectors of the occupancy round the vehicle (10 degrees each).
inline constexpr std::size_t kWorldSectors = 36;
/// Obstacles in the world model's view to the planner: every object and every sector's point.
inline constexpr std::size_t kMaxWorldObstacles = kMaxWorldObjects + kWorldSectors;
// Part "behind" (issue 17): discs at a mover's predicted positions (avoid_mover_headway_s).
/// Discs added along one mover's path ahead of it.
inline constexpr std::size_t kPlannerMoverFrontDiscs = 2;
/// Such discs per step at most (four movers' worth).
inline constexpr std::size_t kMaxPlannerMoverFronts = 4 * kPlannerMoverFrontDiscs;
/// Obstacles the planner checks: the view's, plus one filling the gap between
/// each pair of neighbouring sector points (a wall stays one obstacle), plus
/// the movers' front discs.
inline constexpr std::size_t kMaxPlannerObstacles = kMaxWorldObstacles + kWorldSectors + kMaxPlannerMoverFronts;
/// Obstacles (the nearest first) that add cone-edge candidates to the planner's choice.
inline constexpr std::size_t kMaxPlannerConeObstacles = 24;
// --- Avoidance -----------------------------------------------------------------
/// Directions sampled on the boundary of the reachable velocity set per step.
inline constexpr std::size_t kAvoidanceRingSamples = 16;
/// Candidate velocities the planner scores per step when the desired one is
/// not admissible: braking, holding, a speed ladder of 3 along the desired
/// direction, the ring, and two cone-edge (or escape) velocities for each of
/// the nearest kMaxPlannerConeObstacles obstacles in the way, and one blind
/// escape (avoid_blind_escape) from the nearest one the vehicle is inside.
inline constexpr std::size_t kMaxAvoidanceCandidates = 5 + kAvoidanceRingSamples + 2 * kMaxPlannerConeObstacles + 1;
/// Part "plan" (issue 17): directions of the planner's way-round fan on the
/// world model (the desired direction and 12 either side, 7.5 degrees apart).
inline constexpr std::size_t kPlannerGuideDirections = 25;
/// Part "gap" (issue 17): openings (a gap between two static obstacles, or a
/// wall's end) the planner's gap guide checks for a clear passage per step,
/// the best first.
inline constexpr std::size_t kMaxPlannerGapCandidates = 8;
/// avoid_growth_pass: occupancy points whose sigma growth holds the vehicle
/// checked pairwise per step for a passage (two on opposite sides); more are
/// left out (their growth escaped as without the key).
inline constexpr std::size_t kPlannerGrowthPoints = 16;
/// avoid_passage_open: the nearest occupancy points (and fills) searched
/// pairwise per step for openings between two of them; the openings kept
/// (the first found); the points beyond are not searched (their growth stays).
inline constexpr std::size_t kPlannerPassagePoints = 16;
inline constexpr std::size_t kPlannerPassageOpenings = 4;
/// Exact libccd checks per planner step (each a few thousand instructions);
/// beyond this an undecided check counts as a collision (conservative).
inline constexpr std::size_t kMaxCcdChecksPerStep = 24;
// --- Board drivers (hal/xmc4700) --------------------------------------------
/// Software transmit buffer of a USIC UART, in front of its hardware FIFO:
/// room for a few MSP frames (the largest is 6 + kMaxMspPayload + 3 bytes).
inline constexpr std::size_t kUartTxBufferBytes = 512;
/// Software receive buffer of a USIC UART.
inline constexpr std::size_t kUartRxBufferBytes = 256;
/// ADC codes in each of the two acquisition frame buffers on the board and
/// in the DMA landing buffer (32 KiB each, 96 KiB of DSRAM2's 128 KiB): e.g.
/// 32 chirps x 128 samples x 4 channels. Buffers of kMaxFrameCodes (128 KiB
/// each) do not fit in the XMC4700's RAM, so configurations with more codes
/// per frame are refused by the board's front end.
inline constexpr std::size_t kAcquisitionFrameCodes = 16384;
static_assert(kAcquisitionFrameCodes <= kMaxFrameCodes);

// --- Host link: configuration command, raw-frame recording (firmware/hostlink)
/// Longest command text from the host ("set " + one configuration line).
inline constexpr std::size_t kMaxHostCommandChars = 200;
/// Longest reply text to the host (the health reply is the longest: every
/// health counter with a 10-digit value; host_commands.cpp checks it fits).
inline constexpr std::size_t kMaxHostReplyChars = 1100;
/// Bytes taken from the host-link port per main-loop turn (a command frame
/// is at most about 210 bytes; the rest waits in the port's receive buffer).
inline constexpr std::size_t kHostRxBytesPerStep = 256;
/// Largest frame the raw-frame recorder sends (the board's acquisition
/// buffers): 24 600 bytes of stock frame message per frame at most.
inline constexpr std::size_t kMaxRecordedFrameCodes = kAcquisitionFrameCodes;
// --- USB CDC host link (hal/usb, hal/xmc4700 USB0) ------------------------------
/// Bytes queued for the bulk IN endpoint (device to host); a full buffer
/// refuses writes (counted), never blocks. Sized so that one whole raw-frame
/// message of the default 16 x 64 frame (18-byte header + 4096 samples of 12
/// bits + 6 framing bytes = 6 168 bytes) fits in one all-or-nothing write.
inline constexpr std::size_t kUsbCdcTxBufferBytes = 8192;
/// Bytes received from the bulk OUT endpoint and not yet read. The OUT
/// endpoint is re-armed only while two packets fit (NAK flow control).
inline constexpr std::size_t kUsbCdcRxBufferBytes = 512;
/// Characters of one configurable string descriptor (ASCII; sent as UTF-16LE,
/// 2 + 2 x 31 = 64 bytes: one full-speed control packet).
inline constexpr std::size_t kUsbMaxStringChars = 31;
static_assert(kUsbCdcTxBufferBytes >= 18U + (16U * 64U * 4U * 12U) / 8U + 6U, "a default raw frame in one write");

static_assert((kMaxSamplesPerChirp & (kMaxSamplesPerChirp - 1)) == 0, "power of two");
static_assert((kMaxChirpsPerFrame & (kMaxChirpsPerFrame - 1)) == 0, "power of two");
static_assert(kMinChirpsPerFrame <= kMaxChirpsPerFrame);
static_assert(kMinSamplesPerChirp <= kMaxSamplesPerChirp);

}  // namespace radavoid
