"""Benchmark: the Bouc–Wen element and its Gaussian equivalent linearisation.

Table A — Wen's single-DOF Bouc–Wen oscillator under white noise
    ẍ + 2ζω0ẋ + ω0²(αx + (1 − α)z) = w, ω0 = 1 rad/s, ζ = 0.05, α = 0.1, A = 1,
    β = γ = 0.5, n = 1, E[w(t)w(t + τ)] = 0.02·δ(τ). Stationary linearisation
    (:func:`vbi.stationary_linearization`) against brute-force Monte Carlo
    (:func:`vbi.simulate_white_noise`, stochastic Heun, from rest, seed 0): N samples,
    statistics time-averaged over t ∈ [T0, T] and over samples, standard error from the
    spread of the independent per-sample averages. Three time steps show the scheme's
    step error is below the sampling error. The linearisation's error against MCS is the
    method's error (the literature: σx ≈ 0.2615 linearised, ≈ 0.272 simulated).

Table B — hysteresis loop energy per cycle, Δ = Δ0 sin ωt, stable loop (6 cycles)
    :meth:`vbi.BoucWen.integrate` against the closed-form stable loop (n = 1) and against
    ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-12, per half-cycle), and the
    trapezoidal ∮ f dΔ of the sampled force.

Table C — nonlinear crossings of the paper example: brute force against dimension-reduced
    The paper's conventional vehicle (20 m/s, Δt = 0.02 s, 50 elements, linear contact)
    with Bouc–Wen secondary suspensions (``vbi.BoucWen()``: α = 0.5, Δ_y = 7.5 mm, n = 1).
    Brute-force Monte Carlo (:func:`vbi.monte_carlo`: Newton in every step of the direct
    solver, batches of 250 and of 1000) and the explicit dimension-reduced Monte Carlo
    (:func:`vbi.reduced_monte_carlo`), N = 1000, seed 0, the same batch size — the same samples; the largest
    relative difference of their means and standard deviations over the crossing.

Table D — Gaussian equivalent linearisation on marching ETDM against Monte Carlo
    ``vbi.etdm(..., linearization="gaussian")`` for two nonlinearity levels (α = 0.5,
    Δ_y = 7.5 mm; α = 0.2, Δ_y = 3.75 mm), against the reduced Monte Carlo (N = 1000, the
    reference: equal to the brute force). Errors of the peak over time and of the r.m.s.
    over time of the std, for mid-span deflection, body acceleration and contact force
    (axle 1); the linear vehicle's error beside them; the Monte Carlo standard error of a
    std is about 1/√(2N) = 2.2 %.

Usage: python benchmarks/bench_nonlinear.py [--quick] [--markdown] [--out FILE]
"""

from __future__ import annotations

import time

import _benchutil as bu
import numpy as np
from scipy.integrate import solve_ivp

import vbi

ANALYSIS_SIGMA_X, ANALYSIS_SIGMA_V, PUBLISHED_MC_SIGMA_X = 0.2615, 0.2303, 0.272


def loop_reference(bw: vbi.BoucWen, D0: float, omega: float, cycles: int) -> float:
    """Energy of the last of ``cycles`` cycles of Δ = Δ0 sin ωt by solve_ivp (z and W = ∫f dΔ).

    Integrated piece by piece between the turning points of Δ (where ż has kinks), DOP853
    with rtol 1e-12.
    """
    T = 2 * np.pi / omega

    def rhs(t, y):
        d, v = D0 * np.sin(omega * t), D0 * omega * np.cos(omega * t)
        return [float(bw.rate(y[0], v)), float(bw.force(d, y[0]) * v)]

    turning = [T / 4 + k * T / 2 for k in range(2 * cycles) if T / 4 + k * T / 2 < cycles * T]
    bounds = sorted(set([0.0, (cycles - 1) * T, cycles * T] + turning))
    y, W_start = np.zeros(2), None
    for a, b in zip(bounds[:-1], bounds[1:]):
        if a == (cycles - 1) * T:
            W_start = y[1]
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-14 * max(1.0, D0))
        y = sol.y[:, -1]
    return float(y[1] - W_start)


