#!/usr/bin/env bash
# `cmake --install` of the build tree into a scratch prefix: the binary runs from there, the
# manual page renders with man(1) and names every command, and the bash completion completes
# commands and a command's options. Run by CTest (Install.PutsTheBinaryManualAndCompletionInPlace).
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
"$prefix/bin/flexgrip" --version | grep -q '^flexgrip 0.1.0 (commit '
page=$(MANWIDTH=100 man -l "$prefix/share/man/man1/flexgrip.1" 2> /dev/null)
commands=$("$prefix/bin/flexgrip" --help | awk '/^Subcommands:/ { on = 1; next } on && NF { print $1 }')
[ "$(wc -w <<< "$commands")" -ge 20 ] || { echo "check-install: --help listed only: $commands" >&2; exit 1; }
for command in $commands; do
  grep -q "^   $command\$" <<< "$page" || { echo "check-install: the manual page has no section for $command" >&2; exit 1; }
done
grep -q -- '--set KEY=VALUE' <<< "$page"
# shellcheck source=/dev/null
source "$prefix/share/bash-completion/completions/flexgrip"
COMP_WORDS=(flexgrip sw); COMP_CWORD=1; _flexgrip
[ "${COMPREPLY[*]}" = "sweep" ] || { echo "check-install: 'flexgrip sw' completed to '${COMPREPLY[*]}'" >&2; exit 1; }
COMP_WORDS=(flexgrip --set a=1 sweep --sl); COMP_CWORD=4; _flexgrip
[ "${COMPREPLY[*]}" = "--slice" ] || { echo "check-install: 'flexgrip sweep --sl' completed to '${COMPREPLY[*]}'" >&2; exit 1; }
COMP_WORDS=(flexgrip render h); COMP_CWORD=2; _flexgrip
[ "${COMPREPLY[*]}" = "hinge" ] || { echo "check-install: 'flexgrip render h' completed to '${COMPREPLY[*]}'" >&2; exit 1; }
COMP_WORDS=(flexgrip plot w); COMP_CWORD=2; _flexgrip || true  # compgen fails when nothing matches
[ -z "${COMPREPLY[*]}" ] || { echo "check-install: 'flexgrip plot w' offered '${COMPREPLY[*]}' (a placeholder, not a value)" >&2; exit 1; }
grep -q '^EXAMPLES' <<< "$page" && grep -q 'flexgrip render hinge --id 3' <<< "$page" ||
  { echo "check-install: the manual page has no EXAMPLES section with the render example" >&2; exit 1; }
COMP_WORDS=(flexgrip --pro); COMP_CWORD=1; _flexgrip
[ "${COMPREPLY[*]}" = "--progress" ] || { echo "check-install: 'flexgrip --pro' completed to '${COMPREPLY[*]}'" >&2; exit 1; }
echo "check-install: binary, manual page and completion in place under a scratch prefix"
