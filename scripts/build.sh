#!/usr/bin/env bash
# Configure and build winkrock (warnings as errors) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWR_WERROR=ON >/dev/null
cmake --build build -j2
