#!/usr/bin/env python3
"""Compressible 1D (wall-normal) reference for mlsale's start-up Couette and Poiseuille cases.

The flow between the walls y = 0 and y = H = 1 is periodic in x and starts x-independent, so it
stays a function of (y, t) only. This script integrates the full compressible Navier-Stokes
equations of mlsale for that reduced problem, with no low-Mach or incompressible approximation,
so its velocity contains the wall-normal component v that the viscous heating drives and that the
incompressible Fourier series (what mlsale's drivers compare against) leaves out.

Model (as mlsale implements it; see README.md for the source references)
  unknowns      U = (rho, rho u, rho v, rho E),  E = e + (u^2 + v^2)/2
  gas           p = (gamma - 1) rho e,  T = e / c_v,  c_v = R/(gamma - 1),  R = 1,  gamma = 1.4
  stress        tau = mu (grad u + grad u^T) + (mu_v - 2/3 mu) (div u) I,  mu_v = bulk_ratio mu
                (Stokes: bulk_ratio = 0), so tau_xy = mu u_y, tau_yy = (4/3 mu + mu_v) v_y
  heat flux     q = -k T_y,  k = mu c_p / Pr,  c_p = gamma R/(gamma - 1);  mu = 1/re constant
  equations     rho_t + (rho v)_y = 0
                (rho u)_t + (rho u v - tau_xy)_y = rho f
                (rho v)_t + (rho v^2 + p - tau_yy)_y = 0
                (rho E)_t + ((rho E + p) v - u tau_xy - v tau_yy - k T_y)_y = rho f u
  walls         no slip: u = 0 at y = 0; u = U_top at y = 1 (Couette: 1, Poiseuille: 0); v = 0;
                adiabatic (k T_y = 0) unless --wall-temperature > 0 (then T = T_w); the wall does
                the work u_wall tau_xy on the fluid (the energy flux through the wall)
  initial       rho = 1, u = v = 0, p = p0 = 1/(gamma Mach^2)
  force         Couette f = 0; Poiseuille f = 8 nu (steady incompressible centreline speed 1)

Discretisation: second-order finite volumes on n uniform cells (cell averages at the centres),
central inviscid fluxes (the cell Peclet number c dx / nu is << 1 here, so the physical
viscosity and conduction damp the grid scale), two-point viscous gradients at interior faces,
second-order one-sided gradients (-8 w_wall + 9 w_0 - w_1)/(3 dx) at the walls and a quadratic
extrapolation of the wall pressure. Time: method of lines with scipy's variable-order implicit BDF
(orders 1-5) with the exact (complex-step) sparse Jacobian, at tight rtol/atol; `--verify` measures the error of
both (grid halving and a tolerance reduction).

Usage
  reference.py --case couette --mach 0.1 --t-diffusion 0.1            # profile summary
  reference.py --case couette --mach 0.1 --t-diffusion 0.1 --verify   # self-convergence
  reference.py --compare /tmp/run/couette.h5                          # vs an mlsale run
With --compare the case, Mach, re, Prandtl, wall temperature and final time come from the file
(its `parameters` attribute and the last snapshot's time) unless given, and must agree if given.
Relative errors are volume-weighted L2 norms over mlsale's particles divided by the L2 norm of
the series velocity there (mlsale's `velocity_rel_l2` measure), split into u and v parts.
"""
import argparse
import dataclasses
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.sparse import csc_matrix

GAMMA = 1.4
R_GAS = 1.0


@dataclasses.dataclass(frozen=True)
class Model:
    case: str  # "couette" or "poiseuille"
    mach: float
    re: float
    prandtl: float
    wall_temperature: float = 0.0  # <= 0: adiabatic walls
    bulk_ratio: float = 0.0
    gamma: float = GAMMA
    R: float = R_GAS

    @property
    def mu(self):
        return 1.0 / self.re

    @property
    def cv(self):
        return self.R / (self.gamma - 1.0)

    @property
    def cp(self):
        return self.gamma * self.cv

    @property
    def k(self):
        return self.mu * self.cp / self.prandtl

    @property
    def p0(self):
        return 1.0 / (self.gamma * self.mach**2)

    @property
    def force(self):
        return 8.0 * self.mu if self.case == "poiseuille" else 0.0

    @property
    def u_top(self):
        return 1.0 if self.case == "couette" else 0.0


