#!/usr/bin/env bash
# The documented numbers against a fresh run: each claim below is a text the documentation says
# and what today's `flexgrip` prints for it (the README's control example; the design review's
# numbers in docs/run.md and docs/tutorial.md's steps). A number that drifts fails here rather than
# staying wrong in the docs. Run by CTest (Docs.TheDocumentedNumbersAreTodaysRun).
set -euo pipefail
build=$1
root=$2
flexgrip="$build/app/flexgrip"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
fail() { echo "check-doc-numbers: $*" >&2; status=1; }

# the README's example output, line by line, in `flexgrip control --sensors 2,8,10`
control=$("$flexgrip" --quiet control --sensors 2,8,10 | sed 's/^ *//')
block=$(awk '/^Example \(`flexgrip control --sensors 2,8,10`\):/ { on = 1; next } on && /^```$/ { n++; if (n == 2) exit; next } on && n == 1' "$root/README.md")
[ -n "$block" ] || fail "README.md has no example block for flexgrip control --sensors 2,8,10"
while IFS= read -r line; do
  [ -z "$line" ] && continue
  grep -qF -- "$line" <<< "$control" || fail "README.md shows \"$line\"; flexgrip control --sensors 2,8,10 prints: $control"
done <<< "$block"

# the design review of the thesis gripper (docs/run.md) against a fresh report
"$flexgrip" --quiet --out "$tmp/run" run --no-cache --cache-dir "$tmp/cache" --stages hinges,blm > /dev/null 2> "$tmp/err" ||
  { cat "$tmp/err" >&2; exit 1; }
report="$tmp/run/report.md"
claim() {  # claim DOC TEXT-IN-DOC REGEX-IN-REPORT
  grep -qF -- "$2" "$root/$1" || fail "$1 no longer says \"$2\" (update this check with it)"
  grep -qE -- "$3" "$report" || fail "$1 says \"$2\", but the fresh report has no line matching /$3/"
}
claim docs/run.md "5.02 N at f_a = 37.1 N on Appendix C" 'f_e,y = 5\.02 N at f_a = 37\.1 N\*\* on the thesis.s Appendix C matrices'
claim docs/run.md "6.80 N at 45.8 N on its own" "on flexgrip's own BLM of this design 6\.80 N at f_a = 45\.8 N"
claim docs/run.md "moves +5.73 N/mm with hinge 2's thickness" 'hinges\[2\]\.thickness` *\| *0\.864 mm *\| *\+5\.73 N/mm'
claim docs/run.md "hinge 5 at 24.1°, margin in use +49.0 % against +34.4 % over ±30°" '^\| 5 .*\| +\+34\.4 \|.*\| +24\.1 \|.*\| +\+49\.0 \|$'
claim docs/run.md "hinges 4 and 6 turn only 1.5°" '^\| 4 .*\| +1\.5 \|'
claim docs/run.md "and 1.1°" '^\| 6 .*\| +1\.1 \|'
[ "$status" = 0 ] && echo "check-doc-numbers: the README's control example and docs/run.md's design review are today's numbers"
exit "$status"
