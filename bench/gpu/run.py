#!/usr/bin/env python3
"""Native replay of `weft bench speed`'s frames, timed with GPU timer queries.

Reads an export written by `weft bench speed --export-gpu DIR` (manifest.json, the GLSL ES 3.00
of every program as three.js compiled it, the uniform values each draw had, textures, geometry),
creates a headless OpenGL context through EGL (moderngl), and draws every variant's frame
round-robin at each size into an offscreen framebuffer: the shadow pass once, then per frame the
main pass (ssaa N: N x N jittered main passes into a half-float target, each added into an
accumulation target by a full-screen pass). Nothing of the shading is retyped here: the shaders
and their uniforms are the browser's.

    python3 bench/gpu/run.py bench/gpu/export --out bench/gpu/results
    python3 bench/gpu/run.py bench/gpu/export --sizes 480x270 --frames 3 --png --compare

Writes gpu.json (every frame's GPU and wall time, the GL renderer strings) and gpu.md. A software
renderer (llvmpipe, softpipe, SwiftShader) is reported, never passed off as a GPU.
"""
from __future__ import annotations

import argparse
import ctypes
import ctypes.util
import json
import os
import platform
import re
import struct
import sys
import time
import zlib
from pathlib import Path

import moderngl
import numpy as np

SOFTWARE = re.compile(r"llvmpipe|softpipe|swiftshader|lavapipe|software", re.I)
DEPTH_FUNCS = {"never": "0", "less": "<", "equal": "==", "lequal": "<=", "greater": ">", "notequal": "!=", "gequal": ">=", "always": "1"}
FILTERS = {"nearest": moderngl.NEAREST, "linear": moderngl.LINEAR, "linear_mipmap_linear": moderngl.LINEAR_MIPMAP_LINEAR}
# moderngl dtypes: normalised bytes are 'f1'; integer textures keep 'u2' / 'u4'.
TEXTURE_DTYPES = {("u1", False): "f1", ("u2", True): "u2", ("u4", True): "u4", ("f2", False): "f2", ("f4", False): "f4", ("u2", False): "nu2"}
GL_TEXTURE_CUBE_MAP = 0x8513
GL_TEXTURE_CUBE_MAP_POSITIVE_X = 0x8515
GL_TEXTURE_MAX_LEVEL = 0x813D
GL_RGBA16F = 0x881A
GL_RGBA = 0x1908
GL_HALF_FLOAT = 0x140B

ACCUMULATE_VS = """#version 330
in vec2 position;
out vec2 vUv;
void main() { vUv = position * 0.5 + 0.5; gl_Position = vec4(position, 0.0, 1.0); }
"""
ACCUMULATE_FS = """#version 330
uniform sampler2D tSample;
uniform float uWeight;
in vec2 vUv;
out vec4 color;
void main() { color = uWeight * texture(tSample, vUv); }
"""


def uniform_dtype(glsl_type: str) -> str:
    """numpy dtype of a uniform's components as moderngl writes them (bools and samplers are ints)."""
    if glsl_type.startswith(("uint", "uvec")):
        return "<u4"
    if glsl_type.startswith(("int", "ivec", "bool", "bvec")) or "sampler" in glsl_type:
        return "<i4"
    return "<f4"


class GlFunctions:
    """The few GL entry points moderngl does not expose (mip levels of a cube map)."""

    def __init__(self) -> None:
        self.lib = None
        for name in ("OpenGL", "GL"):
            path = ctypes.util.find_library(name)
            if path:
                self.lib = ctypes.CDLL(path)
                break
        if self.lib is None:
            raise RuntimeError("no libOpenGL / libGL found for glTexImage2D")
        self.lib.glTexImage2D.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p]
        self.lib.glBindTexture.argtypes = [ctypes.c_uint, ctypes.c_uint]
        self.lib.glTexParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]

    def cube_levels(self, glo: int, size: int, levels: list[list[bytes]]) -> None:
        """Upload every level (six faces each) of an RGBA16F cube map."""
        self.lib.glBindTexture(GL_TEXTURE_CUBE_MAP, glo)
        for level, faces in enumerate(levels):
            s = max(1, size >> level)
            for face, data in enumerate(faces):
                buf = ctypes.create_string_buffer(data, len(data))
                self.lib.glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, level, GL_RGBA16F, s, s, 0, GL_RGBA, GL_HALF_FLOAT, buf)
        self.lib.glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, len(levels) - 1)
        self.lib.glBindTexture(GL_TEXTURE_CUBE_MAP, 0)


