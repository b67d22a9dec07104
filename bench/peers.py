#!/usr/bin/env python3
"""Runs the peers (Pinocchio, Robotics Toolbox) on the same robots in the same run as robo and prints ratios.

Needs `pip install pin roboticstoolbox-python` (not a dependency of `cargo test`). robo's per-call figures come
from criterion (`cargo bench --bench kinematics` and `--bench trajectory`, run first by this script unless
--no-bench), its whole-process figure from timing `robo run bench/fk_100k.robo`. Figures: FK, FK + Jacobian, RNEA,
CRBA, ABA against Pinocchio on stdlib/robots/ur5.urdf (with equality checks), IK against the Robotics Toolbox's C++
LM, a 1e6-sample PTP against RTB's mtraj, a 100-sample LIN with IK against RTB's ctraj + ik_LM.

    python3 bench/peers.py [--no-bench]
"""
import json
import os
import tempfile
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def per_call_ns(fn, n=20000, repeat=5):
    best = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(n):
            fn()
        best.append((time.perf_counter() - t) / n * 1e9)
    return statistics.median(best)


def criterion_ns(name):
    path = os.path.join(ROOT, "target", "criterion", name, "new", "estimates.json")
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"]


def main():
    ik_stats = {}
    if "--no-bench" not in sys.argv:
        out = subprocess.run(["cargo", "bench", "--bench", "kinematics", "--", "--warm-up-time", "1", "--measurement-time", "3"],
                             cwd=ROOT, check=True, capture_output=True, text=True).stdout
        subprocess.run(["cargo", "bench", "--bench", "trajectory", "--", "--warm-up-time", "1", "--measurement-time", "5"],
                       cwd=ROOT, check=True, capture_output=True)
        for line in out.splitlines():
            if line.startswith("ik ") and "median" in line:
                print(line)
                name = line.split()[1].rstrip(":")
                ik_stats[name] = float(line.split("median ")[1].split(" ")[0])
    subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
    rows = []

    import numpy as np
    import pinocchio as pin
    model = pin.buildModelFromUrdf(os.path.join(ROOT, "stdlib", "robots", "ur5.urdf"))
    data = model.createData()
    ee = model.getFrameId("tool0")
    rng = np.random.default_rng(1)
    qs = [pin.randomConfiguration(model) for _ in range(64)]
    k = [0]

    def fk():
        k[0] = (k[0] + 1) & 63
        pin.forwardKinematics(model, data, qs[k[0]])

    def fkj():
        k[0] = (k[0] + 1) & 63
        pin.computeFrameJacobian(model, data, qs[k[0]], ee, pin.LOCAL_WORLD_ALIGNED)

    def empty():
        k[0] = (k[0] + 1) & 63

    overhead = per_call_ns(empty)
    pin_fk = per_call_ns(fk) - overhead
    pin_fkj = per_call_ns(fkj) - overhead
    rows.append(("FK ur5 (ns/call)", criterion_ns("fk ur5"), pin_fk, "Pinocchio forwardKinematics"))
    rows.append(("FK + Jacobian ur5 (ns/call)", criterion_ns("fk+jacobian ur5"), pin_fkj, "Pinocchio computeFrameJacobian"))

    # cross-check: the same URDF gives the same tool pose in both
    q = qs[3]
    pin.framesForwardKinematics(model, data, q)
    pin_T = data.oMf[ee].homogeneous
    script = "let a = urdf(\"robots/ur5.urdf\")\nfk(a, %s)\n" % json.dumps(list(map(float, q)))
    tmp = os.path.join(tempfile.mkdtemp(), "peer_check.robo")
    with open(tmp, "w") as f:
        f.write(script)
    out = subprocess.run([os.path.join(ROOT, "target", "release", "robo"), "run", tmp, "--format", "json"],
                         capture_output=True, text=True, check=True).stdout
    os.remove(tmp)
    robo_T = np.array(json.loads(out.splitlines()[-1])["value"])
    print(f"same URDF, same q: max |T_robo - T_pinocchio| = {np.abs(robo_T - pin_T).max():.2e}")

    # dynamics on the same URDF: equality, then timings
    q, v, a = qs[5], np.linspace(-0.3, 0.4, model.nv), np.linspace(0.5, -0.2, model.nv)
    tau_pin = pin.rnea(model, data, q, v, a)
    M_pin = pin.crba(model, data, q)
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    qdd_pin = pin.aba(model, data, q, v, tau_pin * 0.5)
    lst = lambda x: json.dumps(list(map(float, x)))
    script = (f"let a = urdf(\"robots/ur5.urdf\")\nrne(a, {lst(q)}, {lst(v)}, {lst(a)})\nmass_matrix(a, {lst(q)})\n"
              f"fdyn(a, {lst(q)}, {lst(v)}, {lst(tau_pin * 0.5)})\n")
    with open(tmp, "w") as f:
        f.write(script)
    out = subprocess.run([os.path.join(ROOT, "target", "release", "robo"), "run", tmp, "--format", "json"],
                         capture_output=True, text=True, check=True).stdout.splitlines()
    os.remove(tmp)
    tau_r, M_r, qdd_r = (np.array(json.loads(line)["value"]) for line in out)
    print(f"same URDF: max |tau_robo - rnea| = {np.abs(tau_r - tau_pin).max():.2e}, "
          f"max |M_robo - crba| = {np.abs(M_r - M_pin).max():.2e}, max |qdd_robo - aba| = {np.abs(qdd_r - qdd_pin).max():.2e}")

    def rnea():
        k[0] = (k[0] + 1) & 63
        pin.rnea(model, data, qs[k[0]], v, a)

    def crba():
        k[0] = (k[0] + 1) & 63
        pin.crba(model, data, qs[k[0]])

    def aba():
        k[0] = (k[0] + 1) & 63
        pin.aba(model, data, qs[k[0]], v, a)

    rows.append(("RNEA ur5 (ns/call)", criterion_ns("rnea ur5"), per_call_ns(rnea) - overhead, "Pinocchio rnea"))
    rows.append(("mass matrix ur5 (ns/call)", criterion_ns("crba ur5"), per_call_ns(crba) - overhead, "Pinocchio crba"))
    rows.append(("forward dynamics ur5 (ns/call)", criterion_ns("fdyn ur5"), per_call_ns(aba) - overhead, "Pinocchio aba"))

    # whole process: 100k FK calls from a script vs from Python
    def run_robo():
        t = time.perf_counter()
        subprocess.run([os.path.join(ROOT, "target", "release", "robo"), "run", os.path.join(ROOT, "bench", "fk_100k.robo")],
                       check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t

    py = ("import pinocchio as pin, numpy as np\n"
          f"m = pin.buildModelFromUrdf({os.path.join(ROOT, 'stdlib', 'robots', 'ur5.urdf')!r}); d = m.createData()\n"
          "q = pin.randomConfiguration(m)\nx = 0.0\n"
          "for i in range(100000):\n    pin.forwardKinematics(m, d, q); x += d.oMi[6].translation[0]\n")

    def run_pin():
        t = time.perf_counter()
        subprocess.run([sys.executable, "-c", py], check=True)
        return time.perf_counter() - t

    robo_proc = statistics.median(run_robo() for _ in range(5))
    pin_proc = statistics.median(run_pin() for _ in range(3))
    rows.append(("100k FK calls, whole process (s)", robo_proc, pin_proc, "Python loop over Pinocchio"))

    # IK: the Robotics Toolbox's C++ LM on Panda (ETS.ik_LM, the call behind its published 97 µs), 200 random reachable targets, joint limits on
    import roboticstoolbox as rtb
    panda = rtb.models.Panda()
    ets = panda.ets()
    rng = np.random.default_rng(42)
    times, success, close = [], 0, 0
    for _ in range(200):
        q = np.array([rng.uniform(lo, hi) for lo, hi in panda.qlim.T])
        T = ets.eval(q)
        t = time.perf_counter()
        sol = ets.ik_LM(T, joint_limits=True)
        times.append(time.perf_counter() - t)
        if sol.success:
            success += 1
            if np.abs(ets.eval(sol.q) - T).max() < 1e-6:
                close += 1
    if "panda" in ik_stats:
        rows.append(("IK panda median (µs)", ik_stats["panda"], statistics.median(times) * 1e6,
                     f"RTB C++ ETS.ik_LM: {success}/200 'success' (tol on a squared error), {close}/200 within 1e-6"))

    # trajectories: a 6-joint trapezoidal PTP sampled at 1e6 points (q, qd, qdd), and a 100-pose Cartesian line on
    # the Puma 560 solved by IK pose by pose from the previous solution (RTB: ctraj, then the C++ ETS.ik_LM)
    from roboticstoolbox.tools import trajectory as rtraj
    t = np.linspace(0, 2.5, 1_000_000)
    q0, q1 = np.zeros(6), np.array([1, -0.5, 2, 0.3, -1.2, 0.8])
    best = []
    for _ in range(3):
        t0 = time.perf_counter()
        tr = rtraj.mtraj(rtraj.trapezoidal, q0, q1, t)
        best.append(time.perf_counter() - t0)
    assert tr.q.shape == (1_000_000, 6)
    rows.append(("PTP 6 joints x 1e6 samples (ms)", criterion_ns("ptp/sample 6 joints x 1e6, trapezoid") / 1e6,
                 min(best) * 1e3, "RTB mtraj(trapezoidal) (numpy)"))
    puma = rtb.models.DH.Puma560()
    pets = puma.ets()
    import spatialmath as sm
    T0 = pets.eval(puma.qn)
    T1 = (sm.SE3.Trans(0.1, 0.2, 0.3) * sm.SE3(T0) * sm.SE3.Rz(0.5)).A
    best = []
    for _ in range(5):
        t0 = time.perf_counter()
        poses = rtb.ctraj(sm.SE3(T0), sm.SE3(T1), 100)
        qprev, ok = np.array(puma.qn, dtype=float), 0
        for T in poses:
            sol = pets.ik_LM(T.A, q0=qprev, joint_limits=True)
            ok += bool(sol.success)
            qprev = sol.q
        best.append(time.perf_counter() - t0)
    rows.append(("LIN puma560, 100 samples with IK (ms)", criterion_ns("lin/puma560 lin, 100 samples_ build (IK + checks)") / 1e6,
                 min(best) * 1e3, f"RTB ctraj + C++ ETS.ik_LM per pose ({ok}/100 'success')"))

    print(f"{'figure':36} {'robo':>12} {'peer':>12} {'peer/robo':>10}  peer")
    for name, r, p, who in rows:
        print(f"{name:36} {r:12.4g} {p:12.4g} {p / r:10.2f}  {who}")


if __name__ == "__main__":
    main()
