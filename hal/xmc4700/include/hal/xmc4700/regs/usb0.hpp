#pragma once
/// @file
/// XMC4700 USB0 (a Synopsys DWC2 "OTG" core, device mode, slave/FIFO mode,
/// on-chip full-speed PHY) and the SCU bits that power and clock it.
/// Written from the XMC4700 reference manual's USB chapter and the public
/// SVD (XMC4700.svd); only what the driver uses; names follow the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::usb0 {

inline constexpr std::uintptr_t kBase = 0x50040000U;  // docs/position2go.md, SVD USB0

// --- Core global registers --------------------------------------------------------
inline constexpr std::uintptr_t kGotgctl = kBase + 0x000U;  ///< BSesVld 19
inline constexpr std::uintptr_t kGotgint = kBase + 0x004U;  ///< SesEndDet 2 (write 1 to clear)
inline constexpr std::uintptr_t kGahbcfg = kBase + 0x008U;  ///< GlblIntrMsk 0, DMAEn 5
inline constexpr std::uintptr_t kGusbcfg = kBase + 0x00CU;  ///< TOutCal 2:0, PHYSel 6, USBTrdTim 13:10, ForceDevMode 30
inline constexpr std::uintptr_t kGrstctl =
    kBase + 0x010U;  ///< CSftRst 0, RxFFlsh 4, TxFFlsh 5, TxFNum 10:6, AHBIdle 31
inline constexpr std::uintptr_t kGintsts = kBase + 0x014U;
inline constexpr std::uintptr_t kGintmsk = kBase + 0x018U;
inline constexpr std::uintptr_t kGrxstsp = kBase + 0x020U;    ///< read pops: EPNum 3:0, BCnt 14:4, PktSts 20:17
inline constexpr std::uintptr_t kGrxfsiz = kBase + 0x024U;    ///< RxFDep 15:0 (words)
inline constexpr std::uintptr_t kGnptxfsiz = kBase + 0x028U;  ///< device: EP0 TX FIFO, start 15:0, depth 31:16
inline constexpr std::uintptr_t kGhwcfg3 = kBase + 0x04CU;    ///< DFIFODepth 31:16 (words of FIFO RAM)
[[nodiscard]] constexpr std::uintptr_t dieptxf(unsigned n) noexcept {
  return kBase + 0x104U + (n - 1U) * 4U;
}

// --- Device registers ----------------------------------------------------------------
inline constexpr std::uintptr_t kDcfg = kBase + 0x800U;  ///< DevSpd 1:0, NZStsOUTHShk 2, DevAddr 10:4
inline constexpr std::uintptr_t kDctl = kBase + 0x804U;  ///< SftDiscon 1, CGNPInNak 8, CGOUTNak 10
inline constexpr std::uintptr_t kDsts = kBase + 0x808U;  ///< SuspSts 0, EnumSpd 2:1
inline constexpr std::uintptr_t kDiepmsk = kBase + 0x810U;
inline constexpr std::uintptr_t kDoepmsk = kBase + 0x814U;
inline constexpr std::uintptr_t kDaint = kBase + 0x818U;  ///< IN EPs 15:0, OUT EPs 31:16
inline constexpr std::uintptr_t kDaintmsk = kBase + 0x81CU;
[[nodiscard]] constexpr std::uintptr_t diepctl(unsigned n) noexcept {
  return kBase + 0x900U + n * 0x20U;
}
[[nodiscard]] constexpr std::uintptr_t diepint(unsigned n) noexcept {
  return kBase + 0x908U + n * 0x20U;
}
[[nodiscard]] constexpr std::uintptr_t dieptsiz(unsigned n) noexcept {
  return kBase + 0x910U + n * 0x20U;
}
[[nodiscard]] constexpr std::uintptr_t dtxfsts(unsigned n) noexcept {
  return kBase + 0x918U + n * 0x20U;
}
[[nodiscard]] constexpr std::uintptr_t doepctl(unsigned n) noexcept {
  return kBase + 0xB00U + n * 0x20U;
}
[[nodiscard]] constexpr std::uintptr_t doepint(unsigned n) noexcept {
  return kBase + 0xB08U + n * 0x20U;
}
[[nodiscard]] constexpr std::uintptr_t doeptsiz(unsigned n) noexcept {
  return kBase + 0xB10U + n * 0x20U;
}
inline constexpr std::uintptr_t kPcgcctl = kBase + 0xE00U;  ///< StopPclk 0, GateHclk 1
/// Data FIFO n: writes push to IN endpoint n's TX FIFO; reads (any n) pop the RX FIFO.
[[nodiscard]] constexpr std::uintptr_t fifo(unsigned n) noexcept {
  return kBase + 0x1000U + n * 0x1000U;
}

inline constexpr unsigned kEndpoints = 7;  ///< EP0..EP6 in each direction

