#!/usr/bin/env bash
# Re-make every picture of docs/figures.md (about 30 s on 2 cores, and about 10 min for its
# search section) and docs/touchdown.md
# (a few seconds for sections 1-3, about 10 s for section 5).
# Usage: docs/figures/make-figures.sh [--publish] [paper] [touchdown] [drop] [search] [two-planes]
#   Writes the pictures and their CSV files into out/figures/ (nothing into the sources).
#   --publish then copies the pictures (SVG, and the PNG of fig3-misaligned-linear) into
#   docs/figures/, the committed copies the pages show.
#   paper, touchdown, drop: only the pictures of docs/figures.md, of docs/touchdown.md
#   sections 1-3, or of its section 5, the drop study; search: issue 14's search for the
#   Hertz chaos (docs/figures.md; about 10 min on 2 cores); two-planes: the Campbell diagram
#   of docs/two-planes.md (default: all).
set -euo pipefail
publish=false
sections=()
for arg in "$@"; do
  case "$arg" in
    --publish) publish=true ;;
    paper|touchdown|drop|search|two-planes) sections+=("$arg") ;;
    *) echo "usage: $0 [--publish] [paper] [touchdown] [drop] [search] [two-planes]" >&2; exit 2 ;;
  esac
done
[ ${#sections[@]} -gt 0 ] || sections=(paper touchdown drop search two-planes)
wants() { local s; for s in "${sections[@]}"; do [ "$s" = "$1" ] && return 0; done; return 1; }
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
cargo build --release -p rotor_studies
rs=target/release/rotor-studies
d=out/figures
mkdir -p "$d"
pictures=()                                    # the pictures this run made, for --publish
# fig NAME SUBCOMMAND ARGS...: one rotor-studies run, written to $d/NAME.{svg,csv}
fig() { local name=$1; shift; "$rs" "$@" --out "$d/$name"; pictures+=("$name.svg"); }

if wants paper; then
mis=(--bearing-xs 0.8c)                       # bearing misaligned by 0.8 c in x
lin=(--contact-law linear --kc 1e8)            # piecewise-linear contact, kc = 1e8 N/m
window=(--transient 500 --duration 0.1167)     # after 500 periods, 100 units of τ

# Fig. 3: bifurcation diagrams, paper's grid, both protocols
fig fig3-misaligned-linear bifurcation "${mis[@]}" "${lin[@]}" --fresh
# (this SVG is ~750 kB: the committed picture is its PNG, made with librsvg2-bin)
if command -v rsvg-convert >/dev/null; then
  rsvg-convert "$d/fig3-misaligned-linear.svg" -o "$d/fig3-misaligned-linear.png"
  rm "$d/fig3-misaligned-linear.svg"
  pictures[-1]=fig3-misaligned-linear.png
else
  echo "[make-figures] rsvg-convert missing (librsvg2-bin): fig3-misaligned-linear stays an SVG" >&2
fi
fig fig3-misaligned-hertz bifurcation "${mis[@]}" --fresh
fig fig3-c015-hertz bifurcation --clearance 1.5e-4 --fresh
fig fig3-default-hertz bifurcation --fresh

# Figs. 4-7: sections, orbits, time histories at η = 0.55 and 1.28 (linear and Hertz)
for eta in 0.55 1.28; do
  fig fig-lin-$eta-section poincare "${mis[@]}" "${lin[@]}" --eta $eta --sampled 1000
  fig fig-lin-$eta-orbit simulate "${mis[@]}" "${lin[@]}" --eta $eta "${window[@]}"
  fig fig-hertz-$eta-section poincare "${mis[@]}" --eta $eta --sampled 1000
  fig fig-hertz-$eta-orbit simulate "${mis[@]}" --eta $eta "${window[@]}"
done
# Fig. 8 bottom / Fig. 5 variant: the bearing offset beyond the clearance (rotor pressed on the race)
fig fig8-hertz-0.55-preloaded simulate --bearing-xs 1.05c --eta 0.55 "${window[@]}"

# Backward dry whip (docs/model.md row 10): no unbalance, μ = 0.1, kc = 1e8, started on it
fig whip simulate --rotor-e 0 --mu 0.1 --contact-law linear --kc 1e8 --drive-Omega 857 \
  --rotor-x 1.0102899c --rotor-vy=-1.2008653cwn --rtol 1e-10 --duration 0.3 --per-period 32 \
  --dimensional

# Run-up and run-down through resonance (default parameters)
fig run-up run-up --from-eta 0.8 --to-eta 1.5 --duration 2 --return
fig run-down-exp run-down --profile exponential --from-eta 1.5 --to-eta 0.8 --time-constant 1
fi

# docs/touchdown.md sections 1-3: the default rotor dropped at η = 1 (AMB off, gravity on), the race and
# the friction law compared; the friction law is always given (its default may change)
if wants touchdown; then
drop=(--amb-active false --gravity 9.81 --eta 1)
fig touchdown-drop-centre touchdown "${drop[@]}" --race-motion rotating \
  --contact-frictionModel stickSlip --compare race --duration 2
fig touchdown-drop-0.9c touchdown "${drop[@]}" --rotor-x 0.9c --race-motion rotating \
  --contact-frictionModel stickSlip --compare race --duration 2
fig touchdown-friction touchdown "${drop[@]}" --race-motion rotating \
  --contact-frictionModel stickSlip --compare friction --duration 2 --slip-zoom 0.01
fig touchdown-balanced-friction touchdown "${drop[@]}" --rotor-e 0 --race-motion rotating \
  --contact-frictionModel stickSlip --compare friction --duration 1 --slip-zoom 5e-4
fi

# docs/touchdown.md section 5: the drop study from the levitated state (its defaults:
# g = 9.81, eta = 1.5, AMB off at 0.01 s, 1 s after it): the default drop and a drop into
# backward whirl (one run each, for the shape of the motion); the default drop in torque mode.
# The mu sweeps of 5.4 and 5.5 are ensembles (docs/ensembles/drop-mu-*.toml), their picture
# drawn by `rotor-ensemble stats --plots`.
if wants drop; then
fig drop-rotating drop --race-motion rotating --contact-frictionModel stickSlip
fig drop-fixed-mu0.1 drop --race-motion fixed --contact-frictionModel stickSlip --mu 0.1
# section 5.3: the same drops with the spin as a state (the drive off with the AMB)
fig drop-rotating-torque drop --race-motion rotating --contact-frictionModel stickSlip \
  --drive-mode torque
fi

# docs/two-planes.md section 4: the Campbell diagram of the two-plane rotor
if wants two-planes; then
fig campbell campbell
fi

# Issue 14's search (docs/figures.md, "The search for the Hertz chaos"): maps of the motion over
# η and the reading of α, the offset, the start; the basins of the whirl starts at η = 0.55;
# Figs. 5 and 7 under the readings; the bifurcation diagram of the best reading; and the
# table of single runs (out/figures/search-table.md). About 10 min on 2 cores.
if wants search; then
rb=(--rtol 1e-10 --separation 1e-5)            # the search's classifier settings (λ: the exact
                                               # variational spectrum, the default)
long=(--transient 1000 --sampled 1000)
window=(--transient 500 --duration 0.1167)     # after 500 periods, 100 units of τ
# 1. the readings of α against η near 1.28, with the figures' offset 0.8 c and with 0.75 c
for xs in 0.8c 0.75c; do
  fig search-eta-alpha-$xs map --bearing-xs $xs "${rb[@]}" "${long[@]}" \
    --x eta 1.2:1.36:17 --y contact.alpha 0.001:5:15:log --fresh
done
# 2. the offset against η near 1.28, for three readings of α
for alpha in 5 0.08 1.4e-9; do
  fig search-eta-xs-alpha$alpha map --alpha $alpha "${rb[@]}" "${long[@]}" \
    --x eta 1.2:1.36:17 --y bearing.xs 0.6c:1.0c:9 --fresh
done
# 3. η = 0.55: the offset up to a rotor pressed on the race (α = 0.08)
fig search-eta055-xs map --alpha 0.08 "${rb[@]}" "${long[@]}" \
  --x eta 0.5:0.6:11 --y bearing.xs 0.9c:1.3c:17 --fresh
# 4. where starts in a backward whirl end at η = 0.55 (centred bearing): Hertz at α = 0.08 and
#    5 s/m, linear kc = 1e7 N/m
basin=(--eta 0.55 --start whirl --x start.radius 1.0:2.2:25 --y start.ratio -4:-1:16 \
  --transient 300 --sampled 100 --no-lyapunov --fresh)
fig basin-055-hertz-alpha0.08 map --alpha 0.08 "${basin[@]}"
fig basin-055-hertz-alpha5 map --alpha 5 "${basin[@]}"
fig basin-055-linear map --contact-law linear "${basin[@]}"
# 5. Fig. 7 under the reading α = 0.08 s/m, xs = 0.75 c; Fig. 5's nearest: the rolling whip
fig fig7-reading-section poincare --bearing-xs 0.75c --alpha 0.08 --eta 1.28 "${rb[@]}" "${long[@]}"
fig fig7-reading-orbit simulate --bearing-xs 0.75c --alpha 0.08 --eta 1.28 "${window[@]}"
fig fig5-whirl-section poincare --alpha 0.08 --eta 0.55 --start whirl --start-radius 2 \
  "${rb[@]}" "${long[@]}"
fig fig5-whirl-orbit simulate --alpha 0.08 --eta 0.55 --start whirl --start-radius 2 "${window[@]}"
# 6. Fig. 3 under the reading, both protocols
fig fig3-reading-hertz bifurcation --bearing-xs 0.75c --alpha 0.08 "${rb[@]}" --fresh
# 7. the table of single runs: reading x start x offset x eta
table=$d/search-table.md
echo "| xs | α (s/m) | start | η | motion | λ exact | λ two-trajectory | K | contact fraction | ψ'/Ω |" > "$table"
echo "|---|---|---|---|---|---|---|---|---|---|" >> "$table"
for xs in 0.8c 0.75c; do for eta in 0.55 1.28; do for alpha in 5 1.7 0.3 0.08 0.04 1.4e-9; do
for start in given "race --start-angle 3.141592653589793" race whirl; do
  row() { "$rs" poincare --bearing-xs $xs --eta $eta --alpha $alpha --start $start \
    --rtol 1e-10 --separation 1e-5 --lyapunov-method "$1" "${long[@]}" --out "$d/search-point" |
    grep '^sampled'; }
  a=$(row variational); b=$(row two-trajectory)
  motion=$(sed 's/.* s: \([^ ]*\) (.*/\1/' <<<"$a")
  l1=$(sed 's/.*λ = \([^ ]*\) per.*/\1/' <<<"$a"); l2=$(sed 's/.*λ = \([^ ]*\) per.*/\1/' <<<"$b")
  k=$(sed 's/.*K = \([^)]*\)).*/\1/' <<<"$a")
  cf=$(sed 's/.*contact fraction \([^,]*\),.*/\1/' <<<"$a")
  w=$(sed 's/.*ψ.\/Ω \(.*\)$/\1/' <<<"$a")
  echo "| $xs | $alpha | ${start/ --start-angle 3.141592653589793/ at π} | $eta | $motion | $l1 | $l2 | $k | $cf | $w |" >> "$table"
done; done; done; done
# the section phase θ0 at the reading (0.75 c, α = 0.08 s/m, η = 1.28) and at 0.8 c, α = 5 s/m
echo >> "$table"
echo "| xs | α (s/m) | η | θ0 (rad) | motion | λ | K | X range on the section |" >> "$table"
echo "|---|---|---|---|---|---|---|---|" >> "$table"
for case in "0.75c 0.08" "0.8c 5"; do set -- $case
for phase in 0 1.5707963 3.1415927 4.712389; do
  a=$("$rs" poincare --bearing-xs $1 --alpha $2 --eta 1.28 --section-phase $phase "${rb[@]}" \
    "${long[@]}" --out "$d/search-point" | grep '^sampled')
  x=$(awk -F, 'NR > 1 { if (lo == "" || $3 < lo) lo = $3; if (hi == "" || $3 > hi) hi = $3 }
    END { printf "%.3f … %.3f", lo, hi }' "$d/search-point.csv")
  echo "| $1 | $2 | 1.28 | $phase | $(sed 's/.* s: \([^ ]*\) (.*/\1/' <<<"$a") | $(sed 's/.*λ = \([^ ]*\) per.*/\1/' <<<"$a") | $(sed 's/.*K = \([^)]*\)).*/\1/' <<<"$a") | $x |" >> "$table"
done; done
rm -f "$d/search-point".{csv,svg}
echo "[make-figures] wrote $table"
fi

echo "[make-figures] ${#pictures[@]} pictures in $d"
if $publish; then
  for p in "${pictures[@]}"; do cp "$d/$p" docs/figures/; done
  echo "[make-figures] published them into docs/figures/"
fi
