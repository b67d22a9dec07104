#!/usr/bin/env python3
"""Pinocchio in C++ as the yardstick: its header-only algorithms at -O3 -march=native, beside robo's criterion
figures, with ratios (Pinocchio's time / robo's: > 1 means robo is faster).

Models: the UR5 of stdlib/robots/ur5.urdf, and DH chains of 6, 12, 24, 48 and 96 joints written as URDF here
with the same numbers as `cargo bench --bench scaling` uses. Python Pinocchio reads each URDF; the model goes
to bench/pinocchio_cpp/timing.cpp as plain numbers, so the program links none of the wheel's libraries. Before
timing, robo's mass matrix of every model (`robo run`, from the same URDF) is checked against Pinocchio's.
The comparison is paired: benches/paired.rs times robo by timing.cpp's method (a median of 11 rounds over 64
random states) on the same URDF, the two programs run in alternation, and each side keeps its best of five
runs, so that a slow moment of a shared machine flatters neither. robo's criterion medians are printed beside.

Last, the interpreter's share: an iteration of the script-level FK loop (bench/fk_100k.robo, timed whole
process) against the engine's `fk ur5`.

Needs a Python with `pip install pin cmeel-eigen`, g++, a release build of robo, and robo's criterion results:

    cargo build --release && cargo bench --bench kinematics && cargo bench --bench scaling
                                  (the criterion columns; the paired runs need only the release build)
    PY=/path/to/venv/bin/python python3 bench/pinocchio_peers.py      (PY defaults to this python)
"""

import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
HERE = ROOT / "bench" / "pinocchio_cpp"
SIZES = [6, 12, 24, 48, 96]
PY = os.environ.get("PY", sys.executable)
REPEATS = 5
# Pinocchio 4's headers need these (the wheel's own build sets them)
DEFINES = [
    "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
    "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "-DBOOST_FUSION_INVOKE_MAX_ARITY=12",
]


def chain_urdf(n: int) -> str:
    """The scaling bench's chain (benches/scaling.rs) as URDF: joint i turns about z of DH frame i−1; the fixed
    part of row i, Tz(d) Tx(a) Rx(α), is the placement of joint i+1 (of the tool for the last); link i's centre
    of mass and inertia, given in DH frame i, are placed by that same transform."""
    alphas = [math.pi / 2, 0.0, -math.pi / 2]
    d, a = 0.1, 0.3
    out = ['<?xml version="1.0"?>', '<robot name="chain%d">' % n, '  <link name="link0"/>']
    for k in range(n):
        i = k + 1
        alpha = alphas[k % 3]
        mass = 1.0 + 0.1 * (i % 5)
        com = (-0.15, 0.01 * (i % 3), 0.02)
        # com in the joint frame: (a, 0, d) + Rx(α)·com
        ca, sa = math.cos(alpha), math.sin(alpha)
        c = (a + com[0], ca * com[1] - sa * com[2], d + sa * com[1] + ca * com[2])
        out.append(f'  <link name="link{i}"><inertial><origin xyz="{c[0]!r} {c[1]!r} {c[2]!r}" rpy="{alpha!r} 0 0"/>'
                   f'<mass value="{mass!r}"/><inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/>'
                   '</inertial></link>')
        if k == 0:
            origin = '<origin xyz="0 0 0" rpy="0 0 0"/>'
        else:
            pa = alphas[(k - 1) % 3]
            origin = f'<origin xyz="{a!r} 0 {d!r}" rpy="{pa!r} 0 0"/>'
        # revolute with limits: Pinocchio reads a continuous joint as (cos, sin), two coordinates
        out.append(f'  <joint name="q{i}" type="revolute"><parent link="link{k}"/><child link="link{i}"/>'
                   f'{origin}<axis xyz="0 0 1"/><limit lower="-3.2" upper="3.2" effort="100" velocity="10"/></joint>')
    last = alphas[(n - 1) % 3]
    out.append('  <link name="tool0"/>')
    out.append(f'  <joint name="tool" type="fixed"><parent link="link{n}"/><child link="tool0"/>'
               f'<origin xyz="{a!r} 0 {d!r}" rpy="{last!r} 0 0"/></joint>')
    out.append("</robot>")
    return "\n".join(out) + "\n"


