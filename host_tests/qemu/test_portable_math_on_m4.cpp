// common/portable_math.hpp on the emulated Cortex-M4F: the same arguments as
// the host's test give the same result bits (the hash written down in
// host_tests/common/portable_math_vectors.hpp), and a few values worked out by
// hand. Compiled with -ffp-contract=off, as the libraries that use it are.
#include <bit>
#include <cstdint>

#include "../common/portable_math_vectors.hpp"
#include "common/portable_math.hpp"
#include "qtest.hpp"

namespace {
using namespace radavoid;

void hash_as_on_the_host() {
  QCHECK(test::portable_math_vectors::hash_all() == test::portable_math_vectors::kExpectedHash);
}

void values_by_hand() {
  QCHECK(repeatable::sinf(0.0F) == 0.0F);
  QCHECK(repeatable::cosf(0.0F) == 1.0F);
  QCHECK_NEAR(repeatable::sinf(repeatable::kPiF / 6.0F), 0.5F, 1e-7F);
  QCHECK_NEAR(repeatable::cosf(repeatable::kPiF / 3.0F), 0.5F, 1e-7F);
  QCHECK(repeatable::expf(0.0F) == 1.0F);
  QCHECK_NEAR(repeatable::expf(1.0F), 2.71828183F, 3e-7F);
  QCHECK(repeatable::logf(1.0F) == 0.0F);
  QCHECK_NEAR(repeatable::logf(2.71828183F), 1.0F, 1.2e-7F);
  QCHECK_NEAR(repeatable::atanf(1.0F), repeatable::kPiF / 4.0F, 1e-7F);
  QCHECK(repeatable::cosf(1.0e4F) != repeatable::cosf(1.0e4F));  // outside the domain: NaN
  // wrap_pi: both ends kept, just past an end the other one a float step inside, +-3 pi one turn off
  // (exact: the values the host gives, written as hex floats).
  QCHECK(repeatable::wrap_pi(repeatable::kPiF) == repeatable::kPiF);
  QCHECK(repeatable::wrap_pi(-repeatable::kPiF) == -repeatable::kPiF);
  QCHECK(repeatable::wrap_pi(0x1.921fb8p+1F) == -0x1.921fb4p+1F);
  QCHECK(repeatable::wrap_pi(-0x1.921fb8p+1F) == 0x1.921fb4p+1F);
  QCHECK(repeatable::wrap_pi(3.0F * repeatable::kPiF) == 0x1.921fb4p+1F);
  QCHECK(repeatable::wrap_pi(-3.0F * repeatable::kPiF) == -0x1.921fb4p+1F);
  const float nan = repeatable::cosf(1.0e4F);
  QCHECK(repeatable::wrap_pi(nan) != repeatable::wrap_pi(nan));
}

}  // namespace

extern "C" int app_main() {
  hash_as_on_the_host();
  values_by_hand();
  radavoid::qtest::finish();
}