def primitives(U, m):
    """(rho, u, v, p, T) from conserved values U[0..3] (any trailing shape)."""
    rho = U[0]
    u = U[1] / rho
    v = U[2] / rho
    e = U[3] / rho - 0.5 * (u * u + v * v)
    return rho, u, v, (m.gamma - 1.0) * rho * e, e / m.cv


def rhs(t, y, m, n):
    """d/dt of the cell averages, y flattened cell-major (4 values per cell).

    Vectorised: y may have shape (4 n,) or (4 n, k) (k states at once, for the Jacobian)."""
    U = y.reshape((n, 4) + y.shape[1:]).swapaxes(0, 1)  # (4, n[, k])
    dx = 1.0 / n
    rho, u, v, p, T = primitives(U, m)
    mu, k, lam = m.mu, m.k, (4.0 / 3.0 + m.bulk_ratio) * m.mu

    # Interior faces i+1/2, i = 0..n-2: central inviscid flux minus the viscous flux.
    G = np.empty((4, n + 1) + y.shape[1:], dtype=y.dtype)
    mv = U[2] * v
    uf, vf = 0.5 * (u[1:] + u[:-1]), 0.5 * (v[1:] + v[:-1])
    txy = mu * (u[1:] - u[:-1]) / dx
    tyy = lam * (v[1:] - v[:-1]) / dx
    G[0, 1:-1] = 0.5 * (U[2, 1:] + U[2, :-1])
    G[1, 1:-1] = 0.5 * (U[1, 1:] * v[1:] + U[1, :-1] * v[:-1]) - txy
    G[2, 1:-1] = 0.5 * (mv[1:] + p[1:] + mv[:-1] + p[:-1]) - tyy
    G[3, 1:-1] = (0.5 * ((U[3, 1:] + p[1:]) * v[1:] + (U[3, :-1] + p[:-1]) * v[:-1])
                  - uf * txy - vf * tyy - k * (T[1:] - T[:-1]) / dx)

    # Walls (v = 0): flux (0, -tau_xy, p - tau_yy, -u_w tau_xy - k T_y).
    iso = m.wall_temperature > 0
    for face, c0, c1, c2, sign, uw in ((0, 0, 1, 2, 1.0, 0.0), (n, -1, -2, -3, -1.0, m.u_top)):
        def dwall(w0, w1, ww):  # d/dy at the wall, second order: wall value and two cells
            return sign * (-8.0 * ww + 9.0 * w0 - w1) / (3.0 * dx)
        pw = (15.0 * p[c0] - 10.0 * p[c1] + 3.0 * p[c2]) / 8.0  # quadratic extrapolation
        txy_w = mu * dwall(u[c0], u[c1], uw)
        tyy_w = lam * dwall(v[c0], v[c1], 0.0)
        q_w = k * dwall(T[c0], T[c1], m.wall_temperature) if iso else 0.0
        G[0, face] = 0.0
        G[1, face] = -txy_w
        G[2, face] = pw - tyy_w
        G[3, face] = -uw * txy_w - q_w

    dU = -(G[:, 1:] - G[:, :-1]) / dx
    if m.force:
        dU[1] += rho * m.force
        dU[3] += rho * m.force * u
    return dU.swapaxes(0, 1).reshape(y.shape)


def jacobian_function(m, n):
    """Exact sparse Jacobian of rhs by the complex step, all columns at once in 20 groups.

    Each cell's rhs reads cells within two of it (the wall formulas reach two cells in), so
    columns whose cells agree modulo 5 touch disjoint rows and share one complex perturbation.
    (scipy's own finite-difference Jacobian is too inaccurate here: BDF's Newton then fails
    and the step collapses to ~1e-6.)"""
    reach, groups = 2, 5 * 4
    rows, cols = [], []
    for i in range(n):
        lo, hi = max(0, i - reach), min(n, i + reach + 1)
        for a in range(4):
            for c in range(4 * lo, 4 * hi):
                rows.append(4 * i + a)
                cols.append(c)
    rows, cols = np.array(rows), np.array(cols)
    group = np.arange(4 * n) % groups
    h = 1e-30

    def jac(t, y, *_):  # solve_ivp passes its args on to jac as well
        Y = np.repeat(y[:, None].astype(complex), groups, axis=1)
        Y[np.arange(4 * n), group] += 1j * h
        dF = rhs(t, Y, m, n).imag / h
        return csc_matrix((dF[rows, group[cols]], (rows, cols)), shape=(4 * n, 4 * n))

    return jac


