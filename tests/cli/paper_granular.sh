#!/usr/bin/env bash
# The parts of the paper's granular pipelines (validation/paper/fig3_4.sh, fig5.sh) that their
# --quick runs cannot show: toml_override.py replaces exactly the keys it is given and refuses
# a key the example does not have; fig5.py's test of "S1 favours more contacts than S2" gives
# PASS, FAIL and SAME on made-up runs whose <Z> are known, and in full mode exits 1 on a FAIL
# (--quick never does). Seconds, no simulation. Usage: paper_granular.sh MESOPART_BINARY SOURCE_DIR
set -uo pipefail
src="$2"
py=/usr/bin/python3
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

# toml_override.py: the second material's young changes, nothing else does.
"$py" "$src/validation/paper/toml_override.py" "$src/examples/compaction_s2.toml" \
  "$work/s2.toml" 'granular.material[1].young=9.0e9' 'system.seed=7' > "$work/o.txt" 2>&1
check "toml_override replaces two keys" "[[ \$? -eq 0 ]]"
"$py" - "$src/examples/compaction_s2.toml" "$work/s2.toml" <<'PY' > "$work/diff.txt" 2>&1
import sys, tomllib
a = tomllib.load(open(sys.argv[1], "rb"))
b = tomllib.load(open(sys.argv[2], "rb"))
assert b["granular"]["material"][1]["young"] == 9.0e9, b["granular"]["material"][1]
assert b["system"]["seed"] == 7
b["granular"]["material"][1]["young"] = a["granular"]["material"][1]["young"]
b["system"]["seed"] = a["system"]["seed"]
assert a == b, "toml_override changed more than the keys it was given"
PY
check "only those keys change (tomllib comparison)" "[[ \$? -eq 0 ]]" || cat "$work/diff.txt"
"$py" "$src/validation/paper/toml_override.py" "$src/examples/pour.toml" "$work/x.toml" \
  'granular.material[0].yuong=3.0e9' > "$work/err.txt" 2>&1
rc=$?
check "a key not in the example is refused (exit $rc)" "[[ $rc -ne 0 ]]"
check "the refusal names the key" "grep -q \"granular.material\\[0\\].yuong\" '$work/err.txt'"
check "the refused run writes no file" "[[ ! -e '$work/x.toml' ]]"

# fig5.py on made-up runs: every run's slab has all grains at one contact number, so <Z> is
# that number; S1 seeds 6,6,7 against S2 seeds 4,4,5 (t = 4.2 at 4 degrees of freedom:
# resolved, S1 more), the reverse, and an overlap.
make_runs() {  # DIR Z_S1... / Z_S2...: three seeds each, one friction pair
  local dir=$1; shift
  "$py" - "$dir" "$@" <<'PY'
import os, sys
d, z = sys.argv[1], [int(v) for v in sys.argv[2:]]
for k, sample in enumerate(("s1", "s2")):
    for s in range(3):
        run = os.path.join(d, f"{sample}_mu0.3_0.5_seed{51 + s}")
        os.makedirs(run, exist_ok=True)
        zz = z[3 * k + s]
        with open(os.path.join(run, "input.toml"), "w") as f:
            f.write("[particles]\ncount = 100\n")
        with open(os.path.join(run, "substrates.csv"), "w") as f:
            f.write("step,time,species,stress_z,strain\n")
            for i, (t, e) in enumerate(((0.01, 0.0), (0.02, 0.0), (0.03, 0.1), (0.04, 0.2))):
                f.write(f"{i},{t},lid,{1e3 * e},{e}\n")
        with open(os.path.join(run, "granular.csv"), "w") as f:
            f.write("step,time,packing_fraction,mean_coordination,"
                    "mean_coordination_without_rattlers\n")
            f.write(f"1,0.01,0.58,{zz - 1},{zz - 1}\n2,0.02,0.58,{zz},{zz}\n"
                    f"3,0.04,0.66,{zz + 2},{zz + 2}\n")
        with open(os.path.join(run, "coordination_histogram.csv"), "w") as f:
            f.write("step,time,z,count\n")
            for t, zt in ((0.01, zz - 1), (0.02, zz), (0.04, zz + 2)):
                for zi in range(zt + 1):
                    f.write(f"1,{t},{zi},{100 if zi == zt else 0}\n")
PY
}
make_runs "$work/pass" 6 6 7 4 4 5
"$py" "$src/validation/paper/fig5.py" "$work/pass" "$work/pass" full "" 3 3e9 "0.3 0.5" \
  > "$work/pass.txt" 2>&1
rc=$?
check "S1 above S2: exit 0 in full mode (exit $rc)" "[[ $rc -eq 0 ]]" || cat "$work/pass.txt"
check "S1 above S2: PASS at GC and UC" \
  "[[ \$(grep -c ',PASS,' '$work/pass/fig5.csv') -eq 2 ]]" || cat "$work/pass/fig5.csv"
make_runs "$work/fail" 4 4 5 6 6 7
"$py" "$src/validation/paper/fig5.py" "$work/fail" "$work/fail" full "" 3 3e9 "0.3 0.5" \
  > "$work/fail.txt" 2>&1
rc=$?
check "S2 above S1, resolved: exit 1 in full mode (exit $rc)" "[[ $rc -eq 1 ]]"
check "S2 above S1: FAIL in fig5.csv" "grep -q ',FAIL,' '$work/fail/fig5.csv'"
"$py" "$src/validation/paper/fig5.py" "$work/fail" "$work/fail" quick "" 3 3e9 "0.3 0.5" \
  > "$work/quick.txt" 2>&1
rc=$?
check "quick mode reports, does not fail (exit $rc)" "[[ $rc -eq 0 ]]"
make_runs "$work/same" 4 5 6 6 4 5
"$py" "$src/validation/paper/fig5.py" "$work/same" "$work/same" full "" 3 3e9 "0.3 0.5" \
  > "$work/same.txt" 2>&1
rc=$?
check "equal means: SAME, exit 0 (exit $rc)" \
  "[[ $rc -eq 0 && \$(grep -c ',SAME,' '$work/same/fig5.csv') -eq 2 ]]"
exit $fail
