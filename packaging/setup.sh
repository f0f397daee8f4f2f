#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Set-up in one command on Debian 12 (as root, or as a user with sudo):
#   packaging/setup.sh console   install what is missing, build, open the console
#   packaging/setup.sh test      install what is missing, build, run the whole test suite
# Only Debian's packages are used; nothing is downloaded from anywhere else. Each step is
# skipped when it is already done, so a second run goes straight to the build (incremental).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

mode=${1:-}
case "$mode" in
    console | test) shift ;;
    *)
        echo "usage: packaging/setup.sh console|test [coilpilot options]" >&2
        exit 2
        ;;
esac

packages=(
    build-essential cmake ninja-build ccache pkg-config
    qt6-base-dev qt6-3d-dev qt6-charts-dev qt6-serialport-dev qt6-connectivity-dev
    qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools qt6-qpa-plugins libqt6opengl6-dev
    libqt6sql6-sqlite libsqlite3-dev qt6-svg-dev qt6-translations-l10n libeigen3-dev libopencv-dev libvtk9-dev
    libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
    libopenigtlink-dev openigtlink-examples
    xvfb xauth libgl1-mesa-dri fonts-dejavu-core desktop-file-utils file locales groff-base poppler-utils
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]} > 0)); then
    sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
        "${missing[@]}"
fi

preset=dev
# One compiler cache for every checkout of the tree: paths inside it are hashed relative to
# it, so a fresh clone elsewhere (CI's) builds from what an earlier build compiled.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
[ -f "build/$preset/build.ninja" ] || cmake --preset "$preset"
cmake --build --preset "$preset" -j "$(nproc)"

if [ "$mode" = console ]; then
    if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
        echo "setup: built. No display here (DISPLAY is not set): open the console from a desktop" >&2
        echo "session, or try it headless with: xvfb-run -a packaging/setup.sh console" >&2
        exit 1
    fi
    exec "build/$preset/app/coilpilot" "$@"
fi

# Widget tests run offscreen; render tests need an X server with GL: Xvfb and Mesa's llvmpipe.
exec xvfb-run -a -s "-screen 0 1280x1024x24" ctest --preset "$preset" -j "$(nproc)"