@dataclasses.dataclass
class Solution:
    y: np.ndarray  # cell centres
    rho: np.ndarray
    u: np.ndarray
    v: np.ndarray
    p: np.ndarray
    T: np.ndarray
    model: Model
    nfev: int
    seconds: float

    def velocity_at(self, yq):
        """(u, v) at the points yq: cubic spline through the wall values and the cell centres.

        The cell averages stand for the centre values (difference O(dx^2), same as the scheme)."""
        ys = np.concatenate(([0.0], self.y, [1.0]))
        su = CubicSpline(ys, np.concatenate(([0.0], self.u, [self.model.u_top])))
        sv = CubicSpline(ys, np.concatenate(([0.0], self.v, [0.0])))
        return su(yq), sv(yq)

    def scalar_at(self, name, yq):
        return CubicSpline(self.y, getattr(self, name))(yq)


def solve(m, n, t_end, rtol=1e-10, method="BDF"):
    """Integrate from rest to t_end on n cells."""
    U0 = np.zeros((4, n))
    U0[0] = 1.0
    U0[3] = m.p0 / (m.gamma - 1.0)
    # absolute tolerances per variable: velocity-level 1e-12, energy scaled with its size
    atol = np.tile([1e-12, 1e-12, 1e-12, 1e-12 * U0[3, 0]], n)
    t0 = time.perf_counter()
    r = solve_ivp(rhs, (0.0, t_end), U0.T.ravel(), method=method, args=(m, n), rtol=rtol,
                  atol=atol, jac=jacobian_function(m, n), t_eval=[t_end])
    if not r.success:
        raise RuntimeError(f"reference: integrator failed: {r.message}")
    U = r.y[:, -1].reshape(n, 4).T
    rho, u, v, p, T = primitives(U, m)
    return Solution((np.arange(n) + 0.5) / n, rho, u, v, p, T, m, r.nfev,
                    time.perf_counter() - t0)


def series_velocity(case, y, t, nu):
    """Incompressible Fourier series u(y, t) of the drivers (v = 0)."""
    y = np.asarray(y, dtype=float)
    if case == "couette":
        u = y.copy()
        for j in range(1, 400):
            e = math.exp(-j * j * math.pi**2 * nu * t)
            if e < 1e-17:
                break
            u += 2 * (-1) ** j / (j * math.pi) * np.sin(j * math.pi * y) * e
        return u
    f = 8 * nu
    u = f / (2 * nu) * y * (1 - y)
    for j in range(1, 800, 2):
        e = math.exp(-j * j * math.pi**2 * nu * t)
        if e < 1e-17:
            break
        u -= 4 * f / (nu * (math.pi * j) ** 3) * np.sin(j * math.pi * y) * e
    return u


def rel_errors(du, dv, w, norm):
    """(u part, v part, total) of the volume-weighted relative L2 difference."""
    eu = math.sqrt(np.sum(w * du * du) / norm)
    ev = math.sqrt(np.sum(w * dv * dv) / norm)
    return eu, ev, math.hypot(eu, ev)


def read_mlsale(path):
    import h5py

    with h5py.File(path, "r") as f:
        snaps = f["snapshots"]
        s = snaps[sorted(snaps.keys())[-1]]
        out = {key: s[key][()] for key in ("position", "velocity", "exact_velocity", "volume",
                                           "density", "pressure", "temperature")}
        out["time"] = float(s.attrs["time"])
        out["case"] = f.attrs["case"].decode() if isinstance(f.attrs["case"], bytes) \
            else str(f.attrs["case"])
        params = {}
        section = ""
        text = f.attrs["parameters"]
        text = text.decode() if isinstance(text, bytes) else str(text)
        for line in text.splitlines():
            line = line.strip()
            if line.startswith("["):
                section = line.strip("[]") + "."
            elif "=" in line:
                key, val = (x.strip() for x in line.split("=", 1))
                params[section + key] = val.strip("'\"")
        out["parameters"] = params
    return out


