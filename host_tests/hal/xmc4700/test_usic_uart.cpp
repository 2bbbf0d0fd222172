// The USIC UART at the register level: baud-rate registers against the
// formula, the FIFO hand-over, all-or-nothing writes and receive counters.
#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/usic_uart.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using emulator::RegisterFile;

constexpr std::uintptr_t kBase = 0x48020000U;  // USIC1_CH0
const UsicUartConfig kConfig{kBase, peripheral::kUsic1, {0, 5}, 2, {0, 4}, 3, 115200U, 144'000'000U, 0, 1};

// A model of the channel's FIFOs: IN[0] writes fill the TX FIFO (16 deep,
// drained only when the test says so), OUTR reads pop the RX queue.
struct Channel {
  std::vector<std::uint8_t> sent;
  std::size_t tx_level = 0;
  std::deque<std::uint8_t> rx;
  bool data_lost = false;
  void install() {
    RegisterFile::get().read_hook = [this](std::uintptr_t a) -> std::optional<std::uint32_t> {
      if (a == kBase + 0x114U) {  // TRBSR
        std::uint32_t v = 0;
        if (rx.empty()) v |= 1U << 3U;
        if (tx_level >= 16U) v |= 1U << 12U;
        return v;
      }
      if (a == kBase + 0x11CU) {  // OUTR
        const std::uint8_t b = rx.front();
        rx.pop_front();
        return b;
      }
      if (a == kBase + 0x48U) return data_lost ? (1U << 11U) : 0U;  // PSR
      return std::nullopt;
    };
  }
  void collect() {
    auto& rf = RegisterFile::get();
    sent.clear();
    tx_level = 0;
    for (const auto& x : rf.log) {
      if (x.kind == emulator::Access::Kind::kWrite && x.address == kBase + 0x180U) {
        sent.push_back(static_cast<std::uint8_t>(x.value));
      }
    }
  }
};

class Uart : public ::testing::Test {
 protected:
  void SetUp() override {
    RegisterFile::get().reset();
    ch.install();
  }
  Channel ch;
};

TEST(UartDivider, RegistersGiveTheBaudRateFromTheFormula) {
  for (const std::uint32_t baud : {9600U, 115200U, 230400U, 921600U}) {
    const UartDivider d = uart_divider(144'000'000U, baud);
    ASSERT_GT(d.step, 0U);
    ASSERT_LE(d.step, 1023U);
    ASSERT_LE(d.pdiv, 1023U);
    // baud = fPB * STEP / 1024 / (PDIV + 1) / 16, evaluated here in double.
    const double got = 144e6 * d.step / 1024.0 / (d.pdiv + 1.0) / 16.0;
    EXPECT_NEAR(got / baud, 1.0, 0.001) << baud;
  }
}

TEST_F(Uart, InitProgramsAsc8N1AtTheComputedDivider) {
  UsicUart uart;
  ASSERT_EQ(uart.init(kConfig), UartStatus::kOk);
  auto& rf = RegisterFile::get();
  const UartDivider d = uart_divider(144'000'000U, 115200U);
  EXPECT_EQ(rf.peek(kBase + 0x10U), (2U << 14U) | d.step);                                 // FDR fractional
  EXPECT_EQ(rf.peek(kBase + 0x14U), (15U << 10U) | (d.pdiv << 16U));                       // BRG: 16 quanta
  EXPECT_EQ(rf.peek(kBase + 0x34U), (1U << 1U) | (1U << 8U) | (7U << 16U) | (7U << 24U));  // SCTR
  EXPECT_EQ(rf.peek(kBase + 0x40U), 2U);                                                   // CCR: ASC
  EXPECT_EQ(rf.peek(kBase + 0x1CU) & 7U, 3U);                                              // DX0CR.DSEL
  EXPECT_EQ(rf.writes_to(0x50004420U), std::vector<std::uint32_t>{1U << 7U});              // PRCLR1: USIC1
  // TX pin P0.5 push-pull ALT2 = PC 0x12 in IOCR4 byte 1.
  EXPECT_EQ((rf.peek(0x48028014U) >> 11U) & 0x1FU, 0x12U);
  // The channel is switched to ASC only after it is configured.
  EXPECT_GT(rf.writes_to(kBase + 0x40U).size(), 1U);
}

