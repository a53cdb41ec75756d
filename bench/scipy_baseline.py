"""Integrate the exported epicyclic system with scipy.integrate.solve_ivp (RK45 and Radau) and
compare wall time, stage LSC and mesh forces with `epicyclic simulate` (HHT and Dormand-Prince)
run on the same window and tolerances, in this script.

Equations (linear law, constant stiffness; see `epicyclic export-system`):
    M q'' + C q' + K q = F0 - sum_m (k_m e_m(t) + c_m e_m'(t)) g_m,
    e_m(t) = e0_m + sum_h Im((re_h + i im_h) exp(i ratio_h * W * t)).
Initial state: the frozen-time static solution, as epicyclic's default.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp


def load(binary, workdir, extra):
    path = os.path.join(workdir, "system.json")
    subprocess.run([binary, "export-system", "--out", path, *extra], check=True, capture_output=True)
    with open(path) as f:
        return json.load(f)


class System:
    def __init__(self, d):
        self.M = np.array(d["mass"])
        self.K = np.array(d["stiffness"])
        self.C = np.array(d["damping"])
        self.F0 = np.array(d["load"])
        self.G = np.array([m["g"] for m in d["meshes"]])  # meshes x dofs
        self.k = np.array([m["stiffness_n_per_m"] for m in d["meshes"]])
        self.c = np.array([m["damping_ns_per_m"] for m in d["meshes"]])
        self.e0 = np.array([m["error_constant_m"] for m in d["meshes"]])
        w = d["input_speed_rad_per_s"]
        ratios = [r["ratio"] for r in d["rotors"]]
        nm, nr = len(self.k), len(ratios)
        self.P = np.zeros((nm, nr), dtype=complex)
        for i, m in enumerate(d["meshes"]):
            for h in m["error_harmonics"]:
                self.P[i, h["rotor"]] += h["re"] + 1j * h["im"]
        self.omega = w * np.array(ratios)
        self.n = len(self.M)
        self.stages = [s["meshes"] for s in d["stages"]]

    def errors(self, t):
        z = np.exp(1j * self.omega * t)
        e = self.e0 + (self.P @ z).imag
        de = (self.P @ (1j * self.omega * z)).imag
        return e, de

    def rhs(self, t, y):
        n = self.n
        q, v = y[:n], y[n:]
        e, de = self.errors(t)
        f = self.F0 - self.G.T @ (self.k * e + self.c * de) - self.C @ v - self.K @ q
        return np.concatenate([v, f / self.M])

    def initial(self):
        e, de = self.errors(0.0)
        q0 = np.linalg.solve(self.K, self.F0 - self.G.T @ (self.k * e))
        v0 = np.linalg.solve(self.K, -self.G.T @ (self.k * de))
        return np.concatenate([q0, v0])

    def forces(self, t, y):
        n = self.n
        e, de = self.errors(t)
        return self.k * (self.G @ y[:n] + e) + self.c * (self.G @ y[n:] + de)


def stage_lsc(stages, forces):
    out = []
    for idx in stages:
        f = forces[:, idx]
        out.append(float((len(idx) * f / f.sum(axis=1, keepdims=True)).max()))
    return out


def run_epicyclic(binary, workdir, method, window, tol, extra):
    out = os.path.join(workdir, method)
    cmd = [binary, "simulate", "--method", method, "--window", f"{window[0]}:{window[1]}",
           "--output-dt", "1e-4", "--format", "json", "--out", out, *extra]
    if method == "dopri5":
        cmd += ["--rtol", str(tol[0]), "--atol", str(tol[1])]
    t = time.perf_counter()
    r = subprocess.run(cmd, check=True, capture_output=True, text=True)
    wall = time.perf_counter() - t
    summary = json.loads(r.stdout)
    with open(os.path.join(out, "timeseries.csv")) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(x) for x in row] for row in rows[1:]])
    cols = [i for i, h in enumerate(header) if h.startswith("force_")]
    keep = (data[:, 0] >= window[0] - 1e-12) & (data[:, 0] < window[1] - 1e-12)
    lsc = [s["lsc"] for s in summary["sharing"]["stages"]]
    return wall, summary["solver"]["stats"]["wall_time_s"], data[keep, 0], data[keep][:, cols], lsc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--window", default="0.2:0.3", help="T0:T1 [s] (default 0.2:0.3; 0.2:3.729412 is one full period)")
    ap.add_argument("--rtol", type=float, default=1e-3)
    ap.add_argument("--atol", type=float, default=1e-6)
    ap.add_argument("--methods", default="RK45,Radau")
    ap.add_argument("--set", action="append", default=[], help="model override passed to epicyclic")
    args = ap.parse_args()
    extra = [x for s in args.set for x in ("--set", s)]
    t0, t1 = (float(x) for x in args.window.split(":"))
    with tempfile.TemporaryDirectory() as workdir:
        sysd = System(load(args.binary, workdir, extra))
        results = {}
        for method in ("hht", "dopri5"):
            results[method] = run_epicyclic(args.binary, workdir, method, (t0, t1), (args.rtol, args.atol), extra)
        t_eval = results["hht"][2]
        y0 = sysd.initial()
        print(f"window [{t0}, {t1}] s, rtol {args.rtol}, atol {args.atol}, {len(t_eval)} output samples")
        print(f"{'solver':<24}{'wall [s]':>12}{'stage-1 LSC':>14}{'stage-2 LSC':>14}{'max |ΔF| vs HHT [N]':>22}")
        ref_forces = results["hht"][3]
        for name in ("hht", "dopri5"):
            wall, inner, _, forces, lsc = results[name]
            diff = float(np.abs(forces - ref_forces).max())
            print(f"{'epicyclic ' + name:<24}{inner:>12.3f}{lsc[0]:>14.7f}{lsc[1]:>14.7f}{diff:>22.4g}")
        base = results["dopri5"][1]
        for m in args.methods.split(","):
            t = time.perf_counter()
            sol = solve_ivp(sysd.rhs, (0.0, t1), y0, method=m, t_eval=t_eval, rtol=args.rtol, atol=args.atol)
            wall = time.perf_counter() - t
            if not sol.success:
                print(f"scipy {m}: failed: {sol.message}")
                continue
            forces = np.array([sysd.forces(t, y) for t, y in zip(sol.t, sol.y.T)])
            lsc = stage_lsc(sysd.stages, forces)
            diff = float(np.abs(forces - ref_forces).max())
            print(f"{'scipy ' + m:<24}{wall:>12.3f}{lsc[0]:>14.7f}{lsc[1]:>14.7f}{diff:>22.4g}"
                  f"   ({sol.nfev} RHS; {wall / base:.3g}× epicyclic dopri5, {wall / results['hht'][1]:.3g}× epicyclic HHT)")


if __name__ == "__main__":
    sys.exit(main())
