// The OpenMP spin count of the command line (openmp_waits.cpp says why).
#pragma once

namespace mesopart::cli {

inline constexpr const char* kDefaultSpinCount = "10000";

/// When neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set: sets GOMP_SPINCOUNT and executes
/// the program again with the same arguments (does not return unless that fails).
void default_openmp_spin_count(char** argv);

}  // namespace mesopart::cli
