// A deliberately bad RAM function for check_ramfunc.cmake's own test: it
// calls a function that would be in flash.
#include <cstdint>

std::uint32_t somewhere_in_flash(std::uint32_t) noexcept;

__attribute__((section(".ramfunc"), noinline, long_call)) std::uint32_t bad_ram_function(std::uint32_t x) noexcept {
  return somewhere_in_flash(x) + 1U;
}