// GRSTCTL
inline constexpr std::uint32_t kGrstctlCsftrst = 1U << 0U;
inline constexpr std::uint32_t kGrstctlRxfflsh = 1U << 4U;
inline constexpr std::uint32_t kGrstctlTxfflsh = 1U << 5U;
inline constexpr unsigned kGrstctlTxfnumPos = 6U;
inline constexpr std::uint32_t kGrstctlTxfnumAll = 0x10U;
inline constexpr std::uint32_t kGrstctlAhbidle = 1U << 31U;
// GUSBCFG
inline constexpr std::uint32_t kGusbcfgPhysel = 1U << 6U;
inline constexpr unsigned kGusbcfgTrdtPos = 10U;
inline constexpr std::uint32_t kGusbcfgForceDevMode = 1U << 30U;
// GAHBCFG
inline constexpr std::uint32_t kGahbcfgGlblIntrMsk = 1U << 0U;
// GINTSTS / GINTMSK
inline constexpr std::uint32_t kIntOtg = 1U << 2U;
inline constexpr std::uint32_t kIntRxflvl = 1U << 4U;
inline constexpr std::uint32_t kIntUsbsusp = 1U << 11U;
inline constexpr std::uint32_t kIntUsbrst = 1U << 12U;
inline constexpr std::uint32_t kIntEnumdone = 1U << 13U;
inline constexpr std::uint32_t kIntIep = 1U << 18U;
inline constexpr std::uint32_t kIntOep = 1U << 19U;
inline constexpr std::uint32_t kIntSessreq = 1U << 30U;
inline constexpr std::uint32_t kIntWkup = 1U << 31U;
// GOTGCTL / GOTGINT
inline constexpr std::uint32_t kGotgctlBsesvld = 1U << 19U;
inline constexpr std::uint32_t kGotgintSesenddet = 1U << 2U;
// GRXSTSP
inline constexpr unsigned kRxstsBcntPos = 4U;
inline constexpr std::uint32_t kRxstsBcntMask = 0x7FFU;
inline constexpr unsigned kRxstsPktstsPos = 17U;
inline constexpr std::uint32_t kPktstsOutData = 2U;
inline constexpr std::uint32_t kPktstsOutDone = 3U;
inline constexpr std::uint32_t kPktstsSetupDone = 4U;
inline constexpr std::uint32_t kPktstsSetupData = 6U;
// DCFG / DCTL
inline constexpr std::uint32_t kDcfgDevspdFs48 = 3U;
inline constexpr std::uint32_t kDcfgNzstsouthshk = 1U << 2U;
inline constexpr unsigned kDcfgDevaddrPos = 4U;
inline constexpr std::uint32_t kDcfgDevaddrMask = 0x7FU << kDcfgDevaddrPos;
inline constexpr std::uint32_t kDctlSftdiscon = 1U << 1U;
inline constexpr std::uint32_t kDctlCgnpinnak = 1U << 8U;
inline constexpr std::uint32_t kDctlCgoutnak = 1U << 10U;
// DxEPCTL
inline constexpr std::uint32_t kEpctlMpsMask = 0x7FFU;
inline constexpr std::uint32_t kEpctlUsbactep = 1U << 15U;
inline constexpr unsigned kEpctlTypePos = 18U;
inline constexpr std::uint32_t kEpctlStall = 1U << 21U;
inline constexpr unsigned kEpctlTxfnumPos = 22U;
inline constexpr std::uint32_t kEpctlCnak = 1U << 26U;
inline constexpr std::uint32_t kEpctlSnak = 1U << 27U;
inline constexpr std::uint32_t kEpctlSetd0pid = 1U << 28U;
inline constexpr std::uint32_t kEpctlEpdis = 1U << 30U;
inline constexpr std::uint32_t kEpctlEpena = 1U << 31U;
inline constexpr std::uint32_t kEpTypeBulk = 2U;
inline constexpr std::uint32_t kEpTypeInterrupt = 3U;
// DxEPINT
inline constexpr std::uint32_t kEpintXfercompl = 1U << 0U;
inline constexpr std::uint32_t kEpintEpdisbld = 1U << 1U;
inline constexpr std::uint32_t kEpintSetup = 1U << 3U;    ///< OUT: SETUP phase done
inline constexpr std::uint32_t kEpintTimeout = 1U << 3U;  ///< IN: timeout (EP0)
// DxEPTSIZ
inline constexpr unsigned kTsizPktcntPos = 19U;
inline constexpr unsigned kTsizSupcntPos = 29U;

// --- SCU bits for USB0 ------------------------------------------------------------------
inline constexpr std::uintptr_t kScuPwrset = 0x50004204U;  ///< SCU_POWER PWRSET
inline constexpr std::uint32_t kPwrUsbphypdq = 1U << 16U;  ///< USB PHY transceiver on
inline constexpr std::uint32_t kPwrUsbotgen = 1U << 17U;   ///< USB OTG comparators (VBUS session) on
inline constexpr unsigned kPrUsbRegister = 2U;             ///< PRCLR2 / CGATCLR2
inline constexpr unsigned kPrUsbBit = 7U;                  ///< docs/position2go.md: PR2 USB 7
inline constexpr unsigned kUsbIrq = 107U;                  ///< docs/position2go.md: USB0 interrupt node

static_assert(kGrxfsiz == 0x50040024U && kGnptxfsiz == 0x50040028U && dieptxf(1) == 0x50040104U);
static_assert(dieptxf(2) == 0x50040108U && kGhwcfg3 == 0x5004004CU);
static_assert(kDcfg == 0x50040800U && kDaintmsk == 0x5004081CU);
static_assert(diepctl(0) == 0x50040900U && diepctl(1) == 0x50040920U && dieptsiz(1) == 0x50040930U);
static_assert(dtxfsts(1) == 0x50040938U);
static_assert(doepctl(0) == 0x50040B00U && doepint(1) == 0x50040B28U && doeptsiz(0) == 0x50040B10U);
static_assert(kPcgcctl == 0x50040E00U && fifo(0) == 0x50041000U && fifo(1) == 0x50042000U);

}  // namespace radavoid::hal::xmc4700::usb0
