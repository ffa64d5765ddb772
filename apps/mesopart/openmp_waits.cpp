// How long an idle OpenMP thread of `mesopart` spins before it sleeps. libgomp's default is
// 300,000 spins (about 0.3 ms) at every barrier and at the end of every parallel loop: on a
// machine with other busy processes the spinning threads take the cores the working threads
// need, and two threads ran 2-4x slower than one. 10,000 spins (about 10 us) still cover the
// usual wait between two loops of a step on an idle core, then the thread yields its core
// (docs/performance.md, "Threads on a busy machine"). A user's own OMP_WAIT_POLICY or
// GOMP_SPINCOUNT is kept.
//
// libgomp reads its environment once, in its own constructor, before main() (and before the
// executable's .preinit_array could add a variable: the C library sets up `environ` after
// that). So the program sets the variable and executes itself again, once: a few
// milliseconds at start.
#include "openmp_waits.hpp"

#include <unistd.h>

#include <cstdlib>

namespace mesopart::cli {

void default_openmp_spin_count(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr)
    return;
  if (setenv("GOMP_SPINCOUNT", kDefaultSpinCount, 0) != 0) return;
  execv("/proc/self/exe", argv);
  // Only on failure (no /proc): run on with libgomp's default.
}

}  // namespace mesopart::cli