EXPORT = r"""
import sys, json
import numpy as np
import pinocchio as pin
m = pin.buildModelFromUrdf(sys.argv[1])
lines = [str(m.njoints - 1)]
for i in range(1, m.njoints):
    kind = m.joints[i].shortname().replace("JointModel", "")
    if kind not in ("RX", "RY", "RZ", "PX", "PY", "PZ"):
        raise SystemExit(f"joint {i} is {kind}: only revolute and prismatic axes")
    H, Y = m.jointPlacements[i], m.inertias[i]
    I = Y.inertia
    nums = [*H.rotation.flatten(), *H.translation, Y.mass, *Y.lever, I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]]
    lines.append(f"{kind} {m.parents[i]} " + " ".join(repr(float(x)) for x in nums))
tool = m.frames[m.getFrameId(sys.argv[2])]
lines.append(f"tool {tool.parentJoint} " + " ".join(repr(float(x)) for x in [*tool.placement.rotation.flatten(), *tool.placement.translation]))
open(sys.argv[3], "w").write("\n".join(lines) + "\n")
q = np.array(json.loads(sys.argv[4]))
d = m.createData()
M = pin.crba(m, d, q)
M = np.triu(M) + np.triu(M, 1).T
print(json.dumps(M.tolist()))
"""


def criterion_ns(name: str):
    path = ROOT / "target" / "criterion" / name / "new" / "estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["median"]["point_estimate"]


