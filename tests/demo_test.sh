#!/usr/bin/env bash
# script/demo as a person runs it, on the built sbs (SBS=, so it neither installs nor builds)
# and 2 trials a situation: every file it says it wrote exists, and its output ends with the
# paper's file and the improved one side by side, situation by situation, then that list.
#   demo_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd) src=$2
work=$build/demo_test
rm -rf "$work" && mkdir -p "$work"
fail=0
SBS=$build/sbs TRIALS=2 JOBS=2 RESULTS=$work/results "$src/script/demo" >"$work/out.txt" 2>"$work/err.txt" ||
  { echo "FAIL: script/demo exits $?: $(tail -n 3 "$work/err.txt")"; exit 1; }
out=$work/out.txt
# The end: the comparison (A the paper's, B steady-push), a row per situation, then the list.
last_a=$(grep -n '^A rules/yamada-saito.sbs$' "$out" | tail -n 1 | cut -d: -f1)
[[ -n $last_a ]] || { echo "FAIL: the demo prints no comparison"; exit 1; }
tail -n +"$last_a" "$out" > "$work/end.txt"
grep -q '^B rules/steady-push.sbs$' "$work/end.txt" || { echo "FAIL: the comparison's B is not steady-push"; fail=1; }
for s in S1 S2 S3 S4; do
  grep -qE "^$s +2 +[0-9]+ \(" "$work/end.txt" || { echo "FAIL: the comparison has no $s row"; fail=1; }
done
grep -q '^S4: cannot succeed by design' "$work/end.txt" || { echo "FAIL: S4's 0% is not said to be the design"; fail=1; }
list=$(sed -n '/^demo: wrote in /,$p' "$work/end.txt")
[[ -n $list ]] || { echo "FAIL: the demo does not end with what it wrote"; fail=1; }
[[ $(tail -n 1 "$out") == "  "* ]] || { echo "FAIL: the list is not the last thing printed"; fail=1; }
for f in steady-push.txt steady-push.json steady-push/ yamada-saito.txt yamada-saito.json yamada-saito/ \
         yamada-saito-vs-steady-push.txt yamada-saito-vs-steady-push.svg; do
  grep -q "^  $f " <<<"$list" || { echo "FAIL: the list does not name $f"; fail=1; }
  [[ -e $work/results/$f ]] || { echo "FAIL: $f is listed but not written"; fail=1; }
done
for s in S1 S2 S3 S4; do
  [[ -s $work/results/yamada-saito/$s.html ]] || { echo "FAIL: no replay of $s"; fail=1; }
done
[[ $fail == 0 ]] && echo "ok: script/demo wrote $(find "$work/results" -type f | wc -l) files and ended with the comparison"
exit $fail
