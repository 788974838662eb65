#!/usr/bin/env bash
# Install, build and run the whole test suite: the GoogleTest suite under ctest, the folder
# dependency check, then the external command-line contract checks (when present beside the
# checkout, as on CI) for every section stray implements.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${STRAY_BUILD_DIR:-$here/build}"
bash "$here/scripts/setup.sh" "$build"
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)"
# The default run's report.html in headless Chromium: images load, no console error, the Answers
# table on the first screen, nothing outside its folder, a non-blank screenshot; --self-test
# breaks copies of it and expects each check to fail (tests/report/browser_check.py).
/usr/bin/python3 "$here/tests/report/browser_check.py" "$build/app/stray" --self-test
# The folder dependency rule of the house (README "Layout").
/usr/bin/python3 "$here/scripts/check_layout.py"

contract="$here/../shared/checks/cli_contract.py"
sections=(baffle pst albedo starmap detect run bench optics design)
if [ -f "$contract" ]; then
  /usr/bin/python3 "$contract" "$build/app/stray" "${sections[@]}"
else
  echo "note: $contract not found; contract checks skipped"
fi
