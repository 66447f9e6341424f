#!/usr/bin/env bash
# tests/package/check_deb.sh DEB... (room: pkg) — the Debian packages of `make package`, one
# per install component (cmake/ftforcePackage.cmake), carry everything, each its own part:
#   - the set of packages is complete, and no file is in two of them;
#   - each package's file list has what it must and nothing of another's;
#   - each Depends: computed by dpkg-shlibdeps (the runtime libraries each binary links, and
#     nothing it does not: the runtime library needs no MuJoCo or Python), plus the packages
#     among themselves at the same version and the -dev packages find_package(ftforce) reads;
#     the runtime library has a shlibs file and runs ldconfig;
#   - extracted together into a fresh temporary folder (nothing is installed on the machine),
#     the CLI runs the paper's tables, reads a bundled URDF by name and simulates from a
#     working folder with no source tree; the Python module loads a bundled URDF; and a
#     project (examples/consumer's quickstart) builds against the extracted -dev package with
#     find_package(ftforce), links libftforce.so from it and runs.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: check_deb.sh PACKAGE.deb..." >&2; exit 2; }
fail() { echo "check_deb: FAIL: $*" >&2; exit 1; }
source_dir=$(cd "$(dirname "$0")/../.." && pwd)

debs=()
for deb in "$@"; do debs+=("$(realpath "$deb")"); done  # absolute: the checks below change folder
set -- "${debs[@]}"
declare -A deb_of
for deb in "$@"; do
  name=$(dpkg-deb --field "$deb" Package)
  [ -z "${deb_of[$name]:-}" ] || fail "two files of package $name: ${deb_of[$name]} $deb"
  deb_of[$name]=$deb
done
version=$(dpkg-deb --field "${deb_of[ftforce]:?no package ftforce (the CLI) among $*}" Version)
runtime=$(printf '%s\n' "${!deb_of[@]}" | grep -E '^libftforce[0-9]' || true)
[ -n "$runtime" ] || fail "no runtime library package (libftforce<soversion>) among: ${!deb_of[*]}"
for name in ftforce-data libftforce-dev libftforce-sim-dev; do
  [ -n "${deb_of[$name]:-}" ] || fail "package $name is missing among: ${!deb_of[*]}"
done
python=${deb_of[python3-ftforce]:-}

contents() { dpkg-deb --contents "${deb_of[$1]}" | awk '{print $6}' | sed 's/^\.//'; }  # the path (field 6; a link's target follows)
fields() { dpkg-deb --field "${deb_of[$1]}" "$2"; }
has() {  # has PACKAGE REGEX WHAT
  grep -qE "$2" <<<"$(contents "$1")" || fail "$1 lacks $3 ($2)"
}
lacks() {  # lacks PACKAGE REGEX WHAT
  if grep -qE "$2" <<<"$(contents "$1")"; then fail "$1 carries $3: $(grep -E "$2" <<<"$(contents "$1")" | head -3)"; fi
}
depends_on() {  # depends_on PACKAGE REGEX
  grep -qE "$2" <<<"$(fields "$1" Depends)" || fail "$1's Depends ($(fields "$1" Depends)) lacks $2"
}
not_depends_on() {
  if grep -qE "$2" <<<"$(fields "$1" Depends)"; then fail "$1's Depends ($(fields "$1" Depends)) names $2"; fi
}

# No file in two packages (dpkg would refuse the second).
dupes=$(for name in "${!deb_of[@]}"; do contents "$name" | grep -v '/$' || true; done | sort | uniq -d)
[ -z "$dupes" ] || fail "files in two packages: $dupes"

