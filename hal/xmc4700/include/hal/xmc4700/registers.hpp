#pragma once
/// @file
/// Every XMC4700 register map the drivers use, one header per peripheral in
/// regs/ (namespace reg): include the one a file needs, or this for all.

#include "hal/xmc4700/regs/ccu4.hpp"
#include "hal/xmc4700/regs/eru.hpp"
#include "hal/xmc4700/regs/flash.hpp"
#include "hal/xmc4700/regs/gpdma.hpp"
#include "hal/xmc4700/regs/ports.hpp"
#include "hal/xmc4700/regs/scu.hpp"
#include "hal/xmc4700/regs/usb0.hpp"
#include "hal/xmc4700/regs/usic.hpp"
#include "hal/xmc4700/regs/vadc.hpp"
#include "hal/xmc4700/regs/wdt.hpp"
