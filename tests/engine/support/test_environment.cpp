// Every engine test runs with its own data directory, so the sessions the tests run (in process
// and through the built hysim, which inherits it) go into a history under the build tree, never
// into the user's own (engine/history.hpp), nor into a training centre's database that
// $HYSIM_HISTORY_DB names.
#include <cstdlib>
#include <string>

namespace {

const bool kTestDataHome = [] {
  const std::string dir = std::string(HYSIM_BINARY_DIR) + "/test-data";
  return ::setenv("XDG_DATA_HOME", dir.c_str(), 1) == 0 && ::unsetenv("HYSIM_HISTORY_DB") == 0;
}();

}  // namespace
