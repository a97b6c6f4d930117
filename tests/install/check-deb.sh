#!/usr/bin/env bash
# The Debian package of the build tree (cpack -G DEB): its Depends come from dpkg-shlibdeps,
# apt resolves them on this machine (a simulated install), and the binary it carries runs and
# names its commit. Run by CTest (Install.TheDebianPackageInstallsAndRuns).
set -euo pipefail
build=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$build" && cpack -G DEB -B "$tmp" > "$tmp/cpack.log") || { cat "$tmp/cpack.log" >&2; exit 1; }
deb=$(ls "$tmp"/flexgrip_*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libsundials-kinsol libcholmod libosmesa6 libplplot libgsl libopenmpi; do
  grep -q "$lib" <<< "$depends" || { echo "check-deb: Depends lacks $lib: $depends" >&2; exit 1; }
done
contents=$(dpkg-deb -c "$deb")
grep -q '\./usr/bin/flexgrip$' <<< "$contents"
grep -q '\./usr/share/man/man1/flexgrip.1' <<< "$contents"
grep -q '\./usr/lib/cmake/flexgrip/flexgripConfig.cmake' <<< "$contents"
grep -q '\./usr/share/doc/flexgrip/tutorial.md$' <<< "$contents" || { echo "check-deb: the package has no /usr/share/doc/flexgrip/tutorial.md" >&2; exit 1; }
grep -q 'plplot-driver-cairo' <<< "$depends" || { echo "check-deb: Depends lacks the PLplot cairo driver the plots load: $depends" >&2; exit 1; }
plan=$(apt-get install -s "$deb" 2> /dev/null || true)
grep -q '^Inst flexgrip ' <<< "$plan" || { echo "check-deb: apt cannot install $deb here" >&2; apt-get install -s "$deb" >&2 || true; exit 1; }
dpkg-deb -x "$deb" "$tmp/root"
version=$("$tmp/root/usr/bin/flexgrip" --version)
grep -q '^flexgrip 0.1.0 (commit ' <<< "$version"
python=""
if [ -d "$build/python/flexgrip" ]; then  # built with the Python module: the package carries it, importable
  grep -q '\./usr/lib/python3/dist-packages/flexgrip/__init__.py' <<< "$contents"
  grep -q 'python3-numpy' <<< "$depends" || { echo "check-deb: Depends lacks python3-numpy: $depends" >&2; exit 1; }
  got=$(PYTHONPATH="$tmp/root/usr/lib/python3/dist-packages" /usr/bin/python3 -c '
import flexgrip; print(flexgrip.__version__, len(flexgrip.default_study().hinges), flexgrip.__file__)')
  [[ "$got" == "0.1.0 7 $tmp/root/usr/lib/python3/dist-packages/flexgrip/__init__.py" ]] ||
    { echo "check-deb: the packaged module says \"$got\", expected version 0.1.0, 7 hinges, from the package" >&2; exit 1; }
  python=", its Python module imports"
fi
echo "check-deb: $(basename "$deb") ($(du -h "$deb" | cut -f1)), Depends resolved by apt, its flexgrip runs$python"
