// Errors carry a kind that callers decide on, and the kind fixes the exit code.
#include "base/expected.hpp"

#include <gtest/gtest.h>

namespace hysim {
namespace {

TEST(ErrorKind, MapsToTheExitCodes) {
  EXPECT_EQ(exit_code(ErrorKind::bad_input), 2);
  EXPECT_EQ(exit_code(ErrorKind::does_not_fit), 2);
  EXPECT_EQ(exit_code(ErrorKind::device), 1);
  EXPECT_EQ(exit_code(ErrorKind::internal), 1);
  EXPECT_STREQ(to_string(ErrorKind::device), "device");
}

TEST(ErrorKind, TravelsWithTheErrorNotItsMessage) {
  const Expected<int> plain = fail("--x 3 is out of range");
  EXPECT_EQ(plain.error().kind, ErrorKind::bad_input);
  // The same words with another kind: only the kind decides.
  const Expected<int> fit = fail(ErrorKind::does_not_fit, "--x 3 is out of range");
  EXPECT_EQ(fit.error().kind, ErrorKind::does_not_fit);
  const Status internal = fail(ErrorKind::internal, "solver diverged");
  EXPECT_EQ(internal.error().kind, ErrorKind::internal);
  const Error wrapped = prefixed("pathology 2: ", fit.error());
  EXPECT_EQ(wrapped.kind, ErrorKind::does_not_fit);
  EXPECT_EQ(wrapped.message, "pathology 2: --x 3 is out of range");
  EXPECT_STREQ(to_string(ErrorKind::does_not_fit), "does not fit");
}

}  // namespace
}  // namespace hysim
