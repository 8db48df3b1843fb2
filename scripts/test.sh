#!/usr/bin/env bash
# The test suite: builds what is missing, then runs pytest (which also runs the C++
# unit tests). Extra arguments go to pytest, e.g. `scripts/test.sh -m long` for the
# long runs that the default command leaves out.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bash "$repo/scripts/build.sh"
cd "$repo"
# Debian's python3 has the python3-* packages; a python3 earlier on PATH may not.
exec /usr/bin/python3 -m pytest "$@"
