#!/usr/bin/env bash
# The man pages as a person reads them: `sbs generate-docs` writes them, `man -l` renders each
# (groff, as man shows it), and the text must read as a page, not as its source: no Markdown
# table rows or backticks, no CLI11 type labels, no path of the source tree (build/sbs, rules/:
# the installed places instead); sbs(5)'s tables are boxed tables; every command's page has a
# DESCRIPTION that is not its NAME, each option's default, EXAMPLES that run (exit 0) as
# pasted, and an OUTPUT or FILES section. And --help:
# "sbs" in its usage line, positionals without CLI11's type, examples and where the pages are;
# bash and zsh completion of values (choices, shipped scenarios and models, .sbs files).
#   man_pages_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
work=$(cd "$build" && pwd)/man_pages_test
rm -rf "$work" && mkdir -p "$work"
"$build/sbs" generate-docs --man-dir "$work/man" --language "$src/docs/language.md" \
  --bash "$work/sbs.bash" --zsh "$work/_sbs" --version-text test \
  --data-dir /usr/share/sbs --doc-dir /usr/share/doc/sbs
fail=0
for page in "$work"/man/man1/*.1 "$work"/man/man5/sbs.5; do
  text=$(MANWIDTH=100 man -l "$page" 2>"$work/warnings.txt")
  name=$(basename "$page")
  printf '%s\n' "$text" > "$work/$name.txt"
  check() { if grep -qE -- "$1" "$work/$name.txt"; then echo "FAIL: $name shows $2: $(grep -m1 -E -- "$1" "$work/$name.txt")"; fail=1; fi; }
  check '^ *\| *-{3}' 'a Markdown table rule'
  check '^ *\| .* \|$' 'a Markdown table row'
  check '`' 'a backtick'
  check 'build/' 'build/ (an installed user has sbs)'
  # The places an installed user has (/usr/share/sbs/rules/...), not the clone's.
  check '(^|[^[:alnum:]/._-])(rules|sim|docs|robots|lang|runtime|tests|cli|lab|studio|view|editors|script)/' \
    'a path of the source tree'
  check '[A-Z]+:\{' 'a CLI11 type label'
  check '-h,--help' 'CLI11'"'"'s -h,--help'
  [[ -s $work/warnings.txt ]] && { echo "FAIL: man warns on $name: $(head -n 1 "$work/warnings.txt")"; fail=1; }
done
grep -q '┌' "$work/sbs.5.txt" || grep -q '^ *+-' "$work/sbs.5.txt" || { echo "FAIL: sbs(5) has no boxed table"; fail=1; }
grep -qE '│ *drive\(L, R\) *│' "$work/sbs.5.txt" || { echo "FAIL: sbs(5)'s primitive table lacks its drive row"; fail=1; }
for section in DESCRIPTION EXAMPLES OUTPUT; do
  grep -q "^$section" "$work/sbs-experiment.1.txt" || { echo "FAIL: sbs-experiment(1) has no $section"; fail=1; }
done
grep -q 'default and paper: 30' "$work/sbs-experiment.1.txt" || { echo "FAIL: sbs-experiment(1) does not give --trials' default"; fail=1; }
grep -q 'default: all' "$work/sbs-experiment.1.txt" || { echo "FAIL: sbs-experiment(1) does not give --situation's default"; fail=1; }
grep -q '/usr/share/doc/sbs/tutorial.md' "$work/sbs.5.txt" || { echo "FAIL: sbs(5) does not name the installed tutorial"; fail=1; }
grep -q 'lang/grammar.hpp' "$work/sbs.5.txt" && { echo "FAIL: sbs(5) names the source code"; fail=1; }
grep -q '/usr/share/sbs/rules/' "$work/sbs.1.txt" || { echo "FAIL: sbs(1)'s FILES does not name the data dir"; fail=1; }
# Every command's page teaches: a DESCRIPTION, EXAMPLES, what it prints or writes; and each
# example runs as a person pastes it (exit 0), from a scratch folder, the installed data dir's
# files being the source tree's. `CMD &` is a server: it runs on in the background once it has
# said something on stderr, and `kill %1` stops it, which must exit 0 too.
mkdir -p "$work/examples"
for page in "$work"/man/man1/sbs-*.1; do
  name=$(basename "$page" .1) txt=$work/$(basename "$page").txt
  for section in DESCRIPTION EXAMPLES; do
    grep -q "^$section$" "$txt" || { echo "FAIL: $name(1) has no $section"; fail=1; }
  done
  grep -qE '^(OUTPUT|FILES)$' "$txt" || { echo "FAIL: $name(1) says neither what it prints (OUTPUT) nor what it writes (FILES)"; fail=1; }
  desc=$(sed -n '/^DESCRIPTION$/{n;p;q}' "$txt" | sed 's/^ *//')
  purpose=$(sed -n '/^NAME$/{n;p;q}' "$txt" | sed 's/^ *[^ ]* *- *//')
  [[ -n $desc && ${desc:0:30} != "${purpose:0:30}" ]] || { echo "FAIL: $name(1)'s DESCRIPTION repeats its NAME"; fail=1; }
  # Each option with a value says its default (or that it is required, or has none); an
  # output file's is to write nothing. From the page's source: .TP, the flag, its text.
  awk -v page="$name" '/^\.TP$/ { getline flag; getline text
      if (flag ~ /^\\fB/ && flag ~ /\\fI/ && flag !~ /\\fI(FILE|DIR)\\fR$/ && text !~ /default|required/)
        print "FAIL: " page "(1): " flag " does not say its default" }' "$page" | sed 's/\\f[BIR]//g; s/\\-/-/g' | grep . && fail=1
  script=$work/examples/$name.sh
  # The examples' command lines: indented past the section's text (11 columns).
  awk '/^EXAMPLES$/ { on = 1; next } /^[A-Z]/ { on = 0 } on && /^           / { print substr($0, 12) }' "$txt" |
    sed -e "s#/usr/share/sbs/rules/#$src/rules/#g" -e "s#/usr/share/sbs/scenarios/#$src/sim/scenarios/#g" |
    sed -E -e 's#^(.*) &$#\1 2>bg.err \& until [[ -s bg.err ]] || ! kill -0 $! 2>/dev/null; do sleep 0.1; done#' \
           -e 's#^kill %1$#kill %1; wait %1#' > "$script"
  grep -qE '(^|\| )sbs ' "$script" || { echo "FAIL: $name(1)'s EXAMPLES has no sbs command"; fail=1; continue; }
  rm -rf "$work/examples/$name" && mkdir -p "$work/examples/$name"
  if ! (cd "$work/examples/$name" && PATH="$(cd "$build" && pwd):$PATH" bash -euo pipefail -x "$script" >log.txt 2>&1); then
    echo "FAIL: $name(1)'s EXAMPLES do not run: the end of $work/examples/$name/log.txt:"; tail -n 5 "$work/examples/$name/log.txt"; fail=1
  fi
