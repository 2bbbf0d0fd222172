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
}

}  // namespace

extern "C" int app_main() {
  hash_as_on_the_host();
  values_by_hand();
  radavoid::qtest::finish();
}
