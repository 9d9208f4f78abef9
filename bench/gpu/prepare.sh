#!/usr/bin/env bash
# Prepares bench/gpu/ for a GPU machine that has no browser and no package registry (this
# project's device machines): the export of the compiled programs (needs Chromium, so it is made
# here), the moderngl wheels for the GPU machine's Python, and the EGL loader's Debian packages in
# case it has none. Everything goes under bench/gpu/ in git-ignored folders, packed into one
# bench/gpu/carry.tar.gz (about 4 MiB; a device run carries 64 MiB with the tree), which the run carries:
#   carry: ["bench/gpu/carry.tar.gz"]
# and on the GPU machine: bash bench/gpu/device.sh   (results in $OUT, or bench/gpu/results)
#
#   bash bench/gpu/prepare.sh [weft bench speed options, e.g. --variants standard,analytic]
# Environment: PYTHON_VERSION (the GPU machine's, default 3.12), MODERNGL (default 5.13.0),
# GLCONTEXT (default 3.3.0), NO_DEBS=1 to skip the EGL packages.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
py=${PYTHON_VERSION:-3.12}
gpu=bench/gpu

echo "prepare.sh: export of the programs (weft bench speed --export-gpu $gpu/export $*)" >&2
rm -rf "$gpu/export"
npx tsx src/cli/main.ts bench speed --export-gpu "$gpu/export" "$@"

echo "prepare.sh: moderngl ${MODERNGL:-5.13.0} and glcontext ${GLCONTEXT:-3.3.0} wheels for CPython $py (numpy is on the GPU machine)" >&2
rm -rf "$gpu/wheels"
mkdir -p "$gpu/wheels"
platforms=()
for n in 2_28 2_27 2_24 2_17 2014 1; do
  case $n in 2014) platforms+=(--platform manylinux2014_x86_64) ;; 1) platforms+=(--platform manylinux1_x86_64) ;; *) platforms+=(--platform "manylinux_${n}_x86_64") ;; esac
done
python3 -m pip download -q --no-deps --only-binary=:all: --python-version "$py" --implementation cp "${platforms[@]}" \
  -d "$gpu/wheels" "moderngl==${MODERNGL:-5.13.0}" "glcontext==${GLCONTEXT:-3.3.0}"

rm -rf "$gpu/debs"
if [ "${NO_DEBS:-}" != 1 ]; then
  echo "prepare.sh: the EGL loader's packages (unpacked on the GPU machine only if it has no libEGL.so.1)" >&2
  mkdir -p "$gpu/debs" /tmp/weft-apt-amd64/partial
  apt=(-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/weft-apt-amd64)
  apt-get "${apt[@]}" -qq update
  (cd "$gpu/debs" && apt-get "${apt[@]}" -qq download libegl1 libglvnd0 libopengl0 libgl1 libglx0 libgles2)
fi
tar -C "$gpu" -czf "$gpu/carry.tar.gz" export wheels $([ -d "$gpu/debs" ] && echo debs)
du -sh "$gpu/export" "$gpu/wheels" "$gpu/carry.tar.gz" >&2
echo "prepare.sh: ready; carry [\"bench/gpu/carry.tar.gz\"] and run: bash bench/gpu/device.sh" >&2
