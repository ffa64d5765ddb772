// InputFingerprint: what a checkpoint records of the input that wrote it, so that a resume
// under another input is refused with a message naming what differs instead of silently
// continuing a different system.
//
// A checkpoint holds two kinds of things. STATE is what the input does not determine at step
// N (positions, velocities, spins, contact histories, the clock, a barostat's box, analysis
// sums): it is restored. STRUCTURE is what the input determines (particle count, species and
// their properties, interactions and their parameters, bodies, walls, integrator style, the
// seed): it is not restored, it is rebuilt from the input, and the fingerprint checks that the
// input rebuilds the same one. A few RUN-CONTROL keys (how long to run, dt, where and how often
// to write) may change on a resume: they are recorded too, so the run can say which value it
// took.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/core/bytes.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart {

class TomlDocument;

struct FingerprintEntry {
  std::string key;    ///< "particles", "species 'water' mass", "pair[0].a", ...
  std::string value;  ///< the value as text (doubles in shortest round-trip form)
  bool run_control = false;  ///< may differ on resume (reported, not refused)
  bool operator==(const FingerprintEntry&) const = default;
};

struct InputFingerprint {
  std::vector<FingerprintEntry> entries;

  void add(std::string key, std::string value, bool run_control = false);
  bool empty() const { return entries.empty(); }
  /// Appends this fingerprint to a checkpoint payload.
  void save(ByteWriter& out) const;
  /// Reads what save() wrote.
  static InputFingerprint load(ByteReader& in);
};

/// The outcome of comparing a checkpoint's fingerprint with the input's.
struct FingerprintComparison {
  /// Structural differences, one line each ("particles: 4000 in the checkpoint, 2048 in the
  /// input"): the resume must be refused when any is present.
  std::vector<std::string> refused;
  /// Run-control keys whose value the input changed ("integrator.dt = 0.01 from the input
  /// (checkpoint had 0.04)"): the resume takes the input's value and says so.
  std::vector<std::string> taken_from_input;
};

FingerprintComparison compare_fingerprints(const InputFingerprint& checkpoint,
                                           const InputFingerprint& input);

/// Throws Error (where = `source`) listing the structural differences (the first few and how
/// many more) when there are any; returns the run-control notes otherwise.
std::vector<std::string> check_fingerprint(const InputFingerprint& checkpoint,
                                           const InputFingerprint& input,
                                           const std::string& source);

/// The structure of a System as built from an input: particle count, each species' name,
/// mass, radius, frozen flag and prescribed motion, particles per species, rigid bodies per
/// type, box periodicity.
void add_system_structure(InputFingerprint& fp, const System& system);

/// Every value of a parsed TOML input as an entry keyed by its dotted path ("pair[0].a",
/// "box.lengths"). A key equal to one of `run_control` or below it ("output" covers
/// "output.thermo.every") is marked run-control.
void add_toml_values(InputFingerprint& fp, const TomlDocument& doc,
                     const std::vector<std::string_view>& run_control);

}  // namespace mesopart