def resolve_model(args, data=None):
    """Model and final time from the options, completed (and checked) from an mlsale file."""
    def pick(opt, key, conv):
        given = getattr(args, opt)
        if data is None:
            return given
        have = conv(data["parameters"][key]) if key else data["case"]
        if given is not None and (given != have if isinstance(have, str)
                                  else not math.isclose(given, have, rel_tol=1e-12)):
            sys.exit(f"reference: --{opt.replace('_', '-')} {given} disagrees with the file's "
                     f"{key or 'case'} = {have}")
        return have

    case = pick("case", None, str) or "couette"
    mach = pick("mach", "mach", float)
    re = pick("re", "re", float)
    pr = pick("prandtl", "prandtl", float)
    tw = pick("wall_temperature", "wall_temperature", float)
    m = Model(case=case, mach=mach if mach is not None else 0.1, re=re if re is not None else 1.0,
              prandtl=pr if pr is not None else 0.72, wall_temperature=tw or 0.0)
    if data is not None:
        t_end = data["time"]
        if args.t_diffusion is not None and not math.isclose(args.t_diffusion * m.re, t_end):
            sys.exit(f"reference: --t-diffusion {args.t_diffusion} disagrees with the file's "
                     f"final time {t_end}")
    else:
        t_end = (args.t_diffusion if args.t_diffusion is not None else 0.1) * m.re  # H^2/nu
    return m, t_end


def uniform_measures(a, b, m, t_end, n_eval=2000):
    """Differences between two solutions on a uniform set of points, normalised like --compare."""
    yq = (np.arange(n_eval) + 0.5) / n_eval
    us = series_velocity(m.case, yq, t_end, m.mu)
    ua, va = a.velocity_at(yq)
    ub, vb = b.velocity_at(yq)
    w = np.full(n_eval, 1.0 / n_eval)
    return rel_errors(ua - ub, va - vb, w, np.sum(w * us * us))


