#!/usr/bin/env bash
# Lists the functions longer than 60 lines in common/ and services/ (test folders excluded) and
# fails on any not in deploy/function_length_allow.txt, or on an allow-list entry that no longer
# needs to be there. Needs universal-ctags (deploy/setup.sh installs it).
#   deploy/check_function_length.sh [SOURCE_DIR]
set -euo pipefail
root="$(cd "${1:-$(dirname "${BASH_SOURCE[0]}")/..}" && pwd)"
allow="$root/deploy/function_length_allow.txt"
limit=60

if ! ctags --version 2>/dev/null | grep -q 'Universal Ctags'; then
  echo "check_function_length: universal-ctags not found (Debian package universal-ctags; deploy/setup.sh installs it)" >&2
  exit 2
fi

# One line per function definition: "<lines> <file>:<line> <scope>::<name>". Anonymous
# namespaces carry a per-run hash in ctags' scope; dropped so the names are stable.
long="$(cd "$root" && ctags -R --languages=C++ --kinds-C++=f --fields=+ne -x \
          --_xformat='%{line} %{end} %{input} %{scope}::%{name}' common services |
        awk -v limit="$limit" '$3 !~ /(^|\/)test\// { n = $2 - $1 + 1; if (n > limit) print n, $3 ":" $1, $4 }' |
        sed -E 's/__anon[0-9a-f]+:://g; s/ ::/ /' | sort -k2)"

# Allow-list lines: "<file> <function>  # <reason>"; the reason is required.
declare -A allowed=()
while IFS= read -r line; do
  case "$line" in ''|'#'*) continue ;; esac
  entry="$(sed -E 's/[[:space:]]*#.*//' <<<"$line")"
  if [[ "$line" != *'#'* || -z "$(sed -E 's/^[^#]*#[[:space:]]*//' <<<"$line")" ]]; then
    echo "check_function_length: $allow: entry without a reason: '$line'" >&2
    exit 2
  fi
  allowed["$entry"]=0
done <"$allow"

status=0
while read -r n where name; do
  [ -n "${n:-}" ] || continue
  key="${where%%:*} $name"
  if [ -n "${allowed[$key]+x}" ]; then
    allowed["$key"]=1
    echo "allowed: $where $name: $n lines"
  else
    echo "TOO LONG: $where $name: $n lines (> $limit: split it into named stages, or allow-list it with a reason)"
    status=1
  fi
done <<<"$long"
for key in "${!allowed[@]}"; do
  if [ "${allowed[$key]}" = 0 ]; then
    echo "STALE: allow-list entry '$key' is no longer over $limit lines (or gone): remove it"
    status=1
  fi
done
[ "$status" = 0 ] && echo "check_function_length: no function over $limit lines outside the allow-list"
exit "$status"