class Replay:
    """The export's programs, textures and geometry on a moderngl context, and its draws."""

    def __init__(self, ctx: moderngl.Context, root: Path, manifest: dict) -> None:
        self.ctx = ctx
        self.root = root
        self.m = manifest
        self.gl = GlFunctions()
        self.programs = {p["id"]: self._program(p) for p in manifest["programs"]}
        self.textures = {t["id"]: self._texture(t) for t in manifest["textures"]}
        self.buffers = {g["id"]: self._geometry(g) for g in manifest["geometries"]}
        self.vaos: dict[tuple[str, str], moderngl.VertexArray] = {}
        self.missing: set[str] = set()
        shadow = manifest.get("shadow")
        self.shadow_fbo = ctx.framebuffer(depth_attachment=self.textures[shadow["texture"]]) if shadow else None
        self.variants = {v["name"]: v for v in manifest["variants"]}
        self.accumulate = ctx.program(vertex_shader=ACCUMULATE_VS, fragment_shader=ACCUMULATE_FS)
        quad = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
        self.quad = ctx.vertex_array(self.accumulate, [(quad, "2f", "position")])

    def read(self, rel: str) -> bytes:
        return (self.root / rel).read_bytes()

    def _program(self, p: dict) -> moderngl.Program:
        try:
            return self.ctx.program(vertex_shader=self.read(p["vertex"]).decode(), fragment_shader=self.read(p["fragment"]).decode())
        except moderngl.Error as e:
            raise RuntimeError(f"program {p['id']} ({p['name']}) does not compile natively: {e}") from e

    def _texture(self, t: dict):
        ctx = self.ctx
        w, h = t["width"], t["height"]
        if t["role"] == "shadow":
            tex = ctx.depth_texture((w, h))
            tex.compare_func = "<="
        elif t["target"] == "cube":
            data = self.read(t["file"])
            tex = ctx.texture_cube((w, h), 4, None, dtype="f2")
            per_texel = 4 * 2
            levels, offset = [], 0
            for level in range(t["levels"]):
                s = max(1, w >> level)
                faces = []
                for _ in range(6):
                    n = s * s * per_texel
                    faces.append(data[offset:offset + n])
                    offset += n
                levels.append(faces)
            self.gl.cube_levels(tex.glo, w, levels)
        elif t["target"] == "2d_array":
            dtype = TEXTURE_DTYPES[(t["dtype"], t["integer"])]
            tex = ctx.texture_array((w, h, t["layers"]), t["components"], self.read(t["file"]), dtype=dtype, alignment=1)
            tex.repeat_x = t["wrap"][0] != "clamp"
            tex.repeat_y = t["wrap"][1] != "clamp"
            if t.get("generateMipmaps"):
                tex.build_mipmaps()
        else:
            dtype = TEXTURE_DTYPES[(t["dtype"], t["integer"])]
            tex = ctx.texture((w, h), t["components"], self.read(t["file"]), dtype=dtype, alignment=1)
            tex.repeat_x = t["wrap"][0] != "clamp"
            tex.repeat_y = t["wrap"][1] != "clamp"
        tex.filter = (FILTERS[t["minFilter"]], FILTERS[t["magFilter"]])
        return tex

    def _geometry(self, g: dict) -> dict:
        out = {"attributes": {}, "index": None}
        for name, a in g["attributes"].items():
            out["attributes"][name] = (self.ctx.buffer(self.read(a["file"])), a["components"])
        if g.get("index"):
            out["index"] = (self.ctx.buffer(self.read(g["index"]["file"])), 2 if g["index"]["dtype"] == "u2" else 4)
        return out

    def _vao(self, program_id: str, geometry_id: str) -> moderngl.VertexArray:
        key = (program_id, geometry_id)
        if key not in self.vaos:
            prog = self.programs[program_id]
            geo = self.buffers[geometry_id]
            content = []
            for a in next(p for p in self.m["programs"] if p["id"] == program_id)["attributes"]:
                if a["name"] in geo["attributes"] and a["name"] in prog:
                    buf, comps = geo["attributes"][a["name"]]
                    content.append((buf, f"{comps}f", a["name"]))
            index = geo["index"]
            self.vaos[key] = self.ctx.vertex_array(prog, content, index[0] if index else None, index[1] if index else 4)
        return self.vaos[key]

    def _uniforms(self, prog: moderngl.Program, draw: dict, jitter: tuple[float, float, int, int] | None) -> None:
        for u in draw["uniforms"]:
            key = u["name"][:-3] if u["name"].endswith("[0]") else u["name"]
            if key not in prog:
                continue  # optimised out by this driver's compiler
            value = np.asarray(u["value"], dtype=uniform_dtype(u["type"]))
            if jitter and key == "projectionMatrix":
                # A sub-pixel shift of the image (three's setViewOffset): translate clip x, y by w.
                ox, oy, w, h = jitter
                value = value.copy()
                value[8] += 2.0 * ox / w
                value[9] += 2.0 * oy / h
            member = prog[key]
            if isinstance(member, moderngl.Uniform):
                member.write(value.tobytes())

    def _state(self, s: dict, fbo: moderngl.Framebuffer, full_viewport: bool) -> None:
        ctx = self.ctx
        flags = moderngl.NOTHING
        if s["depthTest"]:
            flags |= moderngl.DEPTH_TEST
        if s["cull"] != "none":
            flags |= moderngl.CULL_FACE
        if s["blend"]:
            flags |= moderngl.BLEND
        ctx.enable_only(flags)
        ctx.depth_func = DEPTH_FUNCS[s["depthFunc"]]
        if s["cull"] != "none":
            ctx.cull_face = s["cull"]
        ctx.front_face = s["frontFace"]
        fbo.depth_mask = s["depthMask"]
        if not full_viewport:
            fbo.viewport = tuple(s["viewport"])

    def draw(self, d: dict, fbo: moderngl.Framebuffer, full_viewport: bool, jitter=None) -> None:
        prog = self.programs[d["program"]]
        self._uniforms(prog, d, jitter)
        for t in d["textures"]:
            if t["texture"] is not None:
                self.textures[t["texture"]].use(location=t["unit"])
        self._state(d["state"], fbo, full_viewport)
        self._vao(d["program"], d["geometry"]).render(moderngl.TRIANGLES, vertices=d["count"], first=d["first"])

    def shadow_pass(self) -> None:
        if not self.shadow_fbo:
            return
        self.shadow_fbo.use()
        self.shadow_fbo.depth_mask = True
        self.shadow_fbo.clear(depth=1.0)
        for d in self.m["shadow"]["draws"]:
            self.draw(d, self.shadow_fbo, full_viewport=False)

    def main_pass(self, name: str, fbo: moderngl.Framebuffer, jitter=None) -> None:
        fbo.use()
        fbo.depth_mask = True
        fbo.clear(*self.m["clear_color"], depth=1.0)
        for d in self.variants[name]["draws"]:
            self.draw(d, fbo, full_viewport=True, jitter=jitter)


