#!/usr/bin/python3
"""How much of a target mode's damping a static blend can add without spill-over, to first order.

  tools/spillover_cone.py --model M.mat [--modes 5.58,8.01,9.80] [--inputs 3]

For each target, with the MIDAAS start direction K (top right singular vector of [Re yB; Im yB])
and any admissible blend c = L C (L D = 0, L C V = 0, V the rigid-body subspace; |c| <= 1 in
the infinity norm over an orthonormal basis of the admissible rows), the feedback u = -K c x
moves every pole to first order by d(lambda_j) = -(y_j B K)(c x_j). A linear programme gives
  - the largest damping rate of the target over all admissible c ("free"), and
  - the same with no other structural mode's damping falling ("no spill"),
and the modes whose constraints bind. This is stricter than validation, which allows a loss
up to 1e-6 (the strict rule the safety envelope replaced): it is the cone of directions that lose nothing to first
order. A small ratio says a static rank-one gain can add little damping to that mode without
some other mode losing damping, whatever the K/L iteration finds.
A repeated pole (the actuator triple) is constrained through the sum of its copies' moves.
"""
import argparse

import numpy as np
import scipy.io
import scipy.linalg as la
from scipy.optimize import linprog


def damping_gradient(mu):
    """d zeta / d(Re mu, Im mu) as a complex number, zeta = -Re mu / |mu|."""
    a = abs(mu)
    return complex(-mu.imag**2 / a**3, mu.real * mu.imag / a**3)


def admissible_rows(A, C, D, rigid_radius, rank_tol=1e-10):
    """Orthonormal rows Q spanning the admissible blends c = L C (L D = 0, L C V = 0)."""
    _, U, dim = la.schur(A, output="real", sort=lambda x, y: abs(complex(x, y)) < rigid_radius)
    V = U[:, :dim]
    norms = np.sqrt((C**2).sum(1) + (D**2).sum(1))
    keep = norms > 0  # a sensor row of zeros sees nothing and blends nothing
    C, D, norms = C[keep], D[keep], norms[keep]
    scale = 1.0 / norms  # unit-free sensors
    Cs, Ds = scale[:, None] * C, scale[:, None] * D
    Un, s, _ = la.svd(np.hstack([Ds, Cs @ V]))
    Z = Un[:, (s > rank_tol * s[0]).sum():]
    _, s2, Vt = la.svd(Z.T @ Cs, full_matrices=False)
    return Vt[: (s2 > rank_tol * s2[0]).sum()]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--model", required=True, help=".mat with A, B, C, D")
    ap.add_argument("--modes", default="5.58,8.01,9.80", help="target frequencies in Hz")
    ap.add_argument("--inputs", type=int, default=3, help="leading inputs used for synthesis")
    ap.add_argument("--rigid-max-rad-s", type=float, default=2 * np.pi)
    ap.add_argument("--structural-max-hz", type=float, default=50.0)
    args = ap.parse_args()

    m = scipy.io.loadmat(args.model)
    missing = [k for k in "ABCD" if k not in m]
    if missing:
        raise SystemExit(f"{args.model}: missing variable(s) {', '.join(missing)}")
    A, C, D = m["A"], m["C"], m["D"]
    B = m["B"][:, : args.inputs]
    lam, X = la.eig(A)
    Y = la.inv(X)
    Q = admissible_rows(A, C, D[:, : args.inputs], args.rigid_max_rad_s)
    hz = np.abs(lam) / (2 * np.pi)
    structural = [j for j in range(len(lam))
                  if lam[j].imag > 0 and abs(lam[j]) >= args.rigid_max_rad_s
                  and hz[j] < args.structural_max_hz]
    # Copies of a repeated pole move as one cluster (their sum is what the LP constrains).
    clusters = []
    for j in structural:
        for cl in clusters:
            if abs(lam[j] - lam[cl[0]]) < 1e-6 * abs(lam[j]):
                cl.append(j)
                break
        else:
            clusters.append([j])
    print(f"{args.model}: {len(lam)} states, {len(structural)} structural pairs, "
          f"{Q.shape[0]} admissible blend directions")
    print(f"{'f [Hz]':>8} {'zeta':>7}  {'free':>9} {'no spill':>9} {'ratio':>7}  K; binding modes [Hz]")
    for f in (float(s) for s in args.modes.split(",")):
        k = min(structural, key=lambda j: abs(hz[j] - f))
        yB = Y[k] @ B
        K = la.svd(np.vstack([yB.real, yB.imag]))[2][0]
        rates = []
        for cl in clusters:
            q = -sum((Y[j] @ B @ K) * (Q @ X[:, j]) for j in cl)  # d(lambda) / dt, c = t Q
            g = damping_gradient(lam[cl[0]])
            rates.append(g.real * q.real + g.imag * q.imag)
        target = next(i for i, cl in enumerate(clusters) if k in cl)
        free = np.abs(rates[target]).sum()
        others = [i for i in range(len(clusters)) if i != target]
        rows = np.array([-rates[i] for i in others])
        norms = np.linalg.norm(rows, axis=1)
        norms[norms == 0] = 1.0
        lp = linprog(-rates[target], A_ub=rows / norms[:, None], b_ub=np.zeros(len(others)),
                     bounds=[(-1, 1)] * Q.shape[0], method="highs")
        if lp.status != 0:
            raise SystemExit(f"{f} Hz: linear programme failed: {lp.message}")
        binding = sorted(round(hz[clusters[others[i]][0]], 2)
                         for i in range(len(others)) if lp.ineqlin.marginals[i] < -1e-9 * free)
        zeta = -lam[k].real / abs(lam[k])
        print(f"{hz[k]:8.3f} {zeta:7.4f}  {free:9.3g} {-lp.fun:9.3g} {-lp.fun / free:7.1%}  "
              f"{np.round(K, 3)}; {binding}")


if __name__ == "__main__":
    main()
