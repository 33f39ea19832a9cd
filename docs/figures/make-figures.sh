#!/usr/bin/env bash
# Re-make every picture of docs/figures.md (about 30 s on 2 cores) and docs/touchdown.md
# (a few seconds for sections 1-3, about 10 s for section 5).
# Usage: docs/figures/make-figures.sh [--publish] [paper] [touchdown] [drop]
#   Writes the pictures and their CSV files into out/figures/ (nothing into the sources).
#   --publish then copies the pictures (SVG, and the PNG of fig3-misaligned-linear) into
#   docs/figures/, the committed copies the pages show.
#   paper, touchdown, drop: only the pictures of docs/figures.md, of docs/touchdown.md
#   sections 1-3, or of its section 5, the drop study (default: all).
set -euo pipefail
publish=false
sections=()
for arg in "$@"; do
  case "$arg" in
    --publish) publish=true ;;
    paper|touchdown|drop) sections+=("$arg") ;;
    *) echo "usage: $0 [--publish] [paper] [touchdown] [drop]" >&2; exit 2 ;;
  esac
done
[ ${#sections[@]} -gt 0 ] || sections=(paper touchdown drop)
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
# g = 9.81, eta = 1.5, AMB off at 0.01 s, 1 s after it): the default drop, a drop into
# backward whirl, the mu sweeps on both races; the default drop and the fixed race's mu
# sweep in torque mode
if wants drop; then
fig drop-rotating drop --race-motion rotating --contact-frictionModel stickSlip
fig drop-fixed-mu0.1 drop --race-motion fixed --contact-frictionModel stickSlip --mu 0.1
fig drop-mu-fixed drop --race-motion fixed --contact-frictionModel stickSlip \
  --sweep contact.mu 0.05:0.3:11 --fresh
fig drop-mu-rotating drop --race-motion rotating --contact-frictionModel stickSlip \
  --sweep contact.mu 0.05:0.3:11 --fresh
# section 5.3: the same drops with the spin as a state (the drive off with the AMB)
fig drop-rotating-torque drop --race-motion rotating --contact-frictionModel stickSlip \
  --drive-mode torque
fig drop-mu-fixed-torque drop --race-motion fixed --contact-frictionModel stickSlip \
  --drive-mode torque --sweep contact.mu 0.05:0.3:11 --fresh
fi

echo "[make-figures] ${#pictures[@]} pictures in $d"
if $publish; then
  for p in "${pictures[@]}"; do cp "$d/$p" docs/figures/; done
  echo "[make-figures] published them into docs/figures/"
fi