class Targets:
    """Offscreen framebuffers at one size: the image, and the ssaa sample and accumulation targets."""

    def __init__(self, ctx: moderngl.Context, w: int, h: int) -> None:
        self.w, self.h = w, h
        self.color = ctx.texture((w, h), 4)
        self.fbo = ctx.framebuffer([self.color], ctx.depth_renderbuffer((w, h)))
        self.sample_tex = ctx.texture((w, h), 4, dtype="f2")
        self.sample = ctx.framebuffer([self.sample_tex], ctx.depth_renderbuffer((w, h)))
        self.sum_tex = ctx.texture((w, h), 4, dtype="f2")
        self.sum = ctx.framebuffer([self.sum_tex])

    def release(self) -> None:
        for o in (self.fbo, self.sample, self.sum, self.color, self.sample_tex, self.sum_tex):
            o.release()


def frame(replay: Replay, t: Targets, variant: dict) -> None:
    """One frame of a variant: its main pass, or N x N jittered main passes averaged."""
    if "draws" in variant:
        replay.main_pass(variant["name"], t.fbo)
        return
    n = variant["ssaa"]
    t.sum.use()
    t.sum.clear(0.0, 0.0, 0.0, 0.0)
    for j in range(n):
        for i in range(n):
            jitter = ((i + 0.5) / n - 0.5, (j + 0.5) / n - 0.5, t.w, t.h)
            replay.main_pass(variant["supersample"], t.sample, jitter)
            t.sum.use()
            replay.ctx.enable_only(moderngl.BLEND)
            replay.ctx.blend_func = moderngl.ONE, moderngl.ONE
            t.sample_tex.use(location=0)
            replay.accumulate["tSample"].value = 0
            replay.accumulate["uWeight"].value = 1.0 / (n * n)
            replay.quad.render(moderngl.TRIANGLES)
    replay.ctx.enable_only(moderngl.NOTHING)


