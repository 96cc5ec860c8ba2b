#!/usr/bin/env bash
# Idempotent setup of the orienter development environment (called by `make setup`).
#
#  1. .venv with Python 3.11 (the ROS 2 Kilted wheels are built for 3.11);
#  2. every Python dependency at the exact version in constraints.txt;
#  3. the two packaging defects of the ROS wheels: foreign include paths in their CMake exports
#     (tools/fix_ros_wheel_cmake.py) and catkin_pkg's maintainer e-mail check (package.xml files
#     carry a valid address);
#  4. msg_schemas/ (ament_cmake package orienter_interfaces) built and installed into .venv;
#  5. orienter_nodes installed (editable) into .venv, which compiles its one C extension (the
#     planner kernel, orienter_nodes/planning/_squeeze_kernel.c) with the system gcc.
# Each step is skipped when the inputs it depends on have not changed (stamp files hold hashes), so
# a second run takes a few seconds.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
venv="$root/.venv"
stamps="$venv/.orienter-stamps"
python_bin=${PYTHON:-python3.11}

say() { printf '[setup] %s\n' "$*"; }
hash_of() { cat "$@" | sha256sum | cut -c1-32; }
up_to_date() { [ -f "$stamps/$1" ] && [ "$(cat "$stamps/$1")" = "$2" ]; }
mark() { mkdir -p "$stamps"; printf '%s' "$2" > "$stamps/$1"; }

for tool in cmake make gcc g++; do
  command -v "$tool" >/dev/null || { echo "[setup] error: '$tool' is required (apt-get install cmake build-essential)" >&2; exit 1; }
done

# 1. virtualenv
if [ ! -x "$venv/bin/python" ]; then
  command -v "$python_bin" >/dev/null || { echo "[setup] error: $python_bin not found; the ROS 2 wheels need CPython 3.11" >&2; exit 1; }
  say "creating $venv with $($python_bin --version)"
  "$python_bin" -m venv "$venv"
fi
py="$venv/bin/python"

# One setup at a time (several shells or test runs may call make at once).
exec 9>"$venv/.setup.lock"
flock 9

# 2. pinned dependencies
deps_hash=$(hash_of "$root/requirements.txt" "$root/constraints.txt")
if ! up_to_date deps "$deps_hash"; then
  say 'installing pinned Python dependencies (first run: about a minute)'
  "$py" -m pip install --quiet --disable-pip-version-check \
    -r "$root/requirements.txt" -c "$root/constraints.txt" 2> >(grep -v '^WARNING: Location' >&2)
  mark deps "$deps_hash"
  rm -f "$stamps/interfaces"   # the ROS prefix changed underneath: rebuild the interfaces
fi

# 3. + 4. interfaces
iface_hash=$(cd "$root" && hash_of tools/setup.sh tools/fix_ros_wheel_cmake.py \
  $(find msg_schemas -type f | sort))
if ! up_to_date interfaces "$iface_hash"; then
  say 'building orienter_interfaces from msg_schemas/'
  "$py" "$root/tools/fix_ros_wheel_cmake.py" "$venv"
  build="$root/build/orienter_interfaces"
  rm -rf "$build" && mkdir -p "$build"
  export CMAKE_PREFIX_PATH="$venv" AMENT_PREFIX_PATH="$venv" PATH="$venv/bin:$PATH"
  if ! (cd "$build" && cmake "$root/msg_schemas" -DCMAKE_INSTALL_PREFIX="$venv" \
          -DPython3_EXECUTABLE="$py" -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=Release \
          > cmake.log 2>&1 \
        && make -j"$(nproc)" > make.log 2>&1 && make install > install.log 2>&1); then
    echo "[setup] error: building orienter_interfaces failed; last lines of the logs in $build:" >&2
    tail -n 30 "$build"/*.log >&2
    exit 1
  fi
  "$py" -c 'import orienter_interfaces.msg, orienter_interfaces.srv, orienter_interfaces.action'
  mark interfaces "$iface_hash"
fi

# 5. the ament_python package itself (editable: Python changes need no reinstall; the compiled
#    planner kernel is rebuilt whenever its C source changes)
pkg_hash=$(cd "$root" && hash_of setup.py package.xml orienter_nodes/planning/_squeeze_kernel.c)
if ! up_to_date package "$pkg_hash"; then
  say 'installing orienter_nodes (editable)'
  "$py" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation \
    -e "$root" 2> >(grep -v '^WARNING: Location' >&2)
  mark package "$pkg_hash"
fi
say "ready: $venv"
