#!/bin/bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds the Debian package from the build folder (CPack), unpacks it into a throwaway root
# and runs the console's headless commands from there.
#   package_test.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$work/out") > "$work/cpack.log" 2>&1 || { cat "$work/cpack.log" >&2; fail "cpack"; }
deb=$(ls "$work"/out/*.deb 2> /dev/null | head -1)
[ -n "$deb" ] || fail "cpack made no .deb"
dpkg-deb --info "$deb" > "$work/info" || fail "dpkg-deb cannot read $deb"
grep -q "Package: coilpilot" "$work/info" || fail "package name"
# dpkg-shlibdeps computed the libraries the binary links.
for lib in libqt6core6 libqt6widgets6 libqt63dcore6 libopencv-imgproc406 libvtk9.1 libqt6sql6-sqlite; do
    grep -q "Depends:.*$lib" "$work/info" || fail "Depends lacks $lib: $(grep Depends "$work/info")"
done
grep -q "Recommends:.*qt6-translations-l10n" "$work/info" || fail "Recommends lacks Qt's translations"
dpkg-deb -x "$deb" "$work/root" || fail "unpack"
for f in usr/bin/coilpilot usr/share/applications/coilpilot.desktop \
         usr/share/icons/hicolor/scalable/apps/coilpilot.svg \
         usr/share/metainfo/io.coilpilot.CoilPilot.metainfo.xml \
         usr/share/coilpilot/profiles/sim.json usr/share/coilpilot/landmarks/sample-annulus.csv \
         usr/share/doc/coilpilot/copyright usr/share/doc/coilpilot/README.md \
         usr/share/doc/coilpilot/guide/README.md usr/share/doc/coilpilot/guide/hazards.md \
         usr/share/man/man1/coilpilot.1 usr/share/bash-completion/completions/coilpilot; do
    [ -e "$work/root/$f" ] || fail "missing /$f"
done
grep -q "<release version=\"[0-9]" "$work/root/usr/share/metainfo/io.coilpilot.CoilPilot.metainfo.xml" \
    || fail "metainfo has no release version"
if command -v desktop-file-validate > /dev/null; then
    desktop-file-validate "$work/root/usr/share/applications/coilpilot.desktop" || fail "desktop entry"
fi

bin="$work/root/usr/bin/coilpilot"
version=$("$bin" --version) || fail "--version"
echo "$version" | grep -q "^coilpilot [0-9]" || fail "--version printed: $version"
for landmarks in sample-annulus.csv annulus-slicer5.mrk.json annulus-v52.fcsv; do
    out=$("$bin" fit "$work/root/usr/share/coilpilot/landmarks/$landmarks") || fail "fit $landmarks"
    echo "$out" | grep -q "^fit: 15 landmarks -> 500 points, curve length 75.629 mm, polygon 75.629 mm" || fail "fit $landmarks printed: $out"
done
# The translations are in the binary: German starts (and the next error is the profile's),
# a language it does not have is refused by name.
export QT_QPA_PLATFORM=offscreen
if "$bin" --language de --no-session --profile "$work/none.json" > /dev/null 2> "$work/de.err"; then
    fail "a missing profile was accepted"
fi
grep -q "none.json" "$work/de.err" || fail "--language de: $(cat "$work/de.err")"
if "$bin" --language fr --no-session > /dev/null 2> "$work/fr.err"; then fail "--language fr was accepted"; fi
grep -q -- "--language fr: not one of en, de, es" "$work/fr.err" || fail "--language fr: $(cat "$work/fr.err")"
echo "PASS: $(basename "$deb"), $(du -h "$deb" | cut -f1); $version; fit and the languages work from the unpacked root"