TEST_F(Uart, WriteMovesBytesIntoTheFifoInOrder) {
  UsicUart uart;
  ASSERT_EQ(uart.init(kConfig), UartStatus::kOk);
  const std::vector<std::uint8_t> msg{'$', 'M', '<', 0, 100, 100};
  EXPECT_EQ(uart.write(msg), SerialStatus::kOk);
  ch.collect();
  EXPECT_EQ(ch.sent, msg);
  EXPECT_EQ(uart.stats().bytes_written, 6U);
  EXPECT_EQ(RegisterFile::get().irq_saves, RegisterFile::get().irq_restores);
}

TEST_F(Uart, FullFifoKeepsTheRestForTheInterrupt) {
  UsicUart uart;
  ASSERT_EQ(uart.init(kConfig), UartStatus::kOk);
  std::size_t fifo = 0;
  RegisterFile::get().read_hook = [&](std::uintptr_t a) -> std::optional<std::uint32_t> {
    if (a == kBase + 0x114U) return (fifo >= 16U ? (1U << 12U) : 0U) | (1U << 3U);
    if (a == kBase + 0x48U) return 0U;
    return std::nullopt;
  };
  RegisterFile::get().log.clear();
  std::vector<std::uint8_t> msg(40);
  for (std::size_t i = 0; i < msg.size(); ++i) msg[i] = static_cast<std::uint8_t>(i);
  // Count FIFO writes as they happen.
  auto count = [&] {
    fifo = 0;
    for (const auto& x : RegisterFile::get().log) {
      if (x.kind == emulator::Access::Kind::kWrite && x.address == kBase + 0x180U) ++fifo;
    }
  };
  // The hook sees `fifo` only through count(); emulate by writing in two steps.
  ASSERT_EQ(uart.write(std::span(msg).first(16)), SerialStatus::kOk);
  count();
  EXPECT_EQ(fifo, 16U);
  ASSERT_EQ(uart.write(std::span(msg).subspan(16)), SerialStatus::kOk);
  count();
  EXPECT_EQ(fifo, 16U);  // FIFO full: nothing more was pushed
  EXPECT_EQ(uart.tx_free(), kUartTxBufferBytes - 24U);
  fifo = 0;  // the hardware sent everything
  uart.on_interrupt();
  EXPECT_EQ(uart.tx_free(), kUartTxBufferBytes);
}

TEST_F(Uart, WriteIsAllOrNothing) {
  UsicUart uart;
  ASSERT_EQ(uart.init(kConfig), UartStatus::kOk);
  RegisterFile::get().read_hook = [](std::uintptr_t a) -> std::optional<std::uint32_t> {
    if (a == kBase + 0x114U) return (1U << 12U) | (1U << 3U);  // FIFO stays full
    if (a == kBase + 0x48U) return 0U;
    return std::nullopt;
  };
  std::vector<std::uint8_t> big(kUartTxBufferBytes - 10U, 0x55);
  ASSERT_EQ(uart.write(big), SerialStatus::kOk);
  const std::vector<std::uint8_t> frame(11, 0xAA);
  EXPECT_EQ(uart.write(frame), SerialStatus::kWouldBlock);
  EXPECT_EQ(uart.tx_free(), 10U);
  EXPECT_EQ(uart.stats().writes_refused, 1U);
}

TEST_F(Uart, ReadReturnsReceivedBytesAndCountsOverflows) {
  UsicUart uart;
  ASSERT_EQ(uart.init(kConfig), UartStatus::kOk);
  ch.rx = {1, 2, 3};
  ch.data_lost = true;
  std::array<std::uint8_t, 8> out{};
  EXPECT_EQ(uart.read(out), 3U);
  EXPECT_EQ(out[0], 1U);
  EXPECT_EQ(out[2], 3U);
  EXPECT_EQ(uart.stats().rx_overflows, 1U);
  EXPECT_EQ(uart.stats().bytes_read, 3U);
  EXPECT_EQ(RegisterFile::get().writes_to(kBase + 0x4CU), std::vector<std::uint32_t>{1U << 11U});  // PSCR.DLIF
}

TEST_F(Uart, RefusesAnUnreachableBaudRate) {
  UsicUart uart;
  UsicUartConfig c = kConfig;
  c.baud_hz = 20'000'000U;
  EXPECT_EQ(uart.init(c), UartStatus::kNoDivider);
  EXPECT_EQ(uart.write(std::vector<std::uint8_t>{1}), SerialStatus::kWouldBlock);
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
