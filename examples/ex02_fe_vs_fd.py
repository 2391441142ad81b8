"""Finite elements vs finite differences vs a Fourier–Galerkin reference (the seed paper's Fig. 3).

A test beam with the Table I contact wire (rhoA = 1.068 kg/m, EI = 150 N m^2, T = 15 kN), pinned at
both ends of L = 26 m, is hit by a step force of 10 N at x0 = 13 m. Its displacement at t = 50 ms
(the waves have run about 6 m either way) is computed with

- the Hermite finite elements of catenary-core (20 and 200 elements, consistent mass),
- second-order central finite differences (20 and 200 points; also 40 and 400, the FE's DOF counts),
- a Fourier–Galerkin reference: the exact modal solution with 2000 sine modes, exact in time,

FE and FD integrated with the same average-acceleration Newmark at dt = 10 us, far below both
spatial errors. Printed: each solution's error against the reference (RMS over the beam, relative
to the reference's peak) and the 1-norm condition numbers of the Newmark effective matrix
`M + beta dt^2 K` at the paper's dt = 2.5 ms (the matrix solved every step) and of K.

    python examples/ex02_fe_vs_fd.py            # writes docs/figures/fe_vs_fd.png
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import scipy.linalg as sl

from catenary_rt.element import beam_element_matrices

FIGURES = Path(__file__).resolve().parent.parent / "docs" / "figures"
RHO_A, EI, T = 1.068, 150.0, 15e3  # Table I contact wire
LENGTH, X0, FORCE, T_EVAL = 26.0, 13.0, 10.0, 0.05
DT_SIM = 1e-5
DT_PAPER = 1.0 / 400.0


def reference(x: np.ndarray, modes: int = 2000) -> np.ndarray:
    """Modal solution, pinned-pinned: w = sum phi_k(x) phi_k(x0) F (1 - cos w_k t) / w_k^2."""
    k = np.arange(1, modes + 1)
    kappa = k * np.pi / LENGTH
    omega = np.sqrt((EI * kappa**4 + T * kappa**2) / RHO_A)
    # Mass-normalised modes phi_k = sqrt(2 / (rhoA L)) sin(kappa x).
    amp = (2.0 / (RHO_A * LENGTH)) * np.sin(kappa * X0) * FORCE * (1.0 - np.cos(omega * T_EVAL)) / omega**2
    return np.sin(np.outer(x, kappa)) @ amp


def newmark(m: np.ndarray, k: np.ndarray, f: np.ndarray, dt: float, t_end: float) -> np.ndarray:
    """Average-acceleration Newmark from rest under the constant load f; returns u(t_end)."""
    n = len(f)
    u, v = np.zeros(n), np.zeros(n)
    a = np.linalg.solve(m, f)
    lu = sl.lu_factor(m + 0.25 * dt * dt * k)
    for _ in range(int(round(t_end / dt))):
        u_pred = u + dt * v + 0.25 * dt * dt * a
        v_pred = v + 0.5 * dt * a
        a = sl.lu_solve(lu, f - k @ u_pred)
        u = u_pred + 0.25 * dt * dt * a
        v = v_pred + 0.5 * dt * a
    return u


def finite_elements(elements: int):
    """Assembled M, K (pinned w at both ends removed), load vector, and w at nodes from q."""
    h = LENGTH / elements
    me, ke = beam_element_matrices(RHO_A, EI, T, h)
    n = 2 * (elements + 1)
    m, k = np.zeros((n, n)), np.zeros((n, n))
    for e in range(elements):
        d = slice(2 * e, 2 * e + 4)
        m[d, d] += me
        k[d, d] += ke
    node = int(round(X0 / h))  # x0 is a node for the element counts used
    f = np.zeros(n)
    f[2 * node] = FORCE
    free = [i for i in range(n) if i not in (0, n - 2)]
    return m[np.ix_(free, free)], k[np.ix_(free, free)], f[free], free, n


def fe_solution(elements: int):
    m, k, f, free, n = finite_elements(elements)
    q = np.zeros(n)
    q[free] = newmark(m, k, f, DT_SIM, T_EVAL)
    x = np.linspace(0.0, LENGTH, elements + 1)
    return x, q[0::2], m, k


def fd_matrices(points: int):
    """Interior points of a pinned-pinned beam (w = w'' = 0 at the ends: odd ghost points)."""
    dx = LENGTH / (points + 1)
    n = points
    d2 = (np.diag(-2.0 * np.ones(n)) + np.diag(np.ones(n - 1), 1) + np.diag(np.ones(n - 1), -1)) / dx**2
    d4 = d2 @ d2  # with w = 0 and w'' = 0 at the ends, D4 = D2 D2 is the standard 5-point stencil
    k = EI * d4 - T * d2
    m = RHO_A * np.eye(n)
    f = np.zeros(n)
    x = dx * np.arange(1, n + 1)
    i = int(np.argmin(abs(x - X0)))
    f[i] = FORCE / dx  # point force as a load density on the cell
    return x, m, k, f


def fd_solution(points: int):
    x, m, k, f = fd_matrices(points)
    w = newmark(m, k, f, DT_SIM, T_EVAL)
    return np.concatenate([[0.0], x, [LENGTH]]), np.concatenate([[0.0], w, [0.0]]), m, k


def error(x: np.ndarray, w: np.ndarray, fine: np.ndarray, w_ref: np.ndarray) -> float:
    """RMS difference over the beam (interpolated onto the fine grid), relative to the peak."""
    return float(np.sqrt(np.mean((np.interp(fine, x, w) - w_ref) ** 2)) / np.max(abs(w_ref)))


def condition(m: np.ndarray, k: np.ndarray) -> tuple[float, float]:
    effective = m + 0.25 * DT_PAPER**2 * k
    return float(np.linalg.cond(effective, 1)), float(np.linalg.cond(k, 1))


def main(quick: bool = False, plot: bool = True, figure_dir: Path = FIGURES) -> dict:
    fine = np.linspace(0.0, LENGTH, 2601)
    w_ref = reference(fine)
    rows = {}
    curves = {}
    for label, solve, size in [
        ("FE 20 elements", fe_solution, 20),
        ("FE 200 elements", fe_solution, 200),
        ("FD 20 points", fd_solution, 20),
        ("FD 200 points", fd_solution, 200),
        ("FD 40 points (DOF of FE 20)", fd_solution, 40),
        ("FD 400 points (DOF of FE 200)", fd_solution, 400),
    ]:
        x, w, m, k = solve(size)
        c_eff, c_k = condition(m, k)
        rows[label] = {"dof": m.shape[0], "error": error(x, w, fine, w_ref), "cond_effective": c_eff, "cond_stiffness": c_k}
        curves[label] = (x, w)
    print("| solution | DOF | RMS error / peak | cond1(M + beta dt^2 K), dt = 2.5 ms | cond1(K) |")
    print("|---|---|---|---|---|")
    for label, r in rows.items():
        print(f"| {label} | {r['dof']} | {r['error']:.2e} | {r['cond_effective']:.3g} | {r['cond_stiffness']:.3g} |")
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.plot(fine, 1e3 * w_ref, "k", lw=2.2, label="Fourier-Galerkin (2000 modes)")
        for label in ["FE 200 elements", "FD 200 points", "FE 20 elements", "FD 20 points"]:
            x, w = curves[label]
            ax.plot(x, 1e3 * w, "-" if label.startswith("FE") else "--", marker="." if "20 " in label else None, label=label)
        ax.set_xlim(7.0, 19.0)
        ax.set_xlabel("position (m)")
        ax.set_ylabel("displacement (mm)")
        ax.set_title(f"Tensioned test beam, {FORCE:g} N step at {X0:g} m, t = {1e3 * T_EVAL:g} ms")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        Path(figure_dir).mkdir(parents=True, exist_ok=True)
        fig.savefig(Path(figure_dir) / "fe_vs_fd.png", dpi=120)
        plt.close(fig)
    return rows


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the same study (it takes seconds)")
    parser.add_argument("--figures", type=Path, default=FIGURES, help="folder for the figure (default: docs/figures)")
    args = parser.parse_args()
    main(quick=args.quick, figure_dir=args.figures)