# Contents.
soname=${runtime#libftforce}
has "$runtime" "^/usr/lib/(.*/)?libftforce\.so\.${soname}\$" "the library's SONAME link"
has "$runtime" "^/usr/lib/(.*/)?libftforce\.so\.${soname}\.[0-9]+\$" "the shared library"
lacks "$runtime" '^/usr/(include|bin)/|\.a$|libftforce\.so$' "development or CLI files"
has ftforce-data '^/usr/share/ftforce/robots/ur-noetic_ur5e\.urdf$' "a bundled URDF"
has ftforce-data '^/usr/share/ftforce/robots/README\.md$' "the robots' README"
has ftforce-data '^/usr/share/ftforce/robots/LICENSES/Apache-2\.0\.txt$' "the robots' licences"
[ "$(fields ftforce-data Architecture)" = all ] || fail "ftforce-data is not Architecture: all"
for header in ftforce.hpp solver.hpp version.hpp scenario.hpp; do
  has libftforce-dev "^/usr/include/ftforce/${header}\$" "ftforce/$header"
done
lacks libftforce-dev '/simulation\.hpp$|libftforce_sim' "the simulation's files"
has libftforce-dev '^/usr/lib/(.*/)?libftforce\.a$' "the static library"
has libftforce-dev '^/usr/lib/(.*/)?libftforce\.so$' "the link libftforce.so"
has libftforce-dev '^/usr/lib/(.*/)?cmake/ftforce/ftforceConfig\.cmake$' "the CMake package"
has libftforce-dev '^/usr/lib/(.*/)?cmake/ftforce/ftforceTargets\.cmake$' "the CMake targets"
has libftforce-dev '^/usr/lib/(.*/)?pkgconfig/ftforce\.pc$' "the pkg-config file"
has libftforce-sim-dev '^/usr/include/ftforce/simulation\.hpp$' "ftforce/simulation.hpp"
has libftforce-sim-dev '^/usr/lib/(.*/)?libftforce_sim\.a$' "the simulation library"
has libftforce-sim-dev '^/usr/lib/(.*/)?cmake/ftforce/ftforceSimTargets\.cmake$' "its CMake targets"
has ftforce '^/usr/bin/ftforce$' "the CLI"
lacks ftforce '^/usr/(include|share/ftforce)/|\.a$|\.so' "files of the other packages"
if [ -n "$python" ]; then
  has python3-ftforce '^/usr/lib/python3/dist-packages/ftforce/_core\..*so$' "the extension"
  for file in __init__.py plot.py distributed.py __init__.pyi distributed.pyi py.typed; do
    has python3-ftforce "^/usr/lib/python3/dist-packages/ftforce/${file//./\\.}\$" "ftforce/$file"
  done
fi

# Depends.
same="\(= ${version//./\\.}\)"
for lib in libc6 libstdc\\+\\+6 libyaml-cpp liburdfdom-model; do
  depends_on "$runtime" "$lib"
  depends_on ftforce "$lib"
done
depends_on "$runtime" "ftforce-data $same"
not_depends_on "$runtime" 'mujoco|python'
depends_on libftforce-dev "$runtime $same"
for dev in libeigen3-dev liburdfdom-dev libyaml-cpp-dev; do depends_on libftforce-dev "$dev"; done
depends_on libftforce-sim-dev "libftforce-dev $same"
depends_on ftforce "ftforce-data $same"
control=$(mktemp -d)
trap 'rm -rf "$control"' EXIT
dpkg-deb --control "${deb_of[$runtime]}" "$control/runtime"
grep -qE "^libftforce ${soname//./\\.} $runtime " "$control/runtime/shlibs" 2>/dev/null \
  || fail "$runtime has no shlibs line for libftforce ${soname}"
grep -q ldconfig "$control/runtime/postinst" 2>/dev/null || grep -q ldconfig "$control/runtime/triggers" 2>/dev/null \
  || fail "$runtime does not run ldconfig"
if [ -n "$python" ]; then
  depends_on python3-ftforce 'python3 \(>= 3\.[0-9]+\), python3 \(<< 3\.[0-9]+\)'
  depends_on python3-ftforce 'python3-numpy'
  depends_on python3-ftforce "ftforce-data $same"
fi

# Extracted together, they work.
root="$control/root"
for deb in "$@"; do dpkg-deb -x "$deb" "$root"; done
mkdir "$control/work"
cd "$control/work"
cli="$root/usr/bin/ftforce"
"$cli" --version | grep -qx "ftforce $version" || fail "the packaged 'ftforce --version' does not say $version"
"$cli" paper | grep -q "44 of 52 printed values reproduced" || fail "the packaged 'ftforce paper' does not reproduce the tables"
"$cli" kinematics --urdf ur-noetic_ur5e.urdf --q 0,-1.2,1.5,0,1.5,0 --format json | grep -q '"robot": "ur5e_robot"' \
  || fail "the packaged CLI does not read the bundled ur-noetic_ur5e.urdf"
folder=$("$cli" robots --format json | grep '"urdf_folder"')
grep -q "\"$root/usr/share/ftforce/robots\"" <<<"$folder" || fail "the packaged CLI reads robots from elsewhere: $folder"
# Built with MuJoCo (FTFORCE_WITH_MUJOCO, the default), the CLI links libmujoco: its Depends
# names it, so do the simulation's -dev package's, and the packaged `simulate` runs (in this
# empty folder: MuJoCo writes no log file here).
if objdump -p "$cli" | grep -q 'NEEDED.*libmujoco'; then
  depends_on ftforce libmujoco
  depends_on libftforce-sim-dev libmujoco-dev
  printf '%s\n' 'robot: puma560' 'angle_unit: deg' 'q: [25, 60, 10, 0, 10, 0]' \
    'task: {joints: [1, 2, 3]}' 'manipulator: {force: [45, 70, 5]}' 'human: {force: [5, 10, 5], limit: [20, 20, 20]}' \
    'faults: [[2]]' 'simulation: {duration: 0.2, fault: {joints: [2], at: 0.1}}' > case.yaml
  "$cli" simulate case.yaml --summary --format json | grep -q '"jump_at_fault"' || fail "the packaged 'ftforce simulate' does not run"
  rm case.yaml
  [ -z "$(ls -A .)" ] || fail "the packaged 'ftforce simulate' left files in its working folder: $(ls -A .)"
fi
if [ -n "$python" ]; then
  PYTHONPATH="$root/usr/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c \
    'import ftforce, ftforce.distributed; assert ftforce.load_urdf("ur-noetic_ur5e.urdf").dof == 6' \
    || fail "the packaged Python module cannot load a bundled URDF"
fi
# The -dev package, as a project uses it (its dependencies from this machine).
cmake -S "$source_dir/examples/consumer" -B "$control/consumer" -DCMAKE_PREFIX_PATH="$root/usr" \
  -DCMAKE_BUILD_TYPE=Release > "$control/consumer.log" 2>&1 || { cat "$control/consumer.log" >&2; fail "find_package(ftforce) in the extracted -dev package"; }
cmake --build "$control/consumer" --target quickstart > "$control/consumer.log" 2>&1 \
  || { cat "$control/consumer.log" >&2; fail "the quickstart does not build against the extracted -dev package"; }
objdump -p "$control/consumer/quickstart" | grep -q "NEEDED.*libftforce\.so\.${soname}" \
  || fail "the quickstart built against the package does not link libftforce.so.${soname}"
"$control/consumer/quickstart" | grep -qE 'optimal +ok' || fail "the quickstart built against the package does not run"

summary=""
for name in $(printf '%s\n' "${!deb_of[@]}" | sort); do summary+="  $name: $(fields "$name" Depends)"$'\n'; done
echo "check_deb: ${#deb_of[@]} packages, contents, Depends, the extracted CLI, Python and a find_package(ftforce) build are right:"
printf '%s' "$summary"