def fmt(e):
    return "u {:.3e}  v {:.3e}  total {:.3e}".format(*e)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__[__doc__.index("Usage"):])
    ap.add_argument("--case", choices=("couette", "poiseuille"), default=None)
    ap.add_argument("--mach", type=float, default=None, help="Mach number (default 0.1)")
    ap.add_argument("--re", type=float, default=None, help="Reynolds number, mu = 1/re (1)")
    ap.add_argument("--prandtl", type=float, default=None, help="Prandtl number (0.72)")
    ap.add_argument("--wall-temperature", type=float, default=None,
                    help="isothermal walls at this T if > 0 (default adiabatic)")
    ap.add_argument("--t-diffusion", type=float, default=None,
                    help="final time in diffusion times H^2/nu (default 0.1)")
    ap.add_argument("--cells", type=int, default=800, help="finite volumes across (800)")
    ap.add_argument("--rtol", type=float, default=1e-10, help="integrator rtol (1e-10)")
    ap.add_argument("--method", default="BDF", help="scipy solve_ivp method (BDF)")
    ap.add_argument("--compare", metavar="FILE.h5", help="mlsale output to compare against")
    ap.add_argument("--verify", action="store_true",
                    help="self-convergence: also solve with cells/2 and with rtol*100")
    ap.add_argument("--check", type=float, metavar="TOL",
                    help="with --compare: exit 1 unless mlsale vs reference (total) <= TOL")
    ap.add_argument("--table-row", action="store_true",
                    help="with --compare: also print one machine-readable line (ROW ...)")
    args = ap.parse_args()

    data = read_mlsale(args.compare) if args.compare else None
    m, t_end = resolve_model(args, data)
    print(f"model: case={m.case} mach={m.mach} re={m.re} Pr={m.prandtl} "
          f"wall_T={'adiabatic' if m.wall_temperature <= 0 else m.wall_temperature} "
          f"bulk_ratio={m.bulk_ratio} p0={m.p0:.6g} k={m.k:.6g} t_end={t_end:.6g}")
    ref = solve(m, args.cells, t_end, args.rtol, args.method)
    print(f"reference: {args.cells} cells, rtol {args.rtol:g}, {ref.nfev} RHS, "
          f"{ref.seconds:.1f} s; max|v| = {np.max(np.abs(ref.v)):.4e}, "
          f"rho in [{ref.rho.min():.6f}, {ref.rho.max():.6f}], "
          f"p - p0 in [{ref.p.min() - m.p0:.5f}, {ref.p.max() - m.p0:.5f}], "
          f"T/T0 - 1 in [{ref.T.min() / (m.p0 / m.R) - 1:.3e}, {ref.T.max() / (m.p0 / m.R) - 1:.3e}]")
    us = series_velocity(m.case, ref.y, t_end, m.mu)
    print(f"reference max|u - u_series| = {np.max(np.abs(ref.u - us)):.4e}")

    if args.verify:
        coarse = solve(m, args.cells // 2, t_end, args.rtol, args.method)
        loose = solve(m, args.cells, t_end, args.rtol * 100, args.method)
        print(f"self-convergence (relative to ||u_series||, {args.cells} cells, rtol {args.rtol:g}):")
        print(f"  grid  {args.cells // 2} vs {args.cells} cells: "
              + fmt(uniform_measures(coarse, ref, m, t_end))
              + "   (error of the fine grid ~ 1/3 of this at second order)")
        print(f"  time  rtol {args.rtol * 100:g} vs {args.rtol:g}:  "
              + fmt(uniform_measures(loose, ref, m, t_end)))
        print(f"  max|v| {args.cells // 2} cells {np.max(np.abs(coarse.v)):.6e}, "
              f"{args.cells} cells {np.max(np.abs(ref.v)):.6e}")

    if data is not None:
        yq = data["position"][:, 1]
        w = data["volume"]
        um, vm = data["velocity"][:, 0], data["velocity"][:, 1]
        use = series_velocity(m.case, yq, t_end, m.mu)
        drift = np.max(np.abs(use - data["exact_velocity"][:, 0]))
        if drift > 1e-10:
            print(f"warning: series here and mlsale's exact_velocity differ by {drift:.2e}")
        norm = np.sum(w * use * use)
        ur, vr = ref.velocity_at(yq)
        e_ms = rel_errors(um - use, vm, w, norm)
        e_mr = rel_errors(um - ur, vm - vr, w, norm)
        e_sr = rel_errors(use - ur, -vr, w, norm)
        print(f"comparison with {args.compare} (t = {t_end:g}, {len(yq)} particles):")
        print("  mlsale vs series:     " + fmt(e_ms))
        print("  mlsale vs reference:  " + fmt(e_mr))
        print("  series vs reference:  " + fmt(e_sr))
        rho_r, p_r = ref.scalar_at("rho", yq), ref.scalar_at("p", yq)
        print(f"  max|v|: mlsale {np.max(np.abs(vm)):.4e}, reference {np.max(np.abs(vr)):.4e}; "
              f"rho-1 L2: mlsale {math.sqrt(np.sum(w * (data['density'] - 1) ** 2) / w.sum()):.3e}"
              f", ref {math.sqrt(np.sum(w * (rho_r - 1) ** 2) / w.sum()):.3e}, diff "
              f"{math.sqrt(np.sum(w * (data['density'] - rho_r) ** 2) / w.sum()):.3e}; "
              f"mean p-p0: mlsale {np.sum(w * data['pressure']) / w.sum() - m.p0:.4e}, "
              f"ref {np.sum(w * p_r) / w.sum() - m.p0:.4e}")
        if args.table_row:
            print("ROW " + " ".join(f"{x:.4e}" for x in (*e_ms, *e_mr, *e_sr)))
        if args.check is not None:
            ok = e_mr[2] <= args.check
            print(f"check: mlsale vs reference {e_mr[2]:.4e} {'<=' if ok else '>'} {args.check:g}")
            if not ok:
                sys.exit(1)
    else:
        sel = np.linspace(0, args.cells - 1, 11).astype(int)
        print("   y         u            u_series     v")
        for i in sel:
            print(f"  {ref.y[i]:.4f}  {ref.u[i]: .6e}  {us[i]: .6e}  {ref.v[i]: .6e}")


if __name__ == "__main__":
    main()
