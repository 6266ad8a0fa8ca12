#!/usr/bin/env bash
# bench_sim_bench's and bench_studio_bench's usage errors, found before any work: each bad flag
# or value named, exit code 2, nothing measured; --curve-svg never replaces an input and needs
# its directory.
#   bench_flags_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1 src=$2
bench="$build/bench/bench_sim_bench"
work="$build/bench_flags_test"
rm -rf "$work" && mkdir -p "$work"
fail=0
# expect "ARGS" "TEXT": exit 2 with TEXT on stderr and nothing on stdout.
expect() {
  local args=$1 text=$2 code
  # shellcheck disable=SC2086
  (cd "$src" && exec "$bench" $args) >"$work/out" 2>"$work/err"
  code=$?
  if [[ $code -ne 2 ]]; then echo "FAIL: '$args' exited $code, not 2"; fail=1; fi
  if ! grep -qF -- "$text" "$work/err"; then echo "FAIL: '$args' said '$(cat "$work/err")', not '$text'"; fail=1; fi
  if [[ -s "$work/out" ]]; then echo "FAIL: '$args' printed: $(head -c 200 "$work/out")"; fail=1; fi
}
expect "--seconds" "--seconds needs a value"
expect "--seconds abc" "--seconds 'abc': expected a number from 0.1"
expect "--seconds 0" "--seconds '0': expected a number"
expect "--repeats 1.5" "--repeats '1.5': expected a whole number from 1 to 1000"
expect "--threads 0" "--threads '0': expected a whole number from 1 to 256"
expect "--point-budget -3" "--point-budget '-3': expected a number from 1"
expect "--only wanderer" "--only 'wanderer': expected rules, wander, enki or curve"
expect "--only" "--only needs one of rules, wander, enki, curve"
expect "--curve-svg" "--curve-svg needs a file"
expect "--frobnicate" "unknown option '--frobnicate'"
expect "--curve-svg $work/no/such/dir/x.svg" "no directory '$work/no/such/dir'"
# An input is never the figure: a rule file, a shipped scenario, a scenario given.
before=$(sha256sum "$src/rules/yamada-saito.sbs" "$src/sim/scenarios/swarm-10k.toml")
expect "--only curve --curve-svg rules/yamada-saito.sbs" "--curve-svg 'rules/yamada-saito.sbs' is an input"
expect "--only curve --curve-svg sim/scenarios/../scenarios/swarm-10k.toml" "is an input ($src/sim/scenarios/swarm-10k.toml)"
printf '[[robots]]\ncount = 4\n[[boxes]]\nkind = "heavy"\n' >"$work/mine.toml"
cp "$work/mine.toml" "$work/mine.copy"
expect "$work/mine.toml --curve-svg $work/mine.toml" "--curve-svg '$work/mine.toml' is an input"
after=$(sha256sum "$src/rules/yamada-saito.sbs" "$src/sim/scenarios/swarm-10k.toml")
[[ "$before" == "$after" ]] || { echo "FAIL: an input changed"; fail=1; }
cmp -s "$work/mine.copy" "$work/mine.toml" || { echo "FAIL: the given scenario changed"; fail=1; }
# The studio's bench reads its numbers with the same reader, and a rule file it cannot read is
# a message, not an abort.
bench="$build/bench/bench_studio_bench"
expect "--rounds x" "--rounds 'x': expected a whole number from 1 to 10000"
expect "--rounds 0" "--rounds '0': expected a whole number from 1 to 10000"
expect "--rounds" "--rounds needs a value"
expect "--frobnicate" "unknown flag \`--frobnicate\`"
expect "$work/no-such.sbs --rounds 1" "cannot read"
exit $fail
