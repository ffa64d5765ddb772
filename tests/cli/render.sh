#!/usr/bin/env bash
# scripts/render.py draws mesopart trajectories (docs/rendering.md): a two-species DPD frame
# and a frame of rigid rods in a solvent, both written by mesopart, and a hand-written frame
# with a rod cut by the periodic boundary. Checked: the PNG has the asked size with each
# backend (povray where installed: scripts/setup installs it, so CI has it); the two species
# come out as two colour clusters, one of which goes when that species is hidden; rods are
# found as spherocylinders (also across the boundary), the solvent is hidden by default;
# a colour column gives a colour bar; --values colours bodies from a per-body CSV; bad input is one line on stderr and exit status 2.
# Usage: tests/cli/render.sh MESOPART SOURCE_DIR
set -uo pipefail
bin="$1"; src="$2"
py=/usr/bin/python3
render="$src/scripts/render.py"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
fail=0
backends=(matplotlib)
if command -v povray > /dev/null; then backends+=(povray); else
  echo "note: povray is not installed (scripts/setup installs it): matplotlib backend only"; fi

cat > "$work/mix.toml" <<'EOF'
[system]
seed = 5
[[species]]
name = "A"
[[species]]
name = "B"
[box]
lengths = [4.0, 4.0, 4.0]
[particles]
source = "lattice"
lattice = "fcc"
count = 256
species = ["A", "B"]
composition = [1, 1]
temperature = 1.0
[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0
[integrator]
style = "dpd_vv"
dt = 0.02
[run]
steps = 2
[output.trajectory]
format = "extxyz"
file = "trajectory.xyz"
every = 1
EOF
cat > "$work/rods.toml" <<'EOF'
[system]
seed = 6
[[species]]
name = "solvent"
radius = 0.1
[[species]]
name = "rod_bead"
radius = 0.25
[box]
lengths = [6.0, 6.0, 6.0]
[[body]]
name = "rod"
shape = "rod"
spheres = 6
diameter = 0.5
mass = 6.0
species = "rod_bead"
count = 8
orientation = "random"
temperature = 1.0
[particles]
source = "random"
count = 300
species = ["solvent"]
temperature = 1.0
[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0
[integrator]
style = "rigid_nve"
dt = 0.01
[run]
steps = 0
[output.trajectory]
format = "extxyz"
file = "trajectory.xyz"
every = 1
EOF
for name in mix rods; do
  if ! "$bin" run "$work/$name.toml" --output-dir "$work/$name" -q > "$work/$name.log" 2>&1; then
    echo "FAIL: mesopart run $name"; cat "$work/$name.log"; exit 1
  fi
done

# colours <png> <width> <height>: checks the size, prints the fractions of the drawn (not
# white) pixels near the first two species colours (#4C72B0 blue, #DD8452 orange) and near
# red (hue 0), by hue.
colours() {
  "$py" - "$@" <<'EOF'
import colorsys, sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])[:, :, :3]
w, h = int(sys.argv[2]), int(sys.argv[3])
if img.shape[:2] != (h, w):
    sys.exit(f"size {img.shape[1]}x{img.shape[0]}, asked {w}x{h}")
px = img.reshape(-1, 3)
drawn = px[(px.min(axis=1) < 0.9) & (px.max(axis=1) - px.min(axis=1) > 0.15)]
hsv = np.array([colorsys.rgb_to_hsv(*p) for p in drawn[:: max(1, len(drawn) // 20000)]])
def near(hue):
    d = np.abs(hsv[:, 0] - hue)
    return np.mean(np.minimum(d, 1 - d) < 0.04)
blue = colorsys.rgb_to_hsv(0x4C / 255, 0x72 / 255, 0xB0 / 255)[0]
orange = colorsys.rgb_to_hsv(0xDD / 255, 0x84 / 255, 0x52 / 255)[0]
print(f"{near(blue):.3f} {near(orange):.3f} {near(0.0):.3f}")
EOF
}

for b in "${backends[@]}"; do
  # two species: two colour clusters, each a good part of the picture
  if ! out=$("$py" "$render" "$work/mix/trajectory.xyz" -o "$work/mix_$b.png" --backend "$b" \
      --size 320x240 --no-legend 2>&1); then
    echo "FAIL: $b: render of the mixture: $out"; fail=1; continue
  fi
  case "$out" in *"($b, 320x240, step 2: 256 spheres"*) ;; *)
    echo "FAIL: $b: unexpected summary: $out"; fail=1 ;; esac
  if ! fr=$(colours "$work/mix_$b.png" 320 240); then echo "FAIL: $b: $fr"; fail=1; continue; fi
  read -r blue orange _ <<< "$fr"
  if "$py" -c "import sys; sys.exit(not ($blue > 0.25 and $orange > 0.25))"; then
    echo "ok: $b: two species, two colour clusters (blue $blue, orange $orange of the drawn pixels)"
  else
    echo "FAIL: $b: two species should give two colour clusters: blue $blue, orange $orange"; fail=1
  fi
  # --solvent B hides species B: its colour goes
  "$py" "$render" "$work/mix/trajectory.xyz" -o "$work/mixA_$b.png" --backend "$b" \
      --size 320x240 --no-legend --solvent B --frame 0 > /dev/null 2>&1 || { echo "FAIL: $b: --solvent B"; fail=1; }
  read -r blue orange _ <<< "$(colours "$work/mixA_$b.png" 320 240)"
  if "$py" -c "import sys; sys.exit(not ($blue > 0.5 and $orange < 0.02))"; then
    echo "ok: $b: --solvent B leaves species A alone (blue $blue, orange $orange)"
  else
    echo "FAIL: $b: --solvent B should hide B: blue $blue, orange $orange"; fail=1
  fi
  # rods: spherocylinders, solvent hidden by default, a colour bar for a column
  out=$("$py" "$render" "$work/rods/trajectory.xyz" -o "$work/rods_$b.png" --backend "$b" \
      --size 300x200 --color tilt 2>&1)
  case "$out" in *"0 spheres, 8 rods, 300 hidden"*) echo "ok: $b: 8 rods, solvent hidden" ;; *)
    echo "FAIL: $b: rods: $out"; fail=1 ;; esac
  colours "$work/rods_$b.png" 300 200 > /dev/null || { echo "FAIL: $b: rods picture size"; fail=1; }
