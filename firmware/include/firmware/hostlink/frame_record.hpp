#pragma once
/// @file
/// The raw-frame recording mode: one acquired frame as a log record of type
/// 6 (firmware/log/log_records.hpp) whose body is the stock firmware's
/// frame-data message (firmware/hostlink/ifx_frame_message.hpp), so that
/// `radavoid capture` can write those messages to a file that
/// `radavoid replay --format ifx-frames` reads.
///
///   frame = COBS(header ++ message ++ crc16) 0x00
///   header = the log record header (16 bytes: version 1, type 6, u16 record
///            count of the recorder, u32 radar frame number, u64 timestamp_us)
///   message = 0x5A, endpoint, u16 length, 18-byte frame header, the codes
///            packed 12 bits LSB first, 0xDB 0xE0 (byte for byte what
///            encode_frame_message() makes)
///
/// Real time first: the record is streamed into the port in blocks of at most
/// 255 bytes straight from the frame's codes (no frame-sized buffer), and only
/// when the port's free space holds the worst-case size of the whole record;
/// otherwise the frame is not sent and the caller counts it. Nothing waits.

#include <cstddef>
#include <cstdint>

#include "common/capacities.hpp"
#include "firmware/hostlink/ifx_frame_message.hpp"
#include "firmware/log/cobs.hpp"
#include "firmware/log/log_records.hpp"
#include "hal/radar_front_end.hpp"
#include "hal/serial_port.hpp"

namespace radavoid::fw::hostlink {

/// The endpoint number our firmware puts in its frame messages.
inline constexpr std::uint8_t kRecordEndpoint = 1;

/// Worst-case bytes on the wire of the record of a frame of `codes` codes
/// (what must be free in the port before it is sent), delimiter included.
[[nodiscard]] constexpr std::size_t frame_record_max_bytes(std::size_t codes) noexcept {
  return log::cobs_max_encoded_size(log::kHeaderBytes + frame_message_bytes(codes) + 2U) + 1U;
}

enum class [[nodiscard]] RecordStatus : std::uint8_t{
    kOk = 0,
    kNoRoom,     ///< the port's free space is smaller than the record: not sent (drop and count)
    kTooLarge,   ///< more codes than kMaxRecordedFrameCodes
    kBadFrame,   ///< geometry and code count disagree, or a code above 4095: not sent
    kPortError,  ///< the port refused a block after accepting earlier ones (a broken record; the host drops it by its
                 ///< CRC)
};

/// Streams one frame as a raw-frame record into `port`. `record_sequence`
/// goes into the record header.
RecordStatus send_frame_record(hal::SerialPort& port, const hal::RawFrame& frame,
                               std::uint16_t record_sequence) noexcept;

}  // namespace radavoid::fw::hostlink
