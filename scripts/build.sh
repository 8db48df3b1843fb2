#!/usr/bin/env bash
# Installs missing dependencies, configures (once) and builds build/liggghts and the
# unit tests. Re-running only rebuilds what changed; ccache makes a clean rebuild fast.
# Extra arguments go to cmake's configure step, e.g. -DLIGGGHTS_SOURCE_DIR=/path.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${SLAKING_BUILD_DIR:-$repo/build}

bash "$repo/scripts/install-deps.sh"

# Relative paths in ccache's hash: clones and worktrees in other folders share hits.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$repo}
export CCACHE_NOHASHDIR=1

if [ ! -f "$build/CMakeCache.txt" ] || [ $# -gt 0 ]; then
  cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
fi
start=$(date +%s)
cmake --build "$build" -j"$(nproc)"
echo "build.sh: $build/liggghts is up to date ($(( $(date +%s) - start )) s)"
