#!/usr/bin/env bash
# The repository speaks of itself, not of how it was worked on, and refers
# only to what it holds. Fails, listing the places, when a tracked file
#   - says "session" (history belongs in git and CHANGELOG.md),
#   - names a file of a workspace outside the repository (shared/..., /work/...),
#   - links (Markdown) to a relative path that does not exist.
set -euo pipefail
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
status=0
self=scripts/check-house.sh

words=$(git grep -n -I -i -w -E 'sessions?' -- . ":!$self" || true)
if [ -n "$words" ]; then
  echo "the word 'session' (history goes in git and CHANGELOG.md):"
  echo "$words"
  status=1
fi

outside=$(git grep -n -I -E '(\.\./)?shared/(notes|paper|geometry-format)|/work/' -- . ":!$self" || true)
if [ -n "$outside" ]; then
  echo "references to files outside the repository:"
  echo "$outside"
  status=1
fi

# Relative Markdown links: [text](path) with no scheme whose target names a
# file or folder (has a dot or a slash), checked from the file's folder.
while IFS= read -r file; do
  dir=$(dirname "$file")
  while IFS= read -r target; do
    path=${target%%#*}
    [ -z "$path" ] && continue
    if [ ! -e "$dir/$path" ]; then
      echo "$file: broken link to $target"
      status=1
    fi
  done < <(grep -o -E '\]\([^)[:space:]]+\)' "$file" | sed -E 's/^\]\((.*)\)$/\1/' | grep -v -E '^[a-z]+:' | grep -E '[./]' || true)
done < <(git ls-files '*.md')

if [ "$status" -eq 0 ]; then
  echo "house check: no history words, no outside references, every relative link resolves"
fi
exit "$status"