done
grep -q 'could not be written' "$work/sbs.1.txt" || { echo "FAIL: sbs(1)'s exit status lacks the unwritable output"; fail=1; }
# --help, started by its path as from a build folder: the usage line names sbs, positionals
# read "FILE (required)", and the top level ends with examples and where the pages are.
help=$("$build/sbs" experiment --help)
grep -q '^Usage: sbs experiment \[OPTIONS\] FILE$' <<<"$help" || { echo "FAIL: experiment --help's usage line: $(grep Usage <<<"$help")"; fail=1; }
grep -q 'TEXT REQUIRED' <<<"$help" && { echo "FAIL: experiment --help shows CLI11's 'TEXT REQUIRED'"; fail=1; }
grep -q '^  FILE (required) ' <<<"$help" || { echo "FAIL: experiment --help does not say FILE is required"; fail=1; }
top_help=$("$build/sbs" --help) run_help=$("$build/sbs" run --help)  # whole: grep -q would close the pipe early
grep -q '^Examples: sbs check' <<<"$top_help" || { echo "FAIL: sbs --help has no examples"; fail=1; }
grep -q 'man sbs-COMMAND' <<<"$top_help" || { echo "FAIL: sbs --help does not say where the pages are"; fail=1; }
grep -q 'The shipped scenarios (--scenario NAME): .*swarm-400' <<<"$(tr '\n' ' ' <<<"$run_help")" || { echo "FAIL: sbs run --help does not list the shipped scenarios"; fail=1; }
# Each command's --help: its footer (what the man page is made of) wrapped at 100 columns, the
# commands of its examples indented as written (the first line is the command's one-line NAME).
for page in "$work"/man/man1/sbs-*.1; do
  cmd=$(basename "$page" .1) cmd=${cmd#sbs-}
  cmd_help=$("$build/sbs" "$cmd" --help)
  long=$(tail -n +2 <<<"$cmd_help" | awk 'length($0) > 100 && !/^ / { print substr($0, 1, 60) "..." }' | head -n 1)
  [[ -z $long ]] || { echo "FAIL: sbs $cmd --help has a line over 100 columns: $long"; fail=1; }
  grep -q '^Examples:$' <<<"$cmd_help" || { echo "FAIL: sbs $cmd --help has no examples"; fail=1; }
done
grep -q 'Examples: sbs check' "$work/sbs-check.1.txt" && { echo "FAIL: sbs-check(1) took the top level's examples as its description"; fail=1; }

# Bash completion of values, as Tab gives them: choices, shipped scenario and model names,
# .sbs files for FILE.
mkdir -p "$work/files" && touch "$work/files/a.sbs" "$work/files/b.txt"
complete_line() {
  (cd "$work/files" && bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); _sbs; echo "${COMPREPLY[*]}"' _ "$work/sbs.bash" "$@")
}
want() { local got; got=$(complete_line "${@:2}"); [[ $got == "$1" ]] || { echo "FAIL: Tab after '${*:2}' gives '$got', not '$1'"; fail=1; }; }
want 'S1 S2 S3 S4' sbs experiment --situation S
want 'swarm-100k swarm-10k swarm-400' sbs run --scenario sw
want 's3-to-s1 s3-to-s2 s3-to-s4' sbs studio a.sbs --scenario s3-to
want 'khepera' sbs run --model kh
want 'a.sbs' sbs check ''
zsh -n "$work/_sbs" 2>/dev/null || { command -v zsh >/dev/null && { echo "FAIL: _sbs is not zsh"; fail=1; }; }
grep -q "situation\[.*:(S1 S2 S3 S4 all)'" "$work/_sbs" || { echo "FAIL: zsh does not complete --situation's choices"; fail=1; }
[[ $fail == 0 ]] && echo "ok: $(ls "$work"/man/man1/*.1 | wc -l) man1 pages and sbs(5) read as pages"
exit $fail
