#!/usr/bin/env bash
# ctest test_plots: the figure scripts (plots/), their input errors, the
# launcher's message and the CLI's --plot (tests/test_plots.py).  It FAILS,
# never skips, when no Python 3 with matplotlib and numpy is found: CI installs
# them (scripts/setup.sh), so a missing one is a broken setup.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! py="$(plots/wrplot --which-python)"; then
  echo "test_plots: FAIL: no Python 3 with matplotlib and numpy (see above)" >&2
  exit 1
fi
# the launcher found it through PATH / /usr/bin/python3 above; the test's many
# launcher calls reuse it rather than probe again
export WR_PYTHON="$py"
exec "$py" tests/test_plots.py
