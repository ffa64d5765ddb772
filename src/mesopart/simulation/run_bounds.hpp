// Bounds on what an input asks of the machine, checked by the TOML builders BEFORE the work
// starts: the memory of the particle arrays, neighbour lists, cells, bodies and event engines
// (bytes per unit x count) against what this process can still allocate, and the expected
// collisions of an event-driven run against a finite budget. An input that cannot finish is
// refused naming its key, the estimate and what to change, instead of dying of
// std::bad_alloc or running for ever; one that merely takes long gets a warning with the
// estimate. The estimates are lower bounds (memory) and order-of-magnitude rates (collisions).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mesopart {

class TomlTable;

/// Bytes this process may still allocate: the smallest of /proc/meminfo MemAvailable, the
/// memory limit of its cgroup (v2 memory.max less memory.current: what a batch scheduler or a
/// container grants), the address-space limit (`ulimit -v`, RLIMIT_AS) less what the process
/// maps now, and the cap of cap_available_memory; nullopt when none is known (then nothing is
/// refused for memory).
std::optional<double> available_memory_bytes();

/// Caps available_memory_bytes() for the rest of the process (nullopt: no cap), for a program
/// that embeds the builders with a budget of its own (the fuzz harness: its RSS limit, which
/// it cannot express as RLIMIT_AS under AddressSanitizer).
void cap_available_memory(std::optional<double> bytes);

/// "512 B", "3.2 MB", "1.5 GB", "2.1e+03 TB".
std::string format_bytes(double bytes);

/// Lower bounds of the resident memory, in bytes, from the element sizes of the arrays each
/// unit owns (vector growth headroom and allocator overhead come on top).
namespace memory_estimate {
/// A free particle: ParticleData's arrays plus the neighbour list's and the cell grid's
/// per-particle bookkeeping.
double particles(double count);
/// A half neighbour list at `number_density` within `list_radius` (cut-off + skin).
double neighbor_list(double count, double number_density, double list_radius);
/// A rigid body of `members` spheres: the body arrays and its member particles.
double bodies(double count, double members);
/// One hard sphere (or cube) of an event-driven engine: its System copy, flight state, cell
/// grid and an event queue of a few events per body.
double hard_bodies(double count);
}  // namespace memory_estimate

/// Refuses `count` at t.where(key) when `bytes` (what `what` needs, e.g. "the particle arrays")
/// exceeds available_memory_bytes(): the message gives both numbers.
void require_memory(const TomlTable& t, std::string_view key, double count, double bytes,
                    std::string_view what);
/// Refuses a particle count the 32-bit indices of the neighbour lists cannot address.
void require_indexable(const TomlTable& t, std::string_view key, double particles);

// ---- event-driven work ----

/// Nominal costs (docs/performance.md, one core): collisions per second.
inline constexpr double kSphereCollisionsPerSecond = 2.0e5;
inline constexpr double kCubeCollisionsPerSecond = 7.0e3;
/// A run estimated to take longer than this is refused (it cannot reasonably finish) ...
inline constexpr double kRefuseAboveSeconds = 30.0 * 86400.0;
/// ... and one longer than this gets a warning with the estimate.
inline constexpr double kWarnAboveSeconds = 3600.0;
/// The fastest diameter growth, in units of the thermal speed sqrt(kT/m), that
/// Lubachevsky-Stillinger compression is allowed: faster, the spheres grow into one another
/// before they can move apart and jam (measured, 500 spheres from 0.2: at 10 they jam at 0.38,
/// at 3 at 0.40, at 1 at 0.49; at 0.3 they reach 0.55), and the collisions pile up at no
/// growth. Below it a jam is caught by the collision budget (kCompressionBudgetFactor).
inline constexpr double kMaxGrowthRateThermal = 10.0;
/// A Lubachevsky-Stillinger compression that needs more than this many times its estimated
/// collisions (and at least kMinCompressionCollisionsPerBody per body) has jammed: growing
/// faster than the spheres relax, it piles up collisions at no growth. It stops with an Error
/// then, instead of running on towards a budget that takes hours to spend.
inline constexpr double kCompressionBudgetFactor = 20.0;
inline constexpr double kMinCompressionCollisionsPerBody = 200.0;
/// Hard cubes start on the aligned lattice: above this packing fraction its gaps (< 0.34% of
/// the edge), and the time between collisions, shrink without bound (refused rather than run
/// untested); up to it a run gives samples (measured: 216 cubes at 0.99 make ~130 collisions/s on a loaded 2-core
/// machine, Z = 624), slowly, which the work estimate announces.
inline constexpr double kMaxCubePackingFraction = 0.99;
/// Collisions per second of the hard-cube engine at packing fraction phi: the nominal cost
/// dilute, falling (measured, 216 cubes) about 6-fold from 0.65 to 0.9 as the gaps close and
/// each event needs more search steps.
double cube_collisions_per_second(double phi);

/// Compressibility factor Z = PV/(NkT) of hard spheres: Carnahan-Starling up to freezing
/// (0.494), the free-volume solid 1 + 3 / (1 - phi/phi_max) above it (whichever is larger);
/// phi_max is the densest packing (0.7405 for equal spheres, 1 as a bound for mixtures).
double hard_sphere_z(double phi, double phi_max);
/// Hard cubes: 1 + 2 c / (1 - c), c = phi^(1/3), twice the free-volume (cell) theory's
/// excess; it fits this engine's Z from 0.3 (5.1) to 0.99 (624) within 30%.
double hard_cube_z(double phi);
/// Collisions per body per unit time from the virial theorem for hard bodies,
/// 6 (Z - 1) sqrt(kT / (pi m)) / sigma (sigma the diameter or the edge).
double collision_rate_per_body(double z, double kT, double mass, double sigma);

/// The work of an event-driven run: total expected collisions and the time they take at the
/// nominal cost, and each phase's share.
struct EventWork {
  double compression_collisions = 0.0;
  double equilibration_collisions = 0.0;
  double run_collisions = 0.0;
  double collisions_per_second = kSphereCollisionsPerSecond;
  double total() const {
    return compression_collisions + equilibration_collisions + run_collisions;
  }
  double seconds() const { return total() / collisions_per_second; }
  /// "1.2e+09 collisions (compression 3e+08, equilibration 0, run 9e+08), about 1h40m at
  /// 2e+05 collisions/s".
  std::string describe() const;
};

/// Refuses (Error at t.where(key), with `hint`) a run whose estimate exceeds
/// kRefuseAboveSeconds; returns a warning line for one above kWarnAboveSeconds, else "".
std::string check_event_work(const TomlTable& t, std::string_view key, const EventWork& work,
                             const std::string& hint);

/// "2h05m", "3m20s", "12s", "41 days", "3.2e+05 years".
std::string format_duration_long(double seconds);

}  // namespace mesopart
