#!/usr/bin/env bash
# `cmake --install` of the build tree into a scratch prefix, then a project outside the tree
# built twice against it, with find_package(flexgrip) and with pkg-config; each build must print
# the K0 of thesis hinge 1 that the installed `flexgrip hinges` prints, the thesis's f̄ of
# `flexgrip dataset`, and K0 of hinge 3 of examples/thesis.toml read by the installed study reader. Run by CTest (Install.AnOutsideProjectBuildsAgainstThePackage).
set -euo pipefail
build=$1
here=$(cd "$(dirname "$0")" && pwd)
example="$here/../../examples/thesis.toml"
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
for f in lib/cmake/flexgrip/flexgripConfig.cmake lib/pkgconfig/flexgrip.pc include/flexgrip/fem/hinge_analysis.hpp include/flexgrip/study/study_file.hpp lib/libflexgrip_fem.a; do
  [ -f "$prefix/$f" ] || { echo "check-package: $f not installed" >&2; exit 1; }
done
expected=$(
  "$prefix/bin/flexgrip" --quiet --json hinges --hinge 1 --intervals 0 --axial-loads "" --support-angles "" | jq -r '.hinges[0].small_angle_stiffness'
  "$prefix/bin/flexgrip" --quiet --json dataset --dataset thesis | jq -r '.f_bar[]'
  "$prefix/bin/flexgrip" --quiet --study "$example" --json hinges --hinge 3 --intervals 0 --axial-loads "" --support-angles "" |
    jq -r '.hinges[0].small_angle_stiffness'
)
same() {  # equal to 1e-12 relative, line by line
  paste <(echo "$1") <(echo "$2") | awk '{ d = $1 - $2; s = ($1 < 0 ? -$1 : $1); if ((d < 0 ? -d : d) > 1e-12 * s || NF != 2) bad = 1 } END { exit bad }'
}
cmake -S "$here/outside" -B "$prefix/by-cmake" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$prefix/by-cmake" > /dev/null
got=$("$prefix/by-cmake/flexgrip-outside" "$example")
same "$got" "$expected" || { echo "check-package: find_package build printed $got, the CLI $expected" >&2; exit 1; }
mkdir -p "$prefix/by-pkg-config"
# shellcheck disable=SC2046
g++ -std=c++20 -O2 "$here/outside/main.cpp" -o "$prefix/by-pkg-config/flexgrip-outside" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs --static flexgrip)
got=$("$prefix/by-pkg-config/flexgrip-outside" "$example")
same "$got" "$expected" || { echo "check-package: pkg-config build printed $got, the CLI $expected" >&2; exit 1; }
# the installed headers are the public ones: each includable with the package's flags alone (no
# private dependency such as toml++ or SUNDIALS behind it), and the internal ones not installed
for internal in study/toml_section.hpp reduction/ida_solver.hpp; do
  [ ! -e "$prefix/include/flexgrip/$internal" ] || { echo "check-package: internal header $internal was installed" >&2; exit 1; }
done
(cd "$prefix/include" && find flexgrip -name '*.hpp' | sort | sed 's/.*/#include <&>/') > "$prefix/every_header.cpp"
headers=$(wc -l < "$prefix/every_header.cpp")
# shellcheck disable=SC2046
g++ -std=c++20 -fsyntax-only "$prefix/every_header.cpp" -I"$prefix/include" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags flexgrip) ||
  { echo "check-package: the $headers installed headers do not compile together with the package's flags" >&2; exit 1; }
echo "check-package: $headers public headers compile with the package's flags alone"
echo "check-package: find_package(flexgrip) and pkg-config builds agree with the CLI: K0 $(head -1 <<< "$got") N·m/rad, examples/thesis.toml's hinge 3 $(tail -1 <<< "$got") N·m/rad"
