#!/usr/bin/env python3
"""Runs OMPL (from PyPI) on the two planning problems of shared/reference/peer-benchmarks.json in the same run as
robo's criterion bench `planning`, and prints both with ratios.

OMPL gets the settings of the recorded runs: RRTConnect with the range a fifth of the space's diagonal, states
checked 1 % of the space's extent apart, a Python validity checker (as recorded); RRT* stopped at its first
solution or after 1 s. robo's time is the per-plan median the bench prints (over seeds 0..=50, each seed the best
of five runs of its deterministic plan): OMPL's recorded figure is also a median over runs of one plan. Criterion's
own figure (a median of sample means, so in effect a mean over seeds) is printed beside it.

    pip install ompl
    python3 bench/planning_peers.py [--no-bench] [--runs 50]
"""
import json
import math
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PROBLEMS = os.path.join(ROOT, "..", "shared", "reference", "peer-benchmarks.json")


def criterion_us(group, name):
    path = os.path.join(ROOT, "target", "criterion", group, name, "new", "estimates.json")
    with open(path) as f:
        return json.load(f)["median"]["point_estimate"] / 1000.0


def free_2d(p, problem):
    x, y = p
    for cx, cy, r in problem["circles"]:
        if (x - cx) ** 2 + (y - cy) ** 2 <= r * r:
            return False
    for x0, y0, x1, y1 in problem["boxes"]:
        if x0 <= x <= x1 and y0 <= y <= y1:
            return False
    return True


def seg_disc(ax, ay, bx, by, cx, cy):
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((cx - ax) * dx + (cy - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(ax + t * dx - cx, ay + t * dy - cy)


def free_6d(q, problem):
    x = y = a = 0.0
    pts = [(0.0, 0.0)]
    for qi in q:
        a += qi
        x += problem["link_length"] * math.cos(a)
        y += problem["link_length"] * math.sin(a)
        pts.append((x, y))
    for (ax, ay), (bx, by) in zip(pts, pts[1:]):
        for cx, cy, r in problem["circles"]:
            if seg_disc(ax, ay, bx, by, cx, cy) <= r:
                return False
    return True


def ompl_runs(problem, dim, bounds, free, planner, runs, first_only):
    from ompl import base as ob, geometric as og, util as ou
    ou.setLogLevel(ou.LOG_NONE)
    times, checks, lengths, solved = [], [], [], 0
    for _ in range(runs):
        space = ob.RealVectorStateSpace(dim)
        b = ob.RealVectorBounds(dim)
        b.setLow(bounds[0])
        b.setHigh(bounds[1])
        space.setBounds(b)
        ss = og.SimpleSetup(space)
        count = [0]

        def valid(s):
            count[0] += 1
            return free([s[i] for i in range(dim)], problem)

        ss.setStateValidityChecker(valid)
        ss.getSpaceInformation().setStateValidityCheckingResolution(0.01)
        start, goal = space.allocState(), space.allocState()
        for i in range(dim):
            start[i], goal[i] = problem["start"][i], problem["goal"][i]
        ss.setStartAndGoalStates(start, goal)
        diagonal = math.sqrt(dim) * (bounds[1] - bounds[0])
        p = (og.RRTConnect if planner == "RRTConnect" else og.RRTstar)(ss.getSpaceInformation())
        p.setRange(0.2 * diagonal)
        ss.setPlanner(p)
        if first_only:
            # an objective any path satisfies: RRT* stops at its first solution (or after 1 s)
            objective = ob.PathLengthOptimizationObjective(ss.getSpaceInformation())
            objective.setCostThreshold(ob.Cost(float("inf")))
            ss.setOptimizationObjective(objective)
            t = time.perf_counter()
            ss.solve(1.0)
        else:
            t = time.perf_counter()
            ss.solve(10.0)
        dt = time.perf_counter() - t
        if ss.haveExactSolutionPath():
            solved += 1
            times.append(dt)
            checks.append(count[0])
            lengths.append(ss.getSolutionPath().length())
    med = lambda v: statistics.median(v) if v else float("nan")
    return {"solved": solved, "runs": runs, "time_us": med(times) * 1e6, "checks": med(checks)}


def main():
    from ompl import util as ou
    # OMPL takes one seed per process, before its first sample
    ou.RNG.setSeed(1)
    runs = 50
    if "--runs" in sys.argv:
        runs = int(sys.argv[sys.argv.index("--runs") + 1])
    robo_checks, robo_per_plan, robo_star = {}, {}, ""
    if "--no-bench" not in sys.argv:
        out = subprocess.run(["cargo", "bench", "--bench", "planning"], cwd=ROOT, check=True, capture_output=True,
                             text=True)
        for line in out.stderr.splitlines():
            if line.startswith("median collision checks:"):
                for part in line.split(":", 1)[1].split(","):
                    name, value = part.strip().rsplit(" ", 1)
                    robo_checks[name] = int(value)
            if line.startswith("per-plan median µs:"):
                for part in line.split(":", 1)[1].split(","):
                    name, value = part.strip().rsplit(" ", 1)
                    robo_per_plan[name] = float(value)
            if line.startswith("rrt_star 6d first solution"):
                robo_star = line
    with open(PROBLEMS) as f:
        problems = json.load(f)["planning_problems"]
    p2, p6 = problems["2d"], problems["6d"]
    rows = []
    for label, key, problem, dim, bounds, free in [
        ("RRT-Connect 2-D", "rrt_connect 2d", p2, 2, (0.0, 1.0), free_2d),
        ("RRT-Connect 6-D", "rrt_connect 6d", p6, 6, (-math.pi, math.pi), free_6d),
    ]:
        o = ompl_runs(problem, dim, bounds, free, "RRTConnect", runs, False)
        group = "plan 2d" if dim == 2 else "plan 6d"
        crit_us = criterion_us(group, key)
        robo_us = robo_per_plan.get(key, float("nan"))
        checks = robo_checks.get(key, float("nan"))
        rows.append((label, robo_us, crit_us, o["time_us"], checks, o["checks"], o["solved"], runs))
    print(f"{'problem':<18} {'robo µs':>9} {'criterion':>9} {'OMPL µs':>9} {'OMPL/robo':>9} {'robo checks':>12} {'OMPL checks':>12} {'checks ratio':>12}  OMPL solved")
    for label, r, c, o, rc, oc, solved, n in rows:
        # without the bench's run (--no-bench) there is no per-plan median: the ratio is then criterion's
        ratio = o / (c if math.isnan(r) else r)
        print(f"{label:<18} {r:9.1f} {c:9.1f} {o:9.1f} {ratio:9.1f} {rc:12} {oc:12.1f} {rc / oc:12.2f}  {solved}/{n}")
    print("robo µs: the per-plan median (seeds 0..=50, each the best of five runs; nan with --no-bench, and the ratio"
          " is then criterion's); criterion: its median of sample means")
    o = ompl_runs(p6, 6, (-math.pi, math.pi), free_6d, "RRTstar", runs, True)
    print(f"RRT* 6-D first solution within 1 s: OMPL {o['solved']}/{runs}, median {o['time_us'] / 1e6:.3f} s; robo: {robo_star or '(run without --no-bench)'}")


if __name__ == "__main__":
    main()
