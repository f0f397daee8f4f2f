#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Asserts that no Qt5 library is loaded into the running coilpilot console, and that the
# check itself sees Qt6 (so that it cannot pass by reading nothing). Debian's OpenCV highgui
# and VTK's Qt modules would pull Qt5 in and crash the process.
set -u
exe=$1
"$exe" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null' EXIT
# Wait until the console has built its window: Qt6Widgets mapped and the event loop up.
for _ in $(seq 100); do
    grep -q 'libQt6Widgets' /proc/$pid/maps 2>/dev/null && break
    sleep 0.1
done
sleep 1.5
if ! kill -0 $pid 2>/dev/null; then
    echo "FAIL: coilpilot exited before it could be inspected"; exit 1
fi
maps=$(cat /proc/$pid/maps)
if ! grep -q 'libQt6Core' <<<"$maps"; then
    echo "FAIL: libQt6Core is not in the process map: the check sees nothing"; exit 1
fi
if grep -E 'libQt5[A-Za-z]*\.so' <<<"$maps" | awk '{print $6}' | sort -u | grep .; then
    echo "FAIL: Qt5 libraries are loaded into coilpilot"; exit 1
fi
if ldd "$exe" | grep -E 'libQt5'; then
    echo "FAIL: coilpilot links Qt5"; exit 1
fi
echo "PASS: $(grep -cE 'libQt6[A-Za-z0-9]*\.so' <<<"$maps") Qt6 mappings, no Qt5"
