#!/usr/bin/env bash
# script/figures end to end, in a scratch folder: one trial a point, 2 simulated s a trial. Every
# sweep's figure, table and JSON, and every situation's trajectory, must be written.
set -euo pipefail
src=$1 bin=$2
out=$(mktemp -d "$bin/figures-test.XXXXXX")
trap 'rm -rf "$out"' EXIT
SBS="$bin/sbs" TRIALS=1 TIME=2 JOBS=1 NO_STUDIO=1 IMG="$out/img" STUDY="$out/study" "$src/script/figures" 2>"$out/log"
fail=0
sweeps=$(grep -c '^sweep \|^  sweep ' "$src/script/figures")
n=$(find "$out/img/study" -name '*.svg' | wc -l)
# the S1/S2 loop's four lines make eight sweeps, the rest one or more situations each
[ "$n" -ge "$sweeps" ] || { echo "FAIL: $n sweep figures for $sweeps sweep lines"; fail=1; }
for f in "$out"/img/study/*.svg; do
  name=$(basename "$f" .svg)
  grep -q '<polyline class="rate"' "$f" || { echo "FAIL: $name.svg has no success line"; fail=1; }
  [ -s "$out/study/$name.json" ] || { echo "FAIL: no $name.json"; fail=1; }
  grep -q "trials" "$out/study/$name.txt" || { echo "FAIL: $name.txt has no table"; fail=1; }
done
for s in heavy_box_mass_g-S3 tyre_friction-S1 tyre_friction-S2 tyre_friction-S3 light_noise_relative-S3; do
  [ -f "$out/img/study/$s.svg" ] || { echo "FAIL: no $s.svg"; fail=1; }
done
for r in yamada-saito steady-push; do
  for s in S1 S2 S3 S4; do
    grep -q '<svg' "$out/img/$r/$s.svg" 2>/dev/null || { echo "FAIL: no trajectory $r/$s.svg"; fail=1; }
  done
done
grep -q '<svg' "$out/img/yamada-saito-summary.svg" || { echo "FAIL: no yamada-saito-summary.svg"; fail=1; }
grep -q '<html\|<!DOCTYPE' "$out/img/yamada-saito/S3.html" || { echo "FAIL: no replay S3.html"; fail=1; }
[ -z "$(ls -A "$out/study"/*.part 2>/dev/null)" ] || { echo "FAIL: a .part file was left"; fail=1; }
[ "$fail" = 0 ] && echo "script/figures: $n sweep figures, 8 trajectories, 1 replay"
exit "$fail"
