#!/usr/bin/env bash
# The documentation as a reader meets it: every page under docs/ listed in the README's
# Documentation section, every docs/ page the README or a page names exists, and no "issue N"
# that nothing in the repository resolves. Run by CTest (Docs.EveryPageListedNamedAndWithoutIssueNumbers).
set -euo pipefail
root=$1
cd "$root"
status=0
listed=$(awk '/^## Documentation/ { on = 1; next } /^## / { on = 0 } on' README.md)
for page in docs/*.md; do
  grep -q "\`$page\`" <<< "$listed" || { echo "check-docs: $page is not listed in the README's Documentation section" >&2; status=1; }
done
# each page under one of the four kinds a reader looks for (tutorial, how-to, reference, background)
kinds=$(grep -c '^### \(Tutorial\|How-to guides\|Reference\|Background\)' <<< "$listed" || true)
[ "$kinds" = 4 ] || { echo "check-docs: the Documentation section has $kinds of its four groups (Tutorial, How-to guides, Reference, Background)" >&2; status=1; }
for page in docs/*.md; do
  n=$(grep -c "^- \`$page\`" <<< "$listed" || true)
  [ "$n" = 1 ] || { echo "check-docs: $page is listed $n times; list it once, under its kind" >&2; status=1; }
done
for named in $(grep -oh 'docs/[a-z0-9-]*\.md' README.md docs/*.md | sort -u); do
  [ -f "$named" ] || { echo "check-docs: $named is named but does not exist" >&2; status=1; }
done
if grep -n 'issues\? [0-9]\+' README.md docs/*.md >&2; then
  echo "check-docs: the lines above cite issue numbers a reader cannot resolve" >&2
  status=1
fi
[ "$status" = 0 ] && echo "check-docs: $(ls docs/*.md | wc -l) pages listed, every named page exists, no issue numbers"
exit "$status"
