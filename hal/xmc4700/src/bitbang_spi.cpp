#include "hal/xmc4700/bitbang_spi.hpp"

template class radavoid::hal::chips::BitBangSpi<radavoid::hal::xmc4700::Gpio>;
