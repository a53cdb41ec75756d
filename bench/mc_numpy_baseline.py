"""Side-by-side baseline of `epicyclic mc`: the same Monte Carlo pipeline in numpy, vectorised
over samples (MONTECARLO.md §2.3-§2.4 and §5.1), timed on one core against the Rust path.

Pipeline per chunk of samples, as in Rust:
  1. Philox4x32-10 draws addressed by (seed, sample, source id, stream 0), uniforms with 53 bits;
  2. unit draws of each source's law, scaled by its bound;
  3. coefficients c = c_bar + T x (one GEMM over the chunk) from the exported influence map;
  4. every mesh force on the grid theta_l = 2 pi l / n_t, ratios R_i = N F_i / S;
  5. the certified band h^2/8 B_2 per star, safeguarded Newton on R' from every candidate, for the
     maximum and the minimum of every star; the stage LSC is the largest refined maximum.
The influence map itself comes from `epicyclic mc --export-map` (its precompute is < 1 ms).
The script checks that numpy's stage LSCs equal the Rust records before it reports timings.
"""

import argparse
import csv
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

M0, M1, W0, W1 = 0xD2511F53, 0xCD9E8D57, 0x9E3779B9, 0xBB67AE85
MASK = np.uint64(0xFFFFFFFF)


def philox(key0, key1, c0, c1, c2, c3):
    c0, c1, c2, c3 = (np.asarray(v, dtype=np.uint64) for v in (c0, c1, c2, c3))
    k0, k1 = np.uint64(key0), np.uint64(key1)
    for r in range(10):
        if r:
            k0 = (k0 + np.uint64(W0)) & MASK
            k1 = (k1 + np.uint64(W1)) & MASK
        p0 = np.uint64(M0) * c0
        p1 = np.uint64(M1) * c2
        hi0, lo0 = p0 >> np.uint64(32), p0 & MASK
        hi1, lo1 = p1 >> np.uint64(32), p1 & MASK
        c0, c1, c2, c3 = hi1 ^ c1 ^ k0, lo1, hi0 ^ c3 ^ k1, lo0
    return c0, c1, c2, c3


def unit(hi, lo):
    return ((hi >> np.uint64(5)) * np.uint64(1 << 26) + (lo >> np.uint64(6))).astype(np.float64) / 2.0**53


def draws(columns, seed, samples):
    """(S, inputs) real inputs x = (X_j, Y_j) per column."""
    s = np.asarray(samples, dtype=np.uint64)
    lo, hi = s & MASK, s >> np.uint64(32)
    out = np.empty((len(s), 2 * len(columns)))
    for j, col in enumerate(columns):
        src = col["source"]
        w = philox(seed & 0xFFFFFFFF, seed >> 32, lo, hi, np.uint64(src["draw_id"]), np.uint64(0))
        u1, u2 = unit(w[0], w[1]), unit(w[2], w[3])
        dist, vector = src["dist"], src["kind"] in ("Eccentricity", "Runout", "Installation")
        name = dist if isinstance(dist, str) else next(iter(dist))
        if vector:
            r = {"UniformDisc": np.sqrt(u1), "Fixed": np.ones_like(u1), "UniformRadius": u1}[name]
            phi = 2 * np.pi * u2
            x, y = r * np.cos(phi), r * np.sin(phi)
        else:
            x = {"Uniform": 2 * u1 - 1, "Fixed": np.ones_like(u1)}[name]
            y = np.zeros_like(x)
        out[:, 2 * j], out[:, 2 * j + 1] = src["bound_m"] * x, src["bound_m"] * y
    return out


class Map:
    def __init__(self, d):
        self.fbar = np.array(d["mean_force_n"])
        self.harm = np.array(d["harmonics"], dtype=float)
        self.nc = 1 + 2 * len(self.harm)
        self.stages = [s["meshes"] for s in d["stages"]]
        self.columns = d["columns"]
        nm = len(self.fbar)
        # T: (meshes*nc) x inputs, column X_j takes H, Y_j takes iH (conjugated for n < 0)
        T = np.zeros((nm * self.nc, 2 * len(self.columns)))
        for j, col in enumerate(self.columns):
            H = np.array([a + 1j * b for a, b in col["influence"]])
            conj = -1.0 if col["harmonic"] < 0 else 1.0
            for ci, z in ((2 * j, H), (2 * j + 1, 1j * H)):
                for m in range(nm):
                    if col["slot"] == 0:
                        T[m * self.nc, ci] += z[m].real
                    else:
                        b = m * self.nc + 2 * col["slot"] - 1
                        T[b, ci] += z[m].real
                        T[b + 1, ci] += conj * z[m].imag
        self.T = T
        self.cbar = np.zeros(nm * self.nc)
        self.cbar[:: self.nc] = self.fbar
        nmax = int(self.harm.max()) if len(self.harm) else 0
        self.nt = max(32, 1 << (8 * nmax - 1).bit_length()) if nmax else 32
        th = 2 * np.pi * np.arange(self.nt) / self.nt
        B = [np.ones(self.nt)]
        for n in self.harm:
            B += [np.cos(n * th), -np.sin(n * th)]
        self.basis = np.array(B)  # nc x nt


def trig(c, harm, th):
    """f, f', f'' of coefficient rows c (..., nc) at th (...)."""
    f = c[..., 0].copy()
    d1 = np.zeros_like(f)
    d2 = np.zeros_like(f)
    for h, n in enumerate(harm):
        a, b = c[..., 1 + 2 * h], c[..., 2 + 2 * h]
        co, si = np.cos(n * th), np.sin(n * th)
        v = a * co - b * si
        f += v
        d1 -= n * (a * si + b * co)
        d2 -= n * n * v
    return f, d1, d2