def robo_mass_matrix(urdf: pathlib.Path, q):
    script = urdf.parent / "mass.robo"
    script.write_text(f'let r = urdf("{urdf.name}")\nmass_matrix(r, {json.dumps(q)}, drives: false)\n')
    robo = ROOT / "target" / "release" / "robo"
    cmd = [str(robo)] if robo.exists() else ["cargo", "run", "--release", "-q", "--"]
    out = subprocess.run(cmd + ["run", str(script), "--format", "json"], cwd=ROOT, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["value"]


def build(work: pathlib.Path) -> pathlib.Path:
    prefix = subprocess.run(
        [PY, "-c", "import cmeel, os; print(os.path.join(os.path.dirname(cmeel.__file__), '..', 'cmeel.prefix'))"],
        capture_output=True, text=True, check=True).stdout.strip()
    exe = work / "timing"
    src = HERE / "timing.cpp"
    if not exe.exists() or src.stat().st_mtime > exe.stat().st_mtime:
        print("building the C++ timing program (a minute or two) …", file=sys.stderr)
        subprocess.run(["g++", "-O3", "-march=native", "-DNDEBUG", "-std=c++17", str(src), "-o", str(exe),
                        f"-I{prefix}/include", f"-I{prefix}/include/eigen3", *DEFINES, "-w"], check=True)
    return exe


def paired_program() -> pathlib.Path:
    """robo's side of the paired runs: benches/paired.rs, built by cargo, run directly."""
    out = subprocess.run(["cargo", "bench", "--bench", "paired", "--no-run", "--message-format=json"], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        msg = json.loads(line)
        if msg.get("reason") == "compiler-artifact" and msg["target"]["name"] == "paired" and msg.get("executable"):
            return pathlib.Path(msg["executable"])
    raise SystemExit("cargo built no executable for benches/paired.rs")


def ratio(peer, ours):
    return f"{peer / ours:.2f}×" if peer and ours else "–"


def ns(x):
    if x is None:
        return "–"
    return f"{x:.0f} ns" if x < 10_000 else f"{x / 1000:.1f} µs"


def main() -> int:
    work = pathlib.Path(tempfile.gettempdir()) / "robo_pinocchio_peers"
    work.mkdir(exist_ok=True)
    exe = build(work)
    models = [("ur5", ROOT / "stdlib" / "robots" / "ur5.urdf")]
    for n in SIZES:
        p = work / f"chain{n}.urdf"
        p.write_text(chain_urdf(n))
        models.append((f"chain{n}", p))
    paired = paired_program()
    results, paired_results = {}, {}
    for name, urdf in models:
        local = work / urdf.name
        if local != urdf:
            local.write_text(urdf.read_text())
        model_file = work / f"{name}.txt"
        nq = 6 if name == "ur5" else int(name[5:])
        q = [0.1 * ((7 * k) % 11) - 0.5 for k in range(nq)]
        out = subprocess.run([PY, "-c", EXPORT, str(local), "tool0", str(model_file), json.dumps(q)],
                             capture_output=True, text=True, check=True)
        theirs = json.loads(out.stdout)
        ours = robo_mass_matrix(local, q)
        err = max(abs(a - b) for ra, rb in zip(theirs, ours) for a, b in zip(ra, rb))
        scale = max(abs(a) for r in theirs for a in r)
        if err > 1e-9 * max(1.0, scale):
            print(f"{name}: robo's mass matrix differs from Pinocchio's by {err:.3g}: the models disagree", file=sys.stderr)
            return 1
        # this machine's speed drifts by 2× and more over seconds (a shared host): the two timing programs run
        # in alternation, the same method in each (a median of 11 rounds), and each side keeps its best run
        theirs_runs, ours_runs = [], []
        for _ in range(REPEATS):
            theirs_runs.append(json.loads(subprocess.run([str(exe), str(model_file)], capture_output=True, text=True,
                                                         check=True).stdout))
            ours_runs.append(json.loads(subprocess.run([str(paired), str(local)], capture_output=True, text=True,
                                                       check=True).stdout))
        timing = {key: min(r[key] for r in theirs_runs) for key in theirs_runs[0]}
        results[name] = timing
        paired_results[name] = {key: min(r[key] for r in ours_runs) for key in ours_runs[0]}
        print(f"{name}: models agree (mass matrices within {err:.1g}); Pinocchio C++ {timing}; robo {paired_results[name]}",
              file=sys.stderr)

    pin_ur5 = results["ur5"]
    rows = [
        ("FK", "fk ur5", pin_ur5["fk"]),
        ("FK + Jacobian", "fk+jacobian ur5", pin_ur5["fk_jacobian"]),
        ("RNEA", "rnea ur5", pin_ur5["rnea"]),
        ("CRBA / mass matrix (Pinocchio: crba, the upper triangle)", "crba ur5", pin_ur5["crba"]),
        ("mass matrix M whole (Pinocchio: crba + the lower triangle)", "crba ur5", pin_ur5["mass_matrix"]),
        ("forward dynamics (robo fdyn, its default: ABA from 6 joints; Pinocchio ABA)", "fdyn ur5", pin_ur5["aba"]),
        ("ABA (both)", "aba ur5", pin_ur5["aba"]),
    ]
    ours_ur5 = paired_results["ur5"]
    keys = {"fk ur5": "fk", "fk+jacobian ur5": "fk_jacobian", "rnea ur5": "rnea", "crba ur5": "crba",
            "fdyn ur5": "fdyn", "aba ur5": "aba"}
    print(f"\nUR5 (stdlib/robots/ur5.urdf), ns per call. Paired: both timing programs in alternation, the same "
          f"method (median of 11 rounds), best of {REPEATS} runs each. Criterion: robo's medians from target/criterion.\n")
    print("| | robo paired | Pinocchio C++ | Pinocchio/robo | robo criterion | Pinocchio/robo criterion |")
    print("|---|---|---|---|---|---|")
    for label, bench_id, theirs in rows:
        ours = criterion_ns(bench_id)
        mine = ours_ur5[keys[bench_id]]
        print(f"| {label} | {ns(mine)} | {ns(theirs)} | {ratio(theirs, mine)} | {ns(ours)} | {ratio(theirs, ours)} |")
    print("\nDH chains, paired as above, robo / Pinocchio C++ (Pinocchio/robo)\n")
    print("| n | FK | FK + Jacobian | RNEA | CRBA | ABA | robo fdyn (auto) vs Pinocchio ABA |")
    print("|---|---|---|---|---|---|---|")
    for n in SIZES:
        t, o = results[f"chain{n}"], paired_results[f"chain{n}"]
        cells = [f"{ns(o[key])} / {ns(t[key])} ({ratio(t[key], o[key])})"
                 for key in ["fk", "fk_jacobian", "rnea", "crba", "aba"]]
        cells.append(f"{ns(o['fdyn'])} / {ns(t['aba'])} ({ratio(t['aba'], o['fdyn'])})")
        print(f"| {n} | " + " | ".join(cells) + " |")
    print("\nDH chains, robo's criterion medians (benches/scaling.rs) against the paired Pinocchio figures\n")
    print("| n | FK | FK + Jacobian | RNEA | CRBA | ABA | robo fdyn (auto) vs Pinocchio ABA |")
    print("|---|---|---|---|---|---|---|")
    for n in SIZES:
        t = results[f"chain{n}"]
        cells = []
        for what, key in [("fk", "fk"), ("jacobian", "fk_jacobian"), ("rnea", "rnea"), ("crba", "crba"), ("aba", "aba")]:
            ours = criterion_ns(f"scaling/{what}/{n}")
            cells.append(f"{ns(ours)} / {ns(t[key])} ({ratio(t[key], ours)})")
        # robo's default method (fdyn.rs, ABA_FROM): ABA from 6 joints
        fd = criterion_ns(f"scaling/{'aba' if n >= 6 else 'fdyn crba'}/{n}")
        cells.append(f"{ns(fd)} / {ns(t['aba'])} ({ratio(t['aba'], fd)})")
        print(f"| {n} | " + " | ".join(cells) + " |")
    script_loop(work)
    return 0


def script_loop(work: pathlib.Path, rounds: int = 15):
    """The interpreter's share: one `x = x + fk(ur5, q).p[1]` iteration of bench/fk_100k.robo, whole process,
    against the engine's `fk ur5`. An iteration is the difference between the script and the same script
    with one iteration, over 99,999; the two run in alternation so that both see the same moments."""
    robo = ROOT / "target" / "release" / "robo"
    full = ROOT / "bench" / "fk_100k.robo"
    text = full.read_text()
    if not robo.exists() or "1..100000" not in text:
        print("\n(no target/release/robo, or bench/fk_100k.robo changed: the script loop is not timed)")
        return
    one = work / "fk_1.robo"
    one.write_text(text.replace("1..100000", "1..1"))

    def run(path):
        t = time.perf_counter()
        subprocess.run([str(robo), "run", str(path)], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t

    pairs = [(run(full), run(one)) for _ in range(rounds)]
    best = (min(a for a, _ in pairs) - min(b for _, b in pairs)) / 99_999 * 1e9
    median = statistics.median(a - b for a, b in pairs) / 99_999 * 1e9
    engine = criterion_ns("fk ur5")
    print("\nThe script-level FK loop (bench/fk_100k.robo, whole process), ns per iteration\n")
    print("| | best of %d | median | engine `fk ur5` | iteration / engine (target ≤ 3×) |" % rounds)
    print("|---|---|---|---|---|")
    share = f"{best / engine:.2f}× (median {median / engine:.2f}×)" if engine else "–"
    print(f"| `x = x + fk(ur5, q).p[1]` | {ns(best)} | {ns(median)} | {ns(engine)} | {share} |")


if __name__ == "__main__":
    sys.exit(main())