def main() -> None:
    args = bu.parser(__doc__.splitlines()[0]).parse_args()
    rep = bu.Report(args.markdown)
    rep.line(f"Machine: {bu.machine_line()}")

    # ---------------------------------------------------------------- Table A
    system = vbi.bouc_wen_oscillator()
    times, lin = bu.repeat(lambda: vbi.stationary_linearization(system), 5)
    rep.heading("Wen's Bouc–Wen oscillator under white noise: linearisation against Monte Carlo")
    rep.line(f"Stationary Gaussian linearisation: σx = {lin.std[0]:.5f}, σẋ = {lin.std[1]:.5f}, "
             f"σz = {lin.std[2]:.5f} ({lin.iterations} iterations, {bu.fmt_s(bu.median(times))}); "
             f"c_eq = {lin.c_eq[0]:.5f}, k_eq = {lin.k_eq[0]:.5f} 1/s. Literature: σx ≈ "
             f"{ANALYSIS_SIGMA_X}, σẋ ≈ {ANALYSIS_SIGMA_V}.")
    n_samples, T0, T = (1000, 100.0, 600.0) if args.quick else (2000, 100.0, 1100.0)
    dts = (0.05, 0.025) if args.quick else (0.05, 0.025, 0.0125)
    rows = []
    for dt in dts:
        t0 = time.perf_counter()
        mc = vbi.simulate_white_noise(system, dt, int(round(T / dt)), n_samples, rng=0,
                                      keep_every=int(round(10.0 / dt)), stationary_from=T0)
        el = time.perf_counter() - t0
        s, e = mc.stationary_std, mc.stationary_std_error
        rows.append([f"{dt:g}", n_samples, f"[{T0:g}, {T:g}]", f"{s[0]:.5f} ± {e[0]:.5f}",
                     f"{s[1]:.5f} ± {e[1]:.5f}", f"{s[2]:.5f} ± {e[2]:.5f}",
                     f"{(lin.std[0] / s[0] - 1) * 100:+.2f} %", f"{(lin.std[1] / s[1] - 1) * 100:+.2f} %",
                     bu.fmt_s(el)])
    rep.table(["Δt (s)", "N", "window (s)", "MC σx ± SE", "MC σẋ ± SE", "MC σz ± SE",
               "linearisation error σx", "linearisation error σẋ", "time"], rows)
    rep.line(f"Published Monte Carlo σx ≈ {PUBLISHED_MC_SIGMA_X}.")

    # ---------------------------------------------------------------- Table B
    rep.heading("Hysteresis loop: energy per cycle")
    rows = []
    cases = [("n = 1, β = γ = 0.5", vbi.BoucWen(alpha=0.3, n=1.0, stiffness=1e5, yield_displacement=0.01)),
             ("n = 1, β = 0.6, γ = 0.3", vbi.BoucWen(alpha=0.3, beta=0.6, gamma=0.3, stiffness=1e5,
                                                    yield_displacement=0.01)),
             ("n = 2, β = γ = 0.5", vbi.BoucWen(alpha=0.3, n=2.0, stiffness=1e5, yield_displacement=0.01)),
             ("n = 1.5, β = 0.7, γ = −0.2", vbi.BoucWen(alpha=0.3, n=1.5, beta=0.7, gamma=-0.2,
                                                      stiffness=1e5, yield_displacement=0.01))]
    cycles, per_cycle = 6, 400
    for label, bw in cases:
        for ratio in (0.5, 2.0):
            D0 = ratio * bw.yield_displacement
            th = np.linspace(0.0, 2 * np.pi * cycles, cycles * per_cycle + 1)
            t0 = time.perf_counter()
            h = bw.integrate(D0 * np.sin(th))
            el = time.perf_counter() - t0
            E = h.work[-1] - h.work[-per_cycle - 1]
            f, d = h.force[-per_cycle - 1:], h.deflection[-per_cycle - 1:]
            E_trap = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(d)))
            E_ref = loop_reference(bw, D0, 1.0, cycles)
            rows.append([label, f"{ratio:g}", f"{E_ref:.10g} J", f"{abs(E / E_ref - 1):.1e}",
                         f"{abs(E_trap / E_ref - 1):.1e}", bu.fmt_s(el)])
    rep.table(["element", "Δ0/Δ_y", "solve_ivp energy", "integrate: rel. error",
               f"trapezoid ∮f dΔ ({per_cycle}/cycle): rel. error", "integrate time (6 cycles)"], rows)
    crossings(rep, args.quick)
    rep.line(f"Load average (1 min) at the end: {bu.load_average():.2f}.")
    rep.write(args.out)