def sums(c, harm):
    m = np.hypot(c[..., 1::2], c[..., 2::2])
    return np.abs(c[..., 0]) + m.sum(-1), (m * harm).sum(-1), (m * harm**2).sum(-1)


def stage_extrema(mp, c, k):
    """Certified max and min of R_i per sample for stage k: (S,) each."""
    meshes = mp.stages[k]
    n = float(len(meshes))
    cf = c[:, meshes, :]  # S x N x nc
    cs = cf.sum(1)  # S x nc
    F = cf @ mp.basis  # S x N x nt
    Sg = F.sum(1)  # S x nt
    R = n * F / Sg[:, None, :]
    h = 2 * np.pi / mp.nt
    a0, a1, a2 = sums(cf, mp.harm)
    s0, s1, s2 = sums(cs, mp.harm)
    smin = cs[:, 0] - (s0 - np.abs(cs[:, 0]))
    smin = smin[:, None]
    B2 = n / smin * (a2 + 2 * a1 * s1[:, None] / smin + a0 * s2[:, None] / smin + 2 * a0 * s1[:, None] ** 2 / smin**2)
    band = h * h / 8 * B2  # S x N
    out = []
    for sign in (1.0, -1.0):
        V = sign * R
        g = V.max(-1)
        best = g.max(-1)
        si, st, sl = np.nonzero(V >= (g - band)[..., None])
        th = sl * h
        lo, hi = th - h, th + h
        fc, sc = cf[si, st], cs[si]
        val = np.full(len(th), -np.inf)
        theta = th.copy()
        active = np.ones(len(th), bool)
        for _ in range(12):
            f, f1, f2 = trig(fc, mp.harm, theta)
            s, s1_, s2_ = trig(sc, mp.harm, theta)
            num = f1 * s - f * s1_
            r = sign * n * f / s
            r1 = sign * n * num / s**2
            r2 = sign * n * ((f2 * s - f * s2_) / s**2 - 2 * s1_ * num / s**3)
            val = np.where(active, np.maximum(val, r), val)
            lo = np.where(active & (r1 > 0), theta, lo)
            hi = np.where(active & (r1 <= 0), theta, hi)
            newton = theta - r1 / np.where(r2 != 0, r2, 1.0)
            ok = (r2 < 0) & (newton >= lo) & (newton <= hi)
            nxt = np.where(ok, newton, 0.5 * (lo + hi))
            step = nxt - theta
            theta = np.where(active, nxt, theta)
            active &= np.abs(step) > 4 * np.finfo(float).eps * (1 + np.abs(theta))
        f, _, _ = trig(fc, mp.harm, theta)
        s, _, _ = trig(sc, mp.harm, theta)
        val = np.maximum(val, sign * n * f / s)
        np.maximum.at(best, si, val)
        out.append(sign * best)
    return out


def pipeline(mp, seed, start, count):
    x = draws(mp.columns, seed, np.arange(start, start + count))
    c = (mp.cbar + x @ mp.T.T).reshape(count, len(mp.fbar), mp.nc)
    return [stage_extrema(mp, c, k)[0] for k in range(len(mp.stages))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--tolerances", default="examples/tolerances-fixed-6um.toml")
    ap.add_argument("--samples", type=int, default=200_000)
    ap.add_argument("--chunk", type=int, default=8192)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--library-us", type=float, default=None,
                    help="the library path's us/sample (examples/mc_throughput), for the ratio")
    args = ap.parse_args()
    work = tempfile.mkdtemp(prefix="mc-bench-")
    mapfile = os.path.join(work, "map.json")
    out = os.path.join(work, "rust")
    cmd = [args.binary, "mc", "--tolerances", args.tolerances, "--seed", str(args.seed), "--threads", "1",
           "--samples", str(args.samples), "--format", "json", "--records", "csv", "--out", out, "--export-map", mapfile]
    t0 = time.perf_counter()
    res = subprocess.run(cmd, check=True, capture_output=True, text=True)
    rust_wall = time.perf_counter() - t0
    rust = json.loads(res.stdout)
    mp = Map(json.load(open(mapfile)))
    rows = []
    for f in sorted(glob.glob(os.path.join(out, "chunks", "*.csv"))):
        with open(f) as fh:
            rows += [float(r["lsc_stage1"]) for r in csv.DictReader(fh)]
    rust_lsc = np.array(rows)
    t0 = time.perf_counter()
    lsc = []
    for start in range(0, args.samples, args.chunk):
        lsc.append(pipeline(mp, args.seed, start, min(args.chunk, args.samples - start))[0])
    numpy_wall = time.perf_counter() - t0
    lsc = np.concatenate(lsc)
    diff = np.abs(lsc - rust_lsc).max()
    print(f"samples {args.samples}, one core each, tolerances {args.tolerances}")
    print(f"stage-1 LSC: numpy mean {lsc.mean():.6f}, rust mean {rust['stages'][0]['mean']:.6f}, max |numpy - rust| per sample {diff:.2e}")
    numpy_us = 1e6 * numpy_wall / args.samples
    print(f"(2) rust `epicyclic mc --threads 1` (whole command, incl. CSV records and summary): {rust_wall:.3f} s = {1e6 * rust_wall / args.samples:.2f} us/sample")
    print(f"(3) numpy pipeline (draws + GEMM + grid + band + Newton, chunks of {args.chunk}): {numpy_wall:.3f} s = {numpy_us:.2f} us/sample")
    if args.library_us:
        print(f"ratio numpy / (1) library path: {numpy_us / args.library_us:.1f}x")
    print(f"ratio numpy / (2) whole command: {numpy_wall / rust_wall:.1f}x")
    if diff > 1e-9:
        sys.exit("numpy and rust disagree: not the same pipeline")


if __name__ == "__main__":
    main()
