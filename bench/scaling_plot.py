#!/usr/bin/env python3
"""The scaling table and plot of docs/language.md from `cargo bench --bench scaling`.

Reads criterion's medians (target/criterion/scaling/<what>/<n>/new/estimates.json), prints a Markdown table
of ns per call against the chain's length, and writes docs/scaling.svg: ns against n on log-log axes, with
the slopes the algorithms should have (RNEA and ABA linear, CRBA quadratic, the Cholesky path cubic).

    cargo bench --bench scaling && python3 bench/scaling_plot.py
"""

import json
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SERIES = [
    ("fk", "FK", "#1565c0"),
    ("jacobian", "FK + Jacobian", "#6a1b9a"),
    ("rnea", "RNEA", "#2e7d32"),
    ("crba", "CRBA (mass matrix)", "#ef6c00"),
    ("aba", "ABA (forward dynamics)", "#c62828"),
    ("fdyn crba", "CRBA + LDLᵀ (forward dynamics)", "#5d4037"),
]
SIZES = [6, 12, 24, 48, 96]


def median_ns(what: str, n: int) -> float:
    path = ROOT / "target" / "criterion" / "scaling" / what / str(n) / "new" / "estimates.json"
    data = json.loads(path.read_text())
    return data["median"]["point_estimate"]


def fmt(ns: float) -> str:
    return f"{ns:.0f} ns" if ns < 10_000 else f"{ns / 1000:.1f} µs"


def main() -> int:
    try:
        table = {w: [median_ns(w, n) for n in SIZES] for w, _, _ in SERIES}
    except FileNotFoundError as e:
        print(f"no criterion results ({e.filename}): run `cargo bench --bench scaling` first", file=sys.stderr)
        return 2
    print("| n | " + " | ".join(label for _, label, _ in SERIES) + " |")
    print("|---" * (len(SERIES) + 1) + "|")
    for k, n in enumerate(SIZES):
        print(f"| {n} | " + " | ".join(fmt(table[w][k]) for w, _, _ in SERIES) + " |")
    # the slope of log t against log n between 24 and 96 joints
    print()
    for w, label, _ in SERIES:
        slope = math.log(table[w][4] / table[w][2]) / math.log(96 / 24)
        print(f"{label}: t ∝ n^{slope:.2f} from 24 to 96 joints")

    width, height, left, bottom, top, right = 760, 480, 70, 50, 40, 260
    lo = min(min(v) for v in table.values())
    hi = max(max(v) for v in table.values())
    ylo, yhi = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    xlo, xhi = math.log10(5), math.log10(110)

    def px(n: float) -> float:
        return left + (math.log10(n) - xlo) / (xhi - xlo) * (width - left - right)

    def py(ns: float) -> float:
        return height - bottom - (math.log10(ns) - ylo) / (yhi - ylo) * (height - bottom - top)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" '
        'font-family="sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>',
        f'<text x="{(width - right + left) / 2:.0f}" y="22" text-anchor="middle" font-size="14">'
        "time per call against the chain's length (log–log)</text>",
    ]
    for e in range(ylo, yhi + 1):
        y = py(10**e)
        label = {0: "1 ns", 1: "10 ns", 2: "100 ns", 3: "1 µs", 4: "10 µs", 5: "100 µs", 6: "1 ms"}.get(e, f"1e{e} ns")
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{width - right}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end" fill="#555">{label}</text>')
    for n in SIZES:
        x = px(n)
        out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{height - bottom}" stroke="#eee"/>')
        out.append(f'<text x="{x:.1f}" y="{height - bottom + 16}" text-anchor="middle" fill="#555">{n}</text>')
    out.append(
        f'<text x="{(width - right + left) / 2:.0f}" y="{height - 12}" text-anchor="middle">joints n</text>'
    )
    for k, (w, label, colour) in enumerate(SERIES):
        pts = " ".join(f"{px(n):.1f},{py(t):.1f}" for n, t in zip(SIZES, table[w]))
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for n, t in zip(SIZES, table[w]):
            out.append(f'<circle cx="{px(n):.1f}" cy="{py(t):.1f}" r="3" fill="{colour}"/>')
        y = top + 20 + 22 * k
        out.append(f'<line x1="{width - right + 20}" y1="{y}" x2="{width - right + 45}" y2="{y}" stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{width - right + 50}" y="{y + 4}">{label}</text>')
    out.append("</svg>\n")
    (ROOT / "docs" / "scaling.svg").write_text("".join(out))
    print("\nwrote docs/scaling.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
