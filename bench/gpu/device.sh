#!/usr/bin/env bash
# Runs the native speed bench on a GPU machine prepared by bench/gpu/prepare.sh (the export, the
# wheels and the EGL packages carried with the tree), in one command: first a replay check at the
# export's size against Chromium's images, then the timed run (run.py's defaults: 1920 x 1080 and
# 3840 x 2160, 40 frames a variant), then the thread sweep. Results in $OUT (this project's device runs bring that
# folder back), else bench/gpu/results: gpu.json, gpu.md, check.md, log.txt, threads.json and
# threads.md (THREADS: the sweep's densities, default 10,100,300,700,1000,1400,3000; empty: no sweep).
#   bash bench/gpu/device.sh [run.py options for the timed run, e.g. --frames 60]
# USE_WHEELS=1 installs the carried wheels even where python3 has a moderngl (to test them);
# SWEEP_ARGS replaces the thread sweep's run.py options (default --sizes 1920x1080).
set -uo pipefail
cd "$(dirname "$0")/../.."
gpu=bench/gpu
out=${OUT:-$gpu/results}
mkdir -p "$out"
exec > >(tee "$out/log.txt") 2>&1
export PYTHONUNBUFFERED=1

# prepare.sh's carry, packed: the export, the wheels and the EGL packages.
if [ -f "$gpu/carry.tar.gz" ]; then tar -C "$gpu" -xzf "$gpu/carry.tar.gz" || { echo "device.sh: $gpu/carry.tar.gz does not unpack"; exit 2; }; fi
[ -f "$gpu/export/manifest.json" ] || { echo "device.sh: $gpu/export/manifest.json is missing: run bash bench/gpu/prepare.sh where Chromium is, and carry $gpu/carry.tar.gz"; exit 2; }
if ! ldconfig -p | grep -q 'libEGL\.so\.1'; then
  ls "$gpu"/debs/*.deb >/dev/null 2>&1 || { echo "device.sh: this machine has no libEGL.so.1 and no $gpu/debs was carried"; exit 2; }
  echo "device.sh: no libEGL.so.1 here: unpacking the carried EGL loader"
  for f in "$gpu"/debs/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
nv=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
if [ -z "${__EGL_VENDOR_LIBRARY_FILENAMES:-}" ] && [ -f "$nv" ]; then export __EGL_VENDOR_LIBRARY_FILENAMES=$nv; fi
if [ "${USE_WHEELS:-}" = 1 ] || ! python3 -c 'import moderngl' 2>/dev/null; then
  ls "$gpu"/wheels/*.whl >/dev/null 2>&1 || { echo "device.sh: python3 has no moderngl and no $gpu/wheels was carried"; exit 2; }
  python3 -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --upgrade --target /tmp/weft-site "$gpu"/wheels/*.whl || exit 2
  export PYTHONPATH=/tmp/weft-site${PYTHONPATH:+:$PYTHONPATH}
fi
python3 -c 'import moderngl, numpy; print("device.sh: moderngl", moderngl.__version__, "from", moderngl.__file__, "; numpy", numpy.__version__)' || exit 2
command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader

size=$(python3 -c 'import json,sys; m=json.load(open(sys.argv[1])); print("%dx%d" % (m["width"], m["height"]))' "$gpu/export/manifest.json") || exit 2
echo "device.sh: replay check at the export's size, $size"
python3 "$gpu/run.py" "$gpu/export" --sizes "$size" --frames 3 --compare --out /tmp/weft-check || exit 1
cp /tmp/weft-check/gpu.md "$out/check.md"
echo "device.sh: timed run"
python3 "$gpu/run.py" "$gpu/export" --out "$out" "$@" || exit 1
# The thread-density sweep at 1920 x 1080: the same programs and textures, the fabric's
# threadsPerUnit set by run.py --threads (the one uniform that the density changes), into threads.md.
sweep=()
IFS=, read -ra densities <<< "${THREADS-10,100,300,700,1000,1400,3000}"
for t in "${densities[@]}"; do
  echo "device.sh: thread sweep, $t threads across the cloth"
  python3 "$gpu/run.py" "$gpu/export" --variants standard,analytic,baked --threads "$t" ${SWEEP_ARGS:---sizes 1920x1080} --out "/tmp/weft-threads/$t" || exit 1
  sweep+=("/tmp/weft-threads/$t")
done
if [ ${#sweep[@]} -gt 0 ]; then python3 "$gpu/sweep.py" --out "$out" "${sweep[@]}" || exit 1; fi
