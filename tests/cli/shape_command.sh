#!/usr/bin/env bash
# `mesopart shape`: builds the bodies the library makes, prints their properties and writes the
# constituent spheres; a shape that is not one connected body is refused with a clear message.
set -uo pipefail
bin="$1"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail=0
check() { if ! grep -q -- "$2" <<<"$1"; then echo "FAIL: expected '$2' in:"; echo "$1"; fail=1; fi; }

out="$("$bin" shape cube --n 3 --edge 2 --mass 8 --out "$work/cube3.xyz" 2>&1)" || { echo "FAIL: cube"; fail=1; }
check "$out" "27 spheres of radius 0.381937"
check "$out" "A_c = 143.587"
check "$out" "principal moments 5.33333 5.33333 5.33333"   # m edge^2 / 6 for any N
[ "$(head -1 "$work/cube3.xyz")" = "27" ] || { echo "FAIL: cube3.xyz has no 27-sphere frame"; fail=1; }
[ "$(wc -l < "$work/cube3.xyz")" -eq 29 ] || { echo "FAIL: cube3.xyz line count"; fail=1; }

out="$("$bin" shape cube --n 2 2>&1)"
check "$out" "r_c / r_equal-volume-sphere = 0.48237"  # the paper's 0.483 for N = 2

out="$("$bin" shape rod --spheres 5 --overlap 0.5 2>&1)"
check "$out" "aspect ratio L/D = 3"

# B2 of two r^-400 spheres of diameter 1: (2 pi / 3) Gamma(1 - 3/400) = 2.1101, a hard sphere of
# diameter 1.0025 (to the Monte Carlo error, 0.3%).
out="$("$bin" shape sphere --radius 0.5 --second-virial --exponent 400 --cutoff 1.1 --samples 100000 2>&1)"
check "$out" "second virial coefficient B2 = 2.1"
check "$out" "hard sphere of diameter 1.00"

printf '0 0 0 0.5\n1 0 0 0.5   # touching: one body\n' > "$work/dumbbell.txt"
out="$("$bin" shape file "$work/dumbbell.txt" 2>&1)" || { echo "FAIL: dumbbell"; fail=1; }
check "$out" "2 spheres"

printf '0 0 0 0.5\n3 0 0 0.5\n' > "$work/apart.txt"
out="$("$bin" shape file "$work/apart.txt" 2>&1)"; rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a disconnected shape exited $rc, not 1"; fail=1; }
check "$out" "not one connected body: 2 pieces"

printf '0 0 0\n' > "$work/short.txt"
out="$("$bin" shape file "$work/short.txt" 2>&1)"; rc=$?
[ $rc -eq 1 ] || { echo "FAIL: a bad line exited $rc, not 1"; fail=1; }
check "$out" "short.txt:1"

[ $fail -eq 0 ] && echo "ok: mesopart shape"
exit $fail