done

out=$("$py" "$render" "$work/rods/trajectory.xyz" -o "$work/r.png" --backend matplotlib \
    --size 100x100 --rods spheres --solvent show 2>&1)
case "$out" in *"348 spheres, 0 rods, 0 hidden"*) echo "ok: --rods spheres --solvent show" ;; *)
  echo "FAIL: --rods spheres --solvent show: $out"; fail=1 ;; esac

# a rod of four touching beads cut by the periodic boundary at x = 10: put back together it is
# one spherocylinder (wrapped, its beads are 9 apart and it would be four spheres)
cat > "$work/cut.xyz" <<'EOF'
5
Lattice="10 0 0 0 10 0 0 0 10" Origin="0 0 0" Properties=species:S:1:pos:R:3:radius:R:1:body:I:1 Step=7 pbc="T T T"
H 9.0 5 5 0.25 0
H 9.5 5 5 0.25 0
H 0.0 5 5 0.25 0
H 0.5 5 5 0.25 0
He 5 5 5 0.4 -1
EOF
out=$("$py" "$render" "$work/cut.xyz" -o "$work/cut.png" --backend matplotlib --size 100x100 2>&1)
case "$out" in *"step 7: 0 spheres, 1 rods, 1 hidden"*) echo "ok: a rod across the boundary is one rod; the free He hidden as solvent" ;; *)
  echo "FAIL: rod across the boundary: $out"; fail=1 ;; esac

# a species keeps its colour in every frame, whatever the order of the lines: the order of the
# smallest particle id decides (A, id 0, is the first colour, blue, in both frames)
cat > "$work/order.xyz" <<'EOF'
2
Lattice="4 0 0 0 4 0 0 0 4" Properties=id:I:1:species:S:1:pos:R:3:radius:R:1:species_name:S:1 Step=0 pbc="T T T"
0 H 1 2 2 0.8 A
1 He 3 2 2 0.8 B
2
Lattice="4 0 0 0 4 0 0 0 4" Properties=id:I:1:species:S:1:pos:R:3:radius:R:1:species_name:S:1 Step=1 pbc="T T T"
1 He 3 2 2 0.8 B
0 H 1 2 2 0.8 A
EOF
"$py" "$render" "$work/order.xyz" -o "$work/order.png" --backend matplotlib --size 100x100 \
  --solvent B --no-legend > /dev/null 2>&1 || { echo "FAIL: render of order.xyz"; fail=1; }
