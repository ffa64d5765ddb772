#!/usr/bin/env bash
# `mesopart` (and `import mesopart`) lower libgomp's spin count to 10,000 unless the user set
# OMP_WAIT_POLICY or GOMP_SPINCOUNT (apps/mesopart/openmp_waits.cpp: on a busy machine the
# default 300,000 made two threads 2-4x slower than one). Read back from libgomp itself
# (OMP_DISPLAY_ENV=verbose prints what it parsed), and the exit code and arguments survive
# the re-execution.
set -uo pipefail
bin="$1"; src="$2"
fail=0
spin() {  # the spin count the last libgomp initialisation of "$@" reported
  OMP_DISPLAY_ENV=verbose "$@" 2>&1 >/dev/null | sed -n "s/^ *GOMP_SPINCOUNT = '\([0-9]*\)'.*/\1/p" | tail -n 1
}
check() {  # check NAME WANTED GOT
  if [ "$3" != "$2" ]; then echo "FAIL: $1: GOMP_SPINCOUNT $3, wanted $2"; fail=1; else echo "ok: $1"; fi
}
check "default" 10000 "$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT bash -c "$(declare -f spin); spin '$bin' --version")"
check "user's GOMP_SPINCOUNT kept" 5 "$(GOMP_SPINCOUNT=5 bash -c "$(declare -f spin); spin '$bin' --version")"
check "user's OMP_WAIT_POLICY kept" 30000000000 \
  "$(env -u GOMP_SPINCOUNT OMP_WAIT_POLICY=active bash -c "$(declare -f spin); spin '$bin' --version")"
# Arguments and exit codes pass through the second execution.
out="$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$bin" run /nonexistent/in.toml 2>&1)"; rc=$?
if [ $rc -ne 1 ] || ! grep -q "/nonexistent/in.toml" <<<"$out"; then
  echo "FAIL: arguments or exit code lost (rc=$rc): $out"; fail=1
else
  echo "ok: arguments and exit code"
fi
# The Python package sets the same default before libgomp loads.
if [ -d "$(dirname "$bin")/../python/mesopart" ]; then
  got="$(env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT OMP_DISPLAY_ENV=verbose \
    PYTHONPATH="$(dirname "$bin")/../python" /usr/bin/python3 -c "import mesopart" 2>&1 |
    sed -n "s/^ *GOMP_SPINCOUNT = '\([0-9]*\)'.*/\1/p" | tail -n 1)"
  check "import mesopart" 10000 "$got"
fi
exit $fail
