#!/usr/bin/env bash
# Lines of Rust under services/*/src at a commit, outside the `#[cfg(test)]` modules
# (each file counted up to its first `#[cfg(test)]` line), per service and in all.
# Usage: tests/benches/service_lines.sh [REV]   (default HEAD)
set -euo pipefail
rev=${1:-HEAD}
cd "$(dirname "$0")/../.."
total=0
for dir in $(git ls-tree -d --name-only "$rev" services/); do
  n=0
  for f in $(git ls-tree -r --name-only "$rev" "$dir" | grep '/src/.*\.rs$'); do
    m=$(git show "$rev:$f" | awk '/^#\[cfg\(test\)\]/{exit} {n++} END{print n+0}')
    n=$((n + m))
  done
  printf '%-28s %6d\n' "$dir" "$n"
  total=$((total + n))
done
printf '%-28s %6d\n' total "$total"
