#!/usr/bin/env bash
# Rebuild the figure gallery: run the bundled thesis cases with winkrock and
# plot them (plots/wrplot) into OUTDIR (default out/gallery): PNGs under
# OUTDIR/img and the page OUTDIR/gallery.md.
#   bash scripts/gallery.sh [OUTDIR] [--short] [--pdf]
# --short: 1.5 s runs with 16 springs and fewer predict cases (CI: a broken
# script cannot land).  WR_CLI=path/to/winkrock uses that binary instead of
# building one (the ctest does this).
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/gallery
short=0
pdf=()
for a in "$@"; do
  case "$a" in
    --short) short=1 ;;
    --pdf) pdf=(--pdf) ;;
    -*) echo "usage: bash scripts/gallery.sh [OUTDIR] [--short] [--pdf]" >&2; exit 1 ;;
    *) out="$a" ;;
  esac
done
if [ -z "${WR_CLI:-}" ]; then
  bash scripts/build.sh
  WR_CLI=build/winkrock
fi
wr() { "$WR_CLI" "$@"; }
# fail early, with the launcher's message, when there is no usable Python
plots/wrplot --which-python >/dev/null

start=$(date +%s)
runs="$out/runs"
img="$out/img"
mkdir -p "$runs" "$img"
rm -f "$img"/*.png "$img"/*.pdf
if [ "$short" = 1 ]; then
  dyn=(--duration 1.5 --springs 16)
  push=(--steps 40 --springs 16)
  predict1=(cases/system1_cr_{0p18,5p5,10p85}kip_{1,3}pct.yaml)
  predict2=(cases/system2_cr_{0p8,6p8}kip_{1,3}pct.yaml)
else
  dyn=()
  push=(--steps 300)
  predict1=(cases/system1_cr_*.yaml)
  predict2=(cases/system2_cr_*.yaml)
fi

md="$out/gallery.md"
{
  echo "# winkrock gallery"
  echo
  echo "Figures from winkrock's own outputs for the bundled thesis cases (Kalliontzis 2014),"
  echo "made by \`bash scripts/gallery.sh$([ "$short" = 1 ] && echo " --short")\`"
  if [ "$short" = 1 ]; then
    echo "(short runs: ${dyn[*]}; the full gallery runs each case as its file declares)."
  else
    echo "(each case as its file declares: duration, springs, output rate)."
  fi
  echo "Every axis carries the unit from the CSV header. Runs are in \`runs/\`."
  echo
} >"$md"

section() { printf '\n## %s\n\n' "$1" >>"$md"; }
# figure FILE CAPTION -- WRPLOT-ARGS...: queue img/FILE.png, add it to the page
# (the figures are drawn at the end by one `wrplot batch`)
jobs="$out/figures.jobs"
: >"$jobs"
figure() {
  local file="$1" caption="$2"
  shift 3
  printf '%q ' "$@" --out "$img/$file.png" "${pdf[@]}" >>"$jobs"
  echo >>"$jobs"
  printf '![%s](img/%s.png)\n\n*%s*\n\n' "$caption" "$file" "$caption" >>"$md"
}
compare() { wr compare "cases/$1.yaml" --out "$runs/$1" "${dyn[@]}" >"$runs/$1.txt"; }

section "Free rocking, Systems 1-3 (Chapter 3)"
for s in system1_free_3pct system2_free_3pct system3_free_3pct; do
  compare "$s"
  figure "${s}_history" "$s: angular displacement, Winkler model vs SRM and MFRM (cf. Fig 3-9, 3-14, 3-15)" -- history "$runs/$s"
done
s=system1_free_3pct
figure "${s}_phase" "$s: phase diagram, first 3 s, Winkler model vs SRM (cf. Fig 3-18..3-20)" -- phase "$runs/$s" --tmax 3
figure "${s}_quarter_period" "$s: quarter period vs amplitude (cf. Fig 3-11)" -- quarter-period "$runs/$s"
figure "${s}_impacts" "$s: COR and energy loss per impact vs approach velocity (cf. Fig 3-26)" -- impacts "$runs/$s"
figure "${s}_energy" "$s: energy content and dissipation channels (cf. Fig 3-21..3-24)" -- energy "$runs/$s"
figure "${s}_neutral_axis" "$s: neutral-axis depth, neutral axis and rotation centre vs time and theta (cf. Fig 3-37)" -- neutral-axis "$runs/$s" --tmax 1.5

section "Controlled rocking, System 1 with F_PT = 5.5 kip at 3% drift (Chapter 4)"
s=system1_cr_5p5kip_3pct
compare "$s"
wr pushover "cases/$s.yaml" --cyclic --out "$runs/${s}_pushover" "${push[@]}" --quiet
figure "${s}_history" "$s: angular displacement, Winkler model vs SRM-CR, SRM-CR with r_PT, simplified COR (cf. Fig 4-17, 4-18)" -- history "$runs/$s"
figure "${s}_phase" "$s: phase diagram, first 2 s, Winkler model vs SRM-CR (cf. Fig 4-19)" -- phase "$runs/$s" --tmax 2
figure "${s}_quarter_period" "$s: quarter period vs amplitude (cf. Fig 4-14)" -- quarter-period "$runs/$s"
figure "${s}_impacts" "$s: COR and energy loss per impact (cf. Fig 4-21)" -- impacts "$runs/$s"
figure "${s}_tendon" "$s: tendon force and elongation vs theta, dynamic and static (cf. Fig 4-13)" -- tendon "$runs/$s" --pushover "$runs/${s}_pushover/pushover.csv"
figure "${s}_neutral_axis" "$s: neutral axis and rotation centre, dynamic and static (cf. Fig 4-11)" -- neutral-axis "$runs/$s" --pushover "$runs/${s}_pushover/pushover.csv" --tmax 1
figure "${s}_energy" "$s: energy content, with the tendon's strain energy, and dissipation (cf. Fig A-8)" -- energy "$runs/$s"
figure "${s}_pushover" "$s: cyclic pushover (static, jack at the top): base moment, contact length, neutral axis, r_PT" -- pushover "$runs/${s}_pushover"

section "r_PT vs F_PT (Eq 4-16, cf. Fig 4-16)"
wr predict "${predict1[@]}" --out "$runs/predict_system1" >"$runs/predict_system1.txt"
wr predict "${predict2[@]}" --out "$runs/predict_system2" >"$runs/predict_system2.txt"
figure "rpt_fpt" "r_PT of the Winkler model at the release drift vs F_PT, Systems 1 and 2 (filled), and of a rigid column with the same strand (open)" -- rpt "$runs/predict_system1" "$runs/predict_system2" --labels "System 1,System 2"

section "Flexible column, System 2 at 3% (three bending modes)"
s=system2_free_3pct_flexible
compare "$s"
figure "${s}_history" "$s: the flexible and the rigid-column Winkler models vs SRM" -- history "$runs/$s"
figure "${s}_energy" "$s: energy, with the column's modal energy and damping" -- energy "$runs/$s"

section "Diagnose: a record with an undeclared base inclination"
# a record sampled from the model with beta = 0.01 rad (the grout pads of
# Fig 3-11), 120 Hz, noise 2e-5 rad, an offset and 0.3 s of rest before the
# release; diagnosed on the level case as declared
if [ "$short" = 1 ]; then dg=(--springs 4 --duration 2); else dg=(--springs 8 --duration 4); fi
wr synth cases/system1_free_3pct.yaml "${dg[@]}" --set pad.inclination=0.01 --noise 2e-5 --offset 3e-4 --pre 0.3 \
  --out "$runs/beta_record.csv" --quiet
wr diagnose cases/system1_free_3pct.yaml "$runs/beta_record.csv" "${dg[@]}" --out "$runs/diagnose_beta" --quiet
sed -n '/^Error before/,$p' "$runs/diagnose_beta/diagnose.md" >>"$md"
echo >>"$md"
figure "diagnose_beta" "diagnose: the record, the fitted declared (level) model, the residuals, and the model with the effects found; each step's fit error" -- diagnose "$runs/diagnose_beta"

plots/wrplot batch "$jobs" >/dev/null
n=$(ls "$img"/*.png | wc -l)
echo "gallery: $n figures in $img, page $md ($(( $(date +%s) - start )) s)"
