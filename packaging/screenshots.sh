#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Re-makes the README's screenshots (resources/screenshots/) from the real console on the
# simulated bench, under Xvfb with Mesa's llvmpipe. After a build (packaging/setup.sh test):
#   packaging/screenshots.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/dev}
cmake --build "$build" --target make_screenshots
exec xvfb-run -a -s "-screen 0 1280x800x24" "$build/tests/ui/make_screenshots" resources/screenshots