# moderngl reads GL_TIME_ELAPSED into a 32-bit integer (unsigned in 5.13, signed in some older
# versions), which GL clamps: a frame over about 4.29 s reads as 2^32 - 1 ns (or one over 2.15 s as
# 2^31 - 1). Such a frame's GPU time is unknown (None), not that figure.
TIMER_LIMIT_NS = 2**32 - 1


def timer_saturated(ns: int) -> bool:
    return ns >= TIMER_LIMIT_NS or ns == 2**31 - 1


def quantile(xs: list, q: float):
    """The q-quantile of the known values (None: a saturated timer), or None when none is known."""
    s = sorted(x for x in xs if x is not None)
    if not s:
        return None
    pos = q * (len(s) - 1)
    lo = int(pos)
    hi = min(len(s) - 1, lo + 1)
    return s[lo] + (pos - lo) * (s[hi] - s[lo])


def png_bytes(rgba: np.ndarray) -> bytes:
    """A PNG of an RGBA8 image (rows top to bottom)."""
    h, w, _ = rgba.shape
    raw = b"".join(b"\x00" + rgba[y].tobytes() for y in range(h))
    chunk = lambda kind, data: struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")


def read_png(path: Path) -> np.ndarray:
    """Decode an 8-bit RGBA or RGB, non-interlaced PNG (what Chromium's toDataURL writes) to RGBA."""
    data = path.read_bytes()
    pos, idat, w, h, ctype = 8, b"", 0, 0, 6
    while pos < len(data):
        n = struct.unpack(">I", data[pos:pos + 4])[0]
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            if depth != 8 or ctype not in (2, 6) or body[12] != 0:
                raise ValueError(f"{path}: only 8-bit RGB(A) non-interlaced PNGs")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = 4 if ctype == 6 else 3
    raw = np.frombuffer(zlib.decompress(idat), dtype=np.uint8).reshape(h, 1 + w * bpp)
    out = np.zeros((h, w * bpp), dtype=np.int32)
    prev = np.zeros(w * bpp, dtype=np.int32)
    for y in range(h):
        f, line = raw[y, 0], raw[y, 1:].astype(np.int32)
        cur = np.zeros_like(line)
        if f == 0:
            cur = line
        elif f == 2:
            cur = (line + prev) & 255
        else:
            for x in range(len(line)):  # Sub, Average, Paeth depend on the pixel to the left
                a = cur[x - bpp] if x >= bpp else 0
                b = prev[x]
                c = prev[x - bpp] if x >= bpp else 0
                if f == 1:
                    pred = a
                elif f == 3:
                    pred = (a + b) // 2
                else:
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                cur[x] = (line[x] + pred) & 255
        out[y] = cur
        prev = cur
    img = out.reshape(h, w, bpp).astype(np.uint8)
    return img if bpp == 4 else np.concatenate([img, np.full((h, w, 1), 255, np.uint8)], axis=2)


