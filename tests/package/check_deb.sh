#!/usr/bin/env bash
# tests/package/check_deb.sh DEB — the Debian package carries everything and works alone:
# its file list has the CLI, the library, the headers, the CMake package and the robot files;
# its Depends was computed (names the runtime libraries the CLI links); and the CLI,
# extracted into a fresh temporary folder (nothing is installed on the machine), runs the
# paper's tables and reads a bundled URDF by name, from a working folder with no source tree;
# so does the packaged Python module.
set -euo pipefail
deb=${1:?usage: check_deb.sh ftforce_VERSION_ARCH.deb}
fail() { echo "check_deb: FAIL: $*" >&2; exit 1; }

contents=$(dpkg-deb --contents "$deb")
for path in ./usr/bin/ftforce ./usr/include/ftforce/ftforce.hpp ./usr/share/ftforce/robots/ur-noetic_ur5e.urdf \
            ./usr/share/ftforce/robots/README.md ./usr/share/ftforce/robots/LICENSES/Apache-2.0.txt; do
  grep -q " ${path}\$" <<<"$contents" || fail "$deb lacks $path"
done
grep -qE ' \./usr/lib/.*libftforce\.a$' <<<"$contents" || fail "$deb lacks the library"
grep -qE ' \./usr/lib/.*cmake/ftforce/ftforceConfig\.cmake$' <<<"$contents" || fail "$deb lacks the CMake package"
# The Python package, when the build has it: the extension and every pure-Python module.
if grep -qE ' \./usr/lib/python3/dist-packages/ftforce/_core\..*so$' <<<"$contents"; then
  for file in __init__.py plot.py distributed.py __init__.pyi distributed.pyi py.typed; do
    grep -q " ./usr/lib/python3/dist-packages/ftforce/$file\$" <<<"$contents" || fail "$deb lacks the Python file ftforce/$file"
  done
fi

depends=$(dpkg-deb --field "$deb" Depends)
for lib in libc6 libyaml-cpp liburdfdom-model; do
  grep -q "$lib" <<<"$depends" || fail "Depends ($depends) does not name $lib"
done

root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
dpkg-deb -x "$deb" "$root/pkg"
mkdir "$root/work"
cd "$root/work"
cli="$root/pkg/usr/bin/ftforce"
"$cli" paper | grep -q "44 of 52 printed values reproduced" || fail "the packaged 'ftforce paper' does not reproduce the tables"
"$cli" kinematics --urdf ur-noetic_ur5e.urdf --q 0,-1.2,1.5,0,1.5,0 --format json | grep -q '"robot": "ur5e_robot"' \
  || fail "the packaged CLI does not read the bundled ur-noetic_ur5e.urdf"
# Built with MuJoCo (FTFORCE_WITH_MUJOCO, the default), the CLI links libmujoco: Depends names
# it, and the packaged `simulate` runs (in this empty folder: MuJoCo writes no log file here).
if objdump -p "$cli" | grep -q 'NEEDED.*libmujoco'; then
  grep -q libmujoco <<<"$depends" || fail "Depends ($depends) does not name libmujoco"
  printf '%s\n' 'robot: puma560' 'angle_unit: deg' 'q: [25, 60, 10, 0, 10, 0]' \
    'task: {joints: [1, 2, 3]}' 'manipulator: {force: [45, 70, 5]}' 'human: {force: [5, 10, 5], limit: [20, 20, 20]}' \
    'faults: [[2]]' 'simulation: {duration: 0.2, fault: {joints: [2], at: 0.1}}' > case.yaml
  "$cli" simulate case.yaml --summary --format json | grep -q '"jump_at_fault"' || fail "the packaged 'ftforce simulate' does not run"
  rm case.yaml
  [ -z "$(ls -A .)" ] || fail "the packaged 'ftforce simulate' left files in its working folder: $(ls -A .)"
fi
folder=$("$cli" robots --format json | grep '"urdf_folder"')
grep -q "\"$root/pkg/usr/share/ftforce/robots\"" <<<"$folder" || fail "the packaged CLI reads robots from elsewhere: $folder"
# The Python module in the package finds the same robot files from its own folder.
if grep -qE ' \./usr/lib/python3/dist-packages/ftforce/_core\..*so$' <<<"$contents"; then
  PYTHONPATH="$root/pkg/usr/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c \
    'import ftforce, ftforce.distributed; assert ftforce.load_urdf("ur-noetic_ur5e.urdf").dof == 6' \
    || fail "the packaged Python module cannot load a bundled URDF"
  grep -q python3-numpy <<<"$depends" || fail "Depends ($depends) lacks python3-numpy for the Python module"
fi
echo "check_deb: $(basename "$deb"): contents, Depends ($depends) and the extracted CLI are right"
