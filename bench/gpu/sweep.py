#!/usr/bin/env python3
"""The thread-density sweep on a GPU: gathers the gpu.json files of run.py runs at several
densities (run.py --threads N, as device.sh runs them) into one table, threads.md and threads.json, with
each variant's median, its ratio to `standard` at the same density, and the sweep's slowest over
fastest (the issue's goal: `analytic` flat in thread density).

    python3 bench/gpu/sweep.py --out DIR RESULT_DIR [RESULT_DIR ...]
"""
import argparse
import json
import sys
from pathlib import Path


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("results", type=Path, nargs="+", help="folders holding run.py's gpu.json, one per density")
    args = ap.parse_args(argv)
    points = []
    for d in args.results:
        f = d / "gpu.json"
        if not f.is_file():
            print(f"sweep.py: {f} is missing (did run.py fail for that density?)", file=sys.stderr)
            return 2
        r = json.loads(f.read_text())
        t = r.get("threads")
        if t is None:
            print(f"sweep.py: {f}: no thread density recorded (run run.py with --threads N)", file=sys.stderr)
            return 2
        threads = t[0] if t[0] == t[1] else f"{t[0]} × {t[1]}"
        # A software renderer draws outside the timer query (run.py's note): its wall time is the figure.
        key = "wall_median_ms" if r["software_renderer"] else "median_ms"
        for s in r["sizes"]:
            points.append({"threads": threads, "width": s["width"], "height": s["height"], "timing": key,
                           "variants": {v["name"]: v[key] for v in s["variants"]}, "renderer": r["renderer"],
                           "software_renderer": r["software_renderer"], "revision": r["export"]["revision"]})
    points.sort(key=lambda p: (p["width"] * p["height"], float(str(p["threads"]).split(" ")[0])))
    names = list(dict.fromkeys(n for p in points for n in p["variants"]))
    lines = ["# Thread-density sweep, native replay (`bench/gpu/sweep.py`)", ""]
    first = points[0]
    lines.append(f"GL renderer \"{first['renderer']}\"; export of revision `{first['revision'][:12]}`; median ms per frame"
                 " (run.py's GPU timer, or its wall time on a software renderer), and × `standard` at the same density.")
    if any(p["software_renderer"] for p in points):
        lines += ["", "**Software renderer**: a CPU's wall times, not a GPU figure."]
    flat = []
    for size in dict.fromkeys((p["width"], p["height"]) for p in points):
        rows = [p for p in points if (p["width"], p["height"]) == size]
        lines += ["", f"## {size[0]} × {size[1]}", "", "| threads | " + " | ".join(f"`{n}` ms" for n in names) + " | " +
                  " | ".join(f"`{n}` / standard" for n in names if n != "standard") + " |",
                  "|---:|" + "---:|" * (2 * len(names) - (1 if "standard" in names else 0))]
        for p in rows:
            v = p["variants"]
            ms = [("–" if v.get(n) is None else f"{v[n]:.3f}") for n in names]
            ratio = [("–" if v.get(n) is None or not v.get("standard") else f"{v[n] / v['standard']:.2f}") for n in names if n != "standard"]
            lines.append(f"| {p['threads']} | " + " | ".join(ms) + " | " + " | ".join(ratio) + " |")
        for n in names:
            ms = [p["variants"].get(n) for p in rows]
            if n == "standard" or any(x is None for x in ms) or len(ms) < 2:
                continue
            ratios = [p["variants"][n] / p["variants"]["standard"] for p in rows if p["variants"].get("standard")]
            entry = {"width": size[0], "height": size[1], "variant": n, "slowest_over_fastest_ms": max(ms) / min(ms),
                     "slowest_over_fastest_ratio": max(ratios) / min(ratios) if len(ratios) == len(ms) else None}
            flat.append(entry)
            lines.append(f"\n`{n}`: slowest / fastest = {entry['slowest_over_fastest_ms']:.2f} in ms" +
                         ("" if entry["slowest_over_fastest_ratio"] is None else f", {entry['slowest_over_fastest_ratio']:.2f} as × standard"))
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "threads.json").write_text(json.dumps({"points": points, "flatness": flat}, indent=1) + "\n")
    (args.out / "threads.md").write_text("\n".join(lines) + "\n")
    print(f"sweep.py: wrote {args.out / 'threads.json'} and {args.out / 'threads.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
