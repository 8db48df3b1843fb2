#!/usr/bin/env bash
# Build time and binary size: our contact-model whitelist against LIGGGHTS' generated
# default list. Both build from scratch without ccache, one after the other.
# Usage: bash bench/bench_build_models.sh   -> bench/results/build_models.json
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export CCACHE_DISABLE=1
results=()
for list in ours upstream; do
  if [ "$list" = ours ]; then option=(); else option=(-DSLAKING_MODEL_WHITELIST=upstream); fi
  cmake -S "$repo" -B "$work/$list" -DSLAKING_UNIT_TESTS=OFF "${option[@]}" > "$work/$list.configure.log"
  start=$(date +%s.%N)
  cmake --build "$work/$list" -j"$(nproc)" > "$work/$list.build.log"
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  bytes=$(stat -c %s "$work/$list/liggghts")
  combinations=$(grep -c '^GRAN_MODEL' "$work/$list/liggghts-src/src/style_contact_model.h")
  echo "$list: $combinations combinations, build ${seconds} s, binary $bytes bytes"
  results+=("\"$list\": {\"combinations\": $combinations, \"build_seconds\": $seconds, \"binary_bytes\": $bytes}")
done
mkdir -p "$repo/bench/results"
{
  echo "{"
  echo "  \"benchmark\": \"clean build (no ccache, -j$(nproc)): our whitelist vs LIGGGHTS' generated list\","
  echo "  \"date\": \"$(date -u +%Y-%m-%dT%H:%M:%SZ)\","
  echo "  ${results[0]},"
  echo "  ${results[1]}"
  echo "}"
} > "$repo/bench/results/build_models.json"
cat "$repo/bench/results/build_models.json"