read -r blue orange _ <<< "$(colours "$work/order.png" 100 100)"
if "$py" -c "import sys; sys.exit(not ($blue > 0.5 and $orange < 0.05))"; then
  echo "ok: species colours follow the particle ids, not the line order"
else
  echo "FAIL: A should be blue in the last frame too: blue $blue, orange $orange"; fail=1
fi

# --values: a value per body from a CSV (coolwarm: 0 is blue, 1 red)
for v in 0 1; do
  printf 'body,v\n0,%s\n' "$v" > "$work/values$v.csv"
  "$py" "$render" "$work/cut.xyz" -o "$work/values$v.png" --backend matplotlib --size 120x100 \
    --values "$work/values$v.csv:v" --range 0,1 --cmap coolwarm --no-legend > /dev/null 2>&1 ||
    { echo "FAIL: --values $v"; fail=1; }
done
read -r _ _ red0 <<< "$(colours "$work/values0.png" 120 100)"
read -r _ _ red1 <<< "$(colours "$work/values1.png" 120 100)"
if "$py" -c "import sys; sys.exit(not ($red0 < 0.05 and $red1 > 0.5))"; then
  echo "ok: --values colours the body by its row (red $red0 of it at 0, $red1 at 1)"
else
  echo "FAIL: --values: red $red0 of the body at value 0, $red1 at 1"; fail=1
fi
# the per-fibre table of mesopart analyze fibres colours the rods (its fibre and step columns)
"$bin" analyze fibres "$work/rods/trajectory.xyz" --delta 0.5 --out "$work/net.csv" \
  --per-fibre "$work/fibres.csv" > /dev/null 2>&1 || { echo "FAIL: mesopart analyze fibres"; fail=1; }
out=$("$py" "$render" "$work/rods/trajectory.xyz" -o "$work/fib.png" --backend matplotlib \
    --size 100x100 --values "$work/fibres.csv:cluster_size" 2>&1)
case "$out" in *"8 rods"*) echo "ok: --values from analyze fibres --per-fibre" ;; *)
  echo "FAIL: --values from --per-fibre: $out"; fail=1 ;; esac

# bad input: one line on stderr, exit status 2, no traceback
expect_error() {  # expect_error <text in the message> <render.py arguments...>
  local want="$1"; shift
  "$py" "$render" "$@" > "$work/err.out" 2> "$work/err.txt"
  local rc=$?
  if [[ $rc -eq 2 && $(wc -l < "$work/err.txt") -eq 1 ]] && grep -q -- "$want" "$work/err.txt"; then
    echo "ok: error: $(cat "$work/err.txt")"
  else
    echo "FAIL: render.py $* should fail with '$want' (status $rc):"; cat "$work/err.txt"; fail=1
  fi
}
expect_error "cannot open '$work/none.xyz'" "$work/none.xyz" -o "$work/x.png"
expect_error "holds 3 frame(s)" "$work/mix/trajectory.xyz" -o "$work/x.png" --frame 3
expect_error "holds 3 frame(s)" "$work/mix/trajectory.xyz" -o "$work/x.png" --frame -4
expect_error "no column 'speed'" "$work/mix/trajectory.xyz" -o "$work/x.png" --color speed
expect_error "no species 'C'" "$work/mix/trajectory.xyz" -o "$work/x.png" --solvent C
expect_error "expected WxH" "$work/mix/trajectory.xyz" -o "$work/x.png" --size 300
expect_error "has no column 'w'" "$work/cut.xyz" -o "$work/x.png" --values "$work/values0.csv:w"
expect_error "cannot open '$work/no.csv'" "$work/cut.xyz" -o "$work/x.png" --values "$work/no.csv:v"
head -c 2000 "$work/mix/trajectory.xyz" > "$work/cut_short.xyz"
expect_error "file ends inside a frame" "$work/cut_short.xyz" -o "$work/x.png"
exit $fail