def image_of(t: Targets) -> np.ndarray:
    """The image target's pixels, rows top to bottom."""
    return np.frombuffer(t.color.read(), dtype=np.uint8).reshape(t.h, t.w, 4)[::-1].copy()


def parse_sizes(s: str) -> list[tuple[int, int]]:
    out = []
    for item in s.split(","):
        m = re.fullmatch(r"\s*(\d+)x(\d+)\s*", item)
        if not m:
            raise argparse.ArgumentTypeError(f"--sizes: expected WxH, got {item!r}")
        out.append((int(m.group(1)), int(m.group(2))))
    return out


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="Replay `weft bench speed --export-gpu` frames natively and time them with GPU timer queries.")
    ap.add_argument("export", type=Path, help="folder written by weft bench speed --export-gpu")
    ap.add_argument("--out", type=Path, default=Path("bench/gpu/results"), help="output folder (default bench/gpu/results)")
    ap.add_argument("--sizes", type=parse_sizes, default=[(1920, 1080), (3840, 2160)], help="comma-separated WxH (default 1920x1080,3840x2160)")
    ap.add_argument("--frames", type=int, default=40, help="timed frames per variant (default 40)")
    ap.add_argument("--warmup", type=int, default=3, help="untimed frames per variant first (default 3)")
    ap.add_argument("--variants", help="comma-separated subset of the export's variants")
    ap.add_argument("--png", action="store_true", help="write each variant's image at each size")
    ap.add_argument("--compare", action="store_true", help="at the export's size: mean absolute difference to Chromium's image per variant")
    ap.add_argument("--device-index", type=int, default=0, help="EGL device (default 0)")
    ap.add_argument("--threads", type=int, help="threads across the cloth: sets the fabric draws' fabric.threadsPerUnit, the one uniform "
                    "that the density changes (the export's programs and textures do not depend on it), for the thread sweep")
    args = ap.parse_args(argv)
    if args.frames < 1 or args.warmup < 0:
        ap.error("--frames must be at least 1 and --warmup at least 0")

    manifest_path = args.export / "manifest.json"
    if not manifest_path.is_file():
        ap.error(f"{manifest_path} does not exist: write it with `npx weft bench speed --export-gpu {args.export}`")
    manifest = json.loads(manifest_path.read_text())
    if manifest.get("format") != "weft-gpu-export" or manifest.get("version") != 1:
        ap.error(f"{manifest_path} is not a weft-gpu-export version 1 manifest")
    names = [v["name"] for v in manifest["variants"]]
    if args.variants:
        wanted = [s.strip() for s in args.variants.split(",") if s.strip()]
        bad = [w for w in wanted if w not in names]
        if bad:
            ap.error(f"--variants: {', '.join(bad)} not in the export ({', '.join(names)})")
        names = [n for n in names if n in wanted]
    threads = manifest.get("threads")
    if args.threads is not None:
        if not 1 <= args.threads <= 20000:
            ap.error(f"--threads must be from 1 to 20000, got {args.threads}")
        # The drape's uv spans the cloth once, so threads across it are threads per uv unit (weft bench speed --threads).
        changed = 0
        for v in manifest["variants"]:
            for d in v.get("draws", []):
                for u in d["uniforms"]:
                    if d.get("object") == "fabric" and u["name"] == "fabric.threadsPerUnit":
                        u["value"] = [float(args.threads), float(args.threads)]
                        changed += 1
        if changed == 0:
            ap.error("--threads: the export has no fabric draw with a fabric.threadsPerUnit uniform to set")
        threads = [args.threads, args.threads]
    aspect = manifest["width"] / manifest["height"]
    for w, h in args.sizes:
        if abs(w / h - aspect) > 0.01:
            print(f"run.py: warning: {w}x{h} has another aspect than the export's {manifest['width']}x{manifest['height']}: the image is stretched", file=sys.stderr)

    ctx = moderngl.create_standalone_context(require=430, backend="egl", device_index=args.device_index)
    info = {k: ctx.info.get(k) for k in ("GL_RENDERER", "GL_VENDOR", "GL_VERSION")}
    software = bool(SOFTWARE.search(info["GL_RENDERER"] or ""))
    print(f"run.py: {info['GL_RENDERER']} ({info['GL_VERSION']})", file=sys.stderr)
    if software:
        print(f"run.py: WARNING: {info['GL_RENDERER']} is a software rasteriser: these timings are a CPU's, not a GPU figure", file=sys.stderr)
    t_load = time.perf_counter()
    replay = Replay(ctx, args.export, manifest)
    replay.shadow_pass()  # once, as in the browser bench: it does not depend on the cloth's material
    ctx.finish()
    print(f"run.py: {len(replay.programs)} programs, {len(replay.textures)} textures loaded in {time.perf_counter() - t_load:.1f} s", file=sys.stderr)
    args.out.mkdir(parents=True, exist_ok=True)

    results = []
    for w, h in args.sizes:
        t = Targets(ctx, w, h)
        variants = [replay.variants[n] for n in names]
        for v in variants:
            for _ in range(max(1, args.warmup)):
                frame(replay, t, v)
            ctx.finish()
            if args.png:
                (args.out / f"{v['name'].replace('+', '-')}-{w}x{h}.png").write_bytes(png_bytes(image_of(t)))
            if args.compare and (w, h) == (manifest["width"], manifest["height"]) and v["name"] in manifest["reference_images"]:
                ref = read_png(args.export / manifest["reference_images"][v["name"]]).astype(np.float64)
                diff = np.abs(image_of(t).astype(np.float64) - ref)[..., :3]
                print(f"run.py: {v['name']}: mean |native - Chromium| = {diff.mean() / 255:.4f} (sRGB 0..1), {np.mean(diff.max(axis=2) > 16) * 100:.1f} % of pixels differ by more than 16/255", file=sys.stderr)
        gpu_ms = {n: [] for n in names}
        wall_ms = {n: [] for n in names}
        query = ctx.query(time=True)
        t0 = time.perf_counter()
        for k in range(args.frames):
            for v in variants:
                c0 = time.perf_counter()
                with query:
                    frame(replay, t, v)
                ctx.finish()
                wall_ms[v["name"]].append((time.perf_counter() - c0) * 1000)
                ns = query.elapsed
                gpu_ms[v["name"]].append(None if timer_saturated(ns) else ns / 1e6)
            if (k + 1) % max(1, args.frames // 10) == 0 or k + 1 == args.frames:
                print(f"[{k + 1}/{args.frames}] {w}x{h}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
        med = {n: quantile(gpu_ms[n], 0.5) for n in names}
        rnd = lambda x: None if x is None else round(x, 4)
        ratio = lambda n, base: round(med[n] / med[base], 4) if med.get(base) and med[n] is not None else None
        rows = []
        for n in names:
            saturated = sum(x is None for x in gpu_ms[n])
            if saturated:
                print(f"run.py: {n} at {w}x{h}: {saturated} of {len(gpu_ms[n])} frames took longer than the timer query "
                      "reads (32 bits of ns: 2.15 or 4.29 s); their GPU time is left out (wall time is kept)", file=sys.stderr)
            rows.append({
                "name": n,
                "median_ms": rnd(med[n]),
                "p10_ms": rnd(quantile(gpu_ms[n], 0.1)),
                "frames": len(gpu_ms[n]),
                "timer_saturated_frames": saturated,
                "ratio_to_standard": ratio(n, "standard"),
                "ratio_to_lambert": ratio(n, "lambert"),
                "wall_median_ms": rnd(quantile(wall_ms[n], 0.5)),
                "raw_gpu_ms": [rnd(x) for x in gpu_ms[n]],
                "raw_wall_ms": [round(x, 4) for x in wall_ms[n]],
            })
        results.append({"width": w, "height": h, "variants": rows})
        t.release()

    report = {
        "benchmark": "speed-native",
        "renderer": info["GL_RENDERER"],
        "vendor": info["GL_VENDOR"],
        "gl_version": info["GL_VERSION"],
        "software_renderer": software,
        "threads": threads,
        "export": {k: manifest.get(k) for k in ("revision", "browser", "renderer", "three", "date", "scene", "distance", "threads", "width", "height")},
        "timer": "GL_TIME_ELAPSED query around each frame (median_ms, p10_ms; null raw_gpu_ms: a frame past the query's 32-bit ns, counted in timer_saturated_frames); wall: perf_counter around the frame and glFinish",
        "frames": args.frames,
        "warmup": args.warmup,
        "machine": {"platform": platform.platform(), "python": platform.python_version(), "moderngl": moderngl.__version__, "cpus": os.cpu_count()},
        "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "sizes": results,
    }
    (args.out / "gpu.json").write_text(json.dumps(report, indent=1) + "\n")
    (args.out / "gpu.md").write_text(markdown(report))
    print(f"run.py: wrote {args.out / 'gpu.json'} and {args.out / 'gpu.md'}", file=sys.stderr)
    return 0


def markdown(r: dict) -> str:
    e = r["export"]
    t = r.get("threads")
    threads = "" if t is None else f", {t[0]} threads across the cloth" if t[0] == t[1] else f", {t[0]} × {t[1]} threads across the cloth (u × v)"
    lines = ["# Speed, native replay: `bench/gpu/run.py`", ""]
    lines.append(f"GL renderer \"{r['renderer']}\" ({r['gl_version']}), {r['date'][:10]}; export of revision `{e['revision'][:12]}` "
                 f"({e['scene']}, `{e['distance']}` pose{threads}; programs compiled by {e['browser']} on \"{e['renderer']}\"). "
                 f"{r['frames']} timed frames per variant after {r['warmup']} warm-up frames, round-robin; GPU time by timer query.")
    lines.append("")
    if r["software_renderer"]:
        lines += ["**Software renderer**: these are a CPU's times, not a GPU figure. A software rasteriser such as llvmpipe draws when it "
                  "flushes, outside the timer query, so its median / p10 columns undercount: read the wall column.", ""]
    fmt = lambda x, d=2: "–" if x is None else f"{x:.{d}f}"
    for s in r["sizes"]:
        lines += [f"## {s['width']} × {s['height']}", "", "| variant | median ms | p10 ms | / standard | / lambert | wall ms |", "|---|---:|---:|---:|---:|---:|"]
        for v in s["variants"]:
            k = v.get("timer_saturated_frames") or 0
            sat = f" ({k} frame{'s' if k > 1 else ''} past the timer)" if k else ""
            lines.append(f"| `{v['name']}`{sat} | {fmt(v['median_ms'], 3)} | {fmt(v['p10_ms'], 3)} | {fmt(v['ratio_to_standard'])} | {fmt(v['ratio_to_lambert'])} | {fmt(v['wall_median_ms'], 3)} |")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