OUTPUTS = ["bridge_midspan", "body_bounce_acc", "contact_force"]


def _max_rel(a, b):
    return max(float(np.max(np.abs(a[k] - b[k])) / np.max(np.abs(b[k]))) for k in b)


def crossings(rep, quick: bool) -> None:
    import warnings

    warnings.simplefilter("ignore", vbi.ResolutionWarning)
    N = 200 if quick else 1000
    # ---------------------------------------------------------------- Table C
    p = vbi.paper_problem("conventional", secondary=vbi.BoucWen())
    rep.heading(f"Nonlinear paper example: brute-force against dimension-reduced Monte Carlo (N = {N})")
    rep.line(f"{p!r}; secondary suspensions {p.vehicle.elements[0].element!r}.")
    vbi.simulate(p, vbi.Irregularity().sample(2, rng=1), outputs=OUTPUTS)  # warm caches
    rows = []
    for batch in (250, 1000):  # the same (seed, batch size): the same samples
        t0 = time.perf_counter()
        red = vbi.reduced_monte_carlo(p, n_samples=N, rng=0, outputs=OUTPUTS, batch_size=batch)
        t_red = time.perf_counter() - t0
        t0 = time.perf_counter()
        bf = vbi.monte_carlo(p, n_samples=N, rng=0, outputs=OUTPUTS, batch_size=batch, progress=False)
        el = time.perf_counter() - t0
        rows.append([f"brute force (Newton, batches of {batch})", bu.fmt_s(el), f"{el / t_red:.2f}",
                     f"{_max_rel(red.mean, bf.mean):.1e}", f"{_max_rel(red.std, bf.std):.1e}"])
        rows.append([f"dimension-reduced (batches of {batch}; map {bu.fmt_s(red.info['build_time'])} of it)",
                     bu.fmt_s(t_red), "1", "—", "—"])
    r_sampling = vbi.stochastic.montecarlo.batch_seeds(0, 1)[0][0]
    t0 = time.perf_counter()
    vbi.stochastic.montecarlo.batch_irregularity(p, vbi.Irregularity(), r_sampling, N)
    t_sampling = time.perf_counter() - t0
    rep.table(["method", "time", "time / reduced", "max rel. diff. of means", "max rel. diff. of stds"], rows)
    rep.line(f"Pseudo-forces per step in the reduced recursion: {red.info['pseudo_forces_per_step']}; "
             f"Newton tolerance {red.info['newton_tol']:g}, at most {red.info['max_newton_iterations']} "
             f"updates per step. Both include sampling the irregularity (identical samples): "
             f"{bu.fmt_s(t_sampling)} of each run for N = {N}.")

    # the solvers alone, on the same irregularity values at the contact points, for
    # larger bridges (more modes: the brute force's cost per step grows, the reduced
    # recursion's does not) and more samples
    rep.heading("The solvers alone: brute-force Newton crossing against the reduced map + recursion")
    rows = []
    cases = [(f"paper example, {n_el} elements", vbi.paper_problem("conventional", secondary=vbi.BoucWen(),
                                                                   n_elements=n_el), n_s, OUTPUTS)
             for n_el, n_s in [(50, N), (100, N), (200, N)] + ([] if quick else [(50, 4 * N)])]
    car = vbi.vehicle_model("conventional", secondary=vbi.BoucWen())
    spans = vbi.MultiSpanBeam([32.0] * 3, 2.658069e12, 6067.0, continuous=True, n_elements_per_span=16)
    for n_cars in (1, 2) if quick else (1, 2, 4):
        train = vbi.Train.repeat(car, n_cars, 30.0) if n_cars > 1 else car
        body = ("car1." if n_cars > 1 else "") + "body_bounce_acc"
        problem = vbi.Problem(train, spans, 20.0, 2.00554e9, 0.02)
        cases.append((f"{n_cars} car(s), 3 × 32 m continuous", problem, N,
                      ["span2_midspan", body, "contact_force"]))
    for label, pb, n_s, outs in cases:
        r = vbi.Irregularity().sample(n_s, rng=0)(pb.axle_positions)
        t0 = time.perf_counter()
        a = vbi.simulate(pb, r, outputs=outs)
        t_bf = time.perf_counter() - t0
        t0 = time.perf_counter()
        rc = vbi.stochastic.ReducedCrossing(pb, outs)
        t_map = time.perf_counter() - t0
        b = rc.simulate(r)
        t_rc = time.perf_counter() - t0
        diff = max(float(np.max(np.abs(a[k] - b[k])) / np.max(np.abs(a[k]))) for k in outs)
        rows.append([label, pb.n_steps, pb.n_modes, pb.vehicle.n_axles, rc.m, n_s, bu.fmt_s(t_bf),
                     bu.fmt_s(t_rc), bu.fmt_s(t_map), f"{t_bf / t_rc:.1f}", f"{diff:.1e}"])
    rep.table(["problem", "steps", "modes", "axles", "pseudo-forces per step", "samples", "brute force",
               "reduced (total)", "of it: map", "speed-up", "max rel. diff., sample by sample"], rows)
    rep.line("The reduced crossing marches each batch once with m Newton unknowns per step instead of "
             "E + axles; its set-up (\"of it: map\") is the step gains only, no map of the whole history.")

    # ---------------------------------------------------------------- Table D
    rep.heading(f"Gaussian equivalent linearisation against Monte Carlo (N = {N})")
    lin = vbi.paper_problem("conventional")
    ln = vbi.etdm(lin, outputs=OUTPUTS, variant="marching")
    rows = []
    for label, bw in (("α = 0.5, Δ_y = 7.5 mm", vbi.BoucWen()),
                      ("α = 0.2, Δ_y = 3.75 mm", vbi.BoucWen(alpha=0.2, yield_displacement=3.75e-3))):
        pb = vbi.paper_problem("conventional", secondary=bw)
        t0 = time.perf_counter()
        el = vbi.etdm(pb, outputs=OUTPUTS, linearization="gaussian")
        t_el = time.perf_counter() - t0
        mc = red if bw == vbi.BoucWen() else vbi.reduced_monte_carlo(pb, n_samples=N, rng=0, outputs=OUTPUTS)
        for name in OUTPUTS:
            def pick(stats):
                s = stats.std[name]
                return s[:, 0] if s.ndim == 2 else s

            ref = pick(mc)
            peak = lambda s: float(np.max(s))  # noqa: E731
            rms = lambda s: float(np.sqrt(np.mean(s**2)))  # noqa: E731
            rows.append([label, name + (" (axle 1)" if name == "contact_force" else ""),
                         f"{rms(ref):.4g}", f"{(rms(pick(el)) / rms(ref) - 1) * 100:+.1f} %",
                         f"{(peak(pick(el)) / peak(ref) - 1) * 100:+.1f} %",
                         f"{(rms(pick(ln)) / rms(ref) - 1) * 100:+.1f} %",
                         f"{(peak(pick(ln)) / peak(ref) - 1) * 100:+.1f} %", bu.fmt_s(t_el)])
    rep.table(["element", "output", "MC r.m.s. std (SI)", "linearisation: r.m.s. error", "peak error",
               "linear vehicle: r.m.s. error", "peak error", "linearisation time"], rows)
    rep.line(f"Linear marching ETDM of the same problem: {bu.fmt_s(ln.elapsed)} "
             f"({ln.info['factor_columns']} factor columns).")


if __name__ == "__main__":
    main()
