#pragma once
/// @file
/// Own fixed-point complex FFT: q15 with block floating point.
///
/// Data: packed complex q15 words (re in bits 15..0, im in 31..16), in place.
/// Forward transform X[k] = sum_n x[n] exp(-j 2 pi k n / N) (a positive
/// frequency lands in a low bin, docs/interfaces.md's convention).
/// Radix-4 decimation-in-frequency stages, plus one radix-2 stage when log2(N)
/// is odd; sizes 16..512. Before each stage the headroom of the data (measured
/// while the previous stage wrote it) decides the scaling of that stage
/// (0..3 halvings; a weak input is first shifted up), so weak inputs keep their
/// precision and strong ones never overflow: by construction no lane can
/// saturate (see fft.cpp for the bound). Twiddle products are rounded.
/// The result is X[k] / 2^block_exponent.
///
/// The same source gives bit-identical results on the host and on the
/// Cortex-M4 (dsp/simd.hpp).

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::dsp {

inline constexpr unsigned kFftMinLog2 = 4;  ///< 16 points
inline constexpr unsigned kFftMaxLog2 = 9;  ///< 512 points

enum class [[nodiscard]] FftStatus : std::uint8_t{
    kOk = 0,
    kBadSize,         ///< N is not a power of two in 16..512
    kBufferTooSmall,  ///< the span holds fewer than N words
};

/// In-place forward FFT of the first 2^log2n words of `data`.
/// `bit_reverse`: true gives natural order; false leaves the output in
/// bit-reversed order (X[k] at index bit_reverse_index(k, log2n)), which the
/// detector uses to skip the permutation. `block_exponent` receives the number
/// of halvings applied (at most 2 log2n + 1), negative when a weak block was
/// first shifted up to 3 bits of headroom. Words beyond N are never touched.
FftStatus cfft_q15(std::span<std::uint32_t> data, unsigned log2n, bool bit_reverse, int& block_exponent) noexcept;

/// The same with the input headroom already known (redundant sign bits common
/// to every lane, as dsp::simd::headroom_bits gives; 0..15): skips the input
/// scan. A wrong (too large) value voids the no-overflow guarantee.
/// Preconditions (asserted): 16 <= N <= 512, data.size() >= N.
void cfft_q15_known_headroom(std::uint32_t* data, unsigned log2n, unsigned input_headroom, bool bit_reverse,
                             int& block_exponent) noexcept;

/// One wanted output of cfft_q15_pruned: the output at bit-reversed index
/// `position` (bit_reverse_index(bin, log2n)) goes to out[slot].
struct FftOutput {
  std::uint16_t position = 0;
  std::uint16_t slot = 0;
};

/// The wanted outputs in the order cfft_q15_pruned needs (grouped by the
/// output of the last butterfly each one is) and where each group ends.
struct FftOutputPlan {
  std::span<const FftOutput> outputs{};
  std::uint16_t kind_end[4] = {};
};

/// Orders `outputs` (filled by the caller, every position < 2^log2n) for
/// cfft_q15_pruned and returns the plan over them (which refers to `outputs`).
/// Each position is replaced by its last butterfly's first word (the kind
/// says which of its outputs it is): the entries are the plan's from then on.
[[nodiscard]] FftOutputPlan plan_pruned_outputs(std::span<FftOutput> outputs, unsigned log2n) noexcept;

/// The transform of cfft_q15_known_headroom (same input rules), but its last
/// stage computes only the planned outputs, each times gain / 32768 per lane
/// ((x * gain) >> 15, floor; gain 0..32768, 32768 leaves x unchanged), and
/// writes them to out[slot] (outside data's first N words). Every output has
/// the bits of the full transform's word at that position (times the gain),
/// and `block_exponent` is the same. `data` holds intermediate values afterwards.
/// Preconditions (asserted): 16 <= N <= 512, input_headroom <= 15, 0 <= gain <= 32768.
void cfft_q15_pruned(std::uint32_t* data, unsigned log2n, unsigned input_headroom, const FftOutputPlan& plan,
                     std::int32_t gain, std::uint32_t* out, int& block_exponent) noexcept;

/// cfft_q15_pruned for a caller that makes sure of its preconditions itself
/// (the range stage: once per frame for its chirps x RX transforms, the
/// headroom and gain by construction): the same transform, without the checks.
void cfft_q15_pruned_prechecked(std::uint32_t* data, unsigned log2n, unsigned input_headroom, const FftOutputPlan& plan,
                                std::int32_t gain, std::uint32_t* out, int& block_exponent) noexcept;

/// The input of cfft_q15_pruned_windowed: N codes of each of I and Q (word
/// aligned or not: two codes are read as one word), their means in both lanes
/// of a word, and the window times 2^(16 - s): input word k is
/// ((code_i[k] - mean_i) * window[k]) >> 16 in its low lane and the same of Q
/// in its high lane (the lanes of SMULWB / SMULWT).
struct WindowedCodes {
  const std::uint16_t* codes_i = nullptr;
  const std::uint16_t* codes_q = nullptr;
  std::uint32_t mean_i2 = 0;
  std::uint32_t mean_q2 = 0;
  const std::int32_t* window = nullptr;
};

/// cfft_q15_pruned_prechecked of the words WindowedCodes describes, the
/// windowing done as the first stage reads its inputs (no pass that writes
/// them to `data` first): the same outputs, bit for bit, and the same
/// exponent. `data` holds N words of intermediate values afterwards. The
/// caller makes sure of the preconditions: 16 <= N <= 512, every input lane
/// below 2^(15 - input_headroom), input_headroom 1..3, 0 <= gain <= 32768.
void cfft_q15_pruned_windowed(const WindowedCodes& input, std::uint32_t* data, unsigned log2n, unsigned input_headroom,
                              const FftOutputPlan& plan, std::int32_t gain, std::uint32_t* out,
                              int& block_exponent) noexcept;

/// Complex q31 FFT for where q15 is not precise enough: interleaved
/// (re, im) int32 pairs, 2^log2n of them (data.size() >= 2 N), radix-2
/// decimation in frequency with the same block-floating-point rule (a stage
/// halves when the headroom is below 2 bits; no saturation possible).
/// Portable C++ only (64-bit products), hence bit-identical everywhere.
/// The result is X[k] / 2^block_exponent.
FftStatus cfft_q31(std::span<std::int32_t> data, unsigned log2n, bool bit_reverse, int& block_exponent) noexcept;

/// Index of output bin k in a bit-reversed output of 2^log2n points.
[[nodiscard]] constexpr std::uint32_t bit_reverse_index(std::uint32_t k, unsigned log2n) noexcept {
  std::uint32_t r = 0;
  for (unsigned i = 0; i < log2n; ++i) {
    r = (r << 1) | ((k >> i) & 1U);
  }
  return r;
}

/// Headroom of a block: redundant sign bits common to every lane (15 when all zero).
[[nodiscard]] unsigned block_headroom(std::span<const std::uint32_t> data) noexcept;

}  // namespace radavoid::dsp
