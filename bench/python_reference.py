#!/usr/bin/env python3
"""Pure-Python reference of the paper closed loop and its PSO — the performance peer.

Written the way a control engineer would write it in plain Python: scalar
floats, one function per model, no NumPy, no FMI. The same equations as the
Rust models (SPEC §1–§4):

* plant: first-order nonlinear Nomoto ship with rudder servo, c_r = −2,
  1.5 °/s disturbance pulse at 50 s ≤ t < 51 s, classical RK4 at 0.01 s with
  δ_c held over the step;
* controller: law 1 (SVM + L2-gain, SPEC §2.1), law 2 (PD, sign corrected)
  and law 3 (SVM + inverse dynamics) with the forward-Euler tuning law (33);
* reference: harmonic, A = 10°, P = 100 s;
* Gauss–Seidel order of SPEC §8: outputs at t_k → δ_c(t_k) → step all.

It checks its yaw-rate RMSE against the project's numbers (law 1: 0.003189
rad/s within 0.1 %; laws 2 and 3 too), then times one paper-scenario run and
a PSO 20 × 20 over it (SPEC §5: 20 particles, the initial swarm plus 20
update rounds = 420 co-simulations, σ ∈ [0.01, 2], ε1, ε2 ∈ [0.1, 1],
W = 0.729, c1 = c2 = 1.494, velocity clamp 20 % of the range, positions
clipped; particle 0 at the paper's σ, ε1, ε2). Single process, single thread.

    python bench/python_reference.py [--json OUT.json] [--evaluations N] [--runs 5]

`--evaluations N` (< 420) times only the first N evaluations of the PSO and
extrapolates linearly to 420 — the JSON then says `"pso_extrapolated": true`.
"""

import argparse
import json
import math
import random
import statistics
import sys
import time

DEG = math.pi / 180.0

# Ship (SPEC §1) and the paper scenario's modelling error and disturbance.
K = -0.95          # 1/s
T = 10.31          # s
ALPHA = 81.75      # s²/rad²
T_E = 0.72         # s
C_R = -2.0         # modelling error Δ = c_r·r (open-loop unstable ship)
W_AMP = 1.5 * DEG  # rad/s
W_ON, W_OFF = 50.0, 51.0

# Controller (SPEC §2): gains and the paper's PSO result.
LAMBDA, LAMBDA1, LAMBDA2 = 0.1, 2.0, 2.0
SIGMA, EPS1, EPS2 = 0.4356, 0.1, 0.1
K1, K2 = 5.0, 50.0
MU1, R2 = 0.25, 1.0

# Reference (SPEC §3) and scenario (SPEC §4).
AMPLITUDE = 10.0 * DEG
PERIOD = 100.0
HEADING_START = 10.0 * DEG
T_END = 150.0
H = 0.01

# The project's yaw-rate RMSE per law (SPEC §4, README), and the tolerance.
EXPECTED_RMSE = {1: 0.003189, 2: 0.003215, 3: 0.003652}
RMSE_TOLERANCE = 1e-3  # relative

BOUNDS = [(0.01, 2.0), (0.1, 1.0), (0.1, 1.0)]  # σ, ε1, ε2
EVALUATIONS = 20 * 21


def ship_derivatives(psi, r, delta, delta_c, w):
    """ψ' = r, T·r' = K·δ − r − α·r³ − c_r·r − w, T_E·δ' = δ_c − δ."""
    r_dot = (K * delta - r - ALPHA * r * r * r - C_R * r - w) / T
    delta_dot = (delta_c - delta) / T_E
    return r, r_dot, delta_dot


def rk4_step(psi, r, delta, delta_c, w, h):
    """One classical Runge–Kutta step with δ_c and w held constant."""
    k1 = ship_derivatives(psi, r, delta, delta_c, w)
    k2 = ship_derivatives(psi + 0.5 * h * k1[0], r + 0.5 * h * k1[1], delta + 0.5 * h * k1[2], delta_c, w)
    k3 = ship_derivatives(psi + 0.5 * h * k2[0], r + 0.5 * h * k2[1], delta + 0.5 * h * k2[2], delta_c, w)
    k4 = ship_derivatives(psi + h * k3[0], r + h * k3[1], delta + h * k3[2], delta_c, w)
    psi += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
    r += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
    delta += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
    return psi, r, delta


def disturbance(t):
    """The rectangular pulse, on for 50 s ≤ t < 51 s."""
    return W_AMP if W_ON <= t < W_OFF else 0.0


def reference(t):
    """ψ_d, r_d, a_d of the harmonic reference."""
    w = 2.0 * math.pi / PERIOD
    s, c = math.sin(w * t), math.cos(w * t)
    return AMPLITUDE * s, AMPLITUDE * w * c, -AMPLITUDE * w * w * s


def kernel(a_e, a_d, b_e, b_d, sigma):
    """Gaussian kernel exp(−‖a − b‖² / (2σ²)) (eq. 46)."""
    de, dd = a_e - b_e, a_d - b_d
    return math.exp(-(de * de + dd * dd) / (2.0 * sigma * sigma))


def simulate(sigma=SIGMA, eps1=EPS1, eps2=EPS2, law=1):
    """One paper-scenario run; returns the yaw-rate RMSE sqrt(mean((r_d − r)²))."""
    psi, r, delta = HEADING_START, 0.0, 0.0
    alpha1 = alpha2 = beta1 = beta2 = 0.0  # H1', H2'
    x1 = x2 = None  # support vectors x(k−1), x(k−2), x = (e, ė)
    n = round(T_END / H)
    sum_sq = 0.0
    for k in range(n + 1):
        t = k * H
        psi_d, r_d, a_d = reference(t)

        # Controller at t_k (direct feedthrough).
        e = psi_d - psi
        e_dot = r_d - r
        zeta = e_dot + LAMBDA * e
        f = 1.0 + ALPHA * r * r
        if x1 is None:
            x1 = x2 = (e, e_dot)
        phi1 = kernel(x1[0], x1[1], e, e_dot, sigma)
        phi2 = kernel(x2[0], x2[1], e, e_dot, sigma)
        if law == 1:
            u1 = alpha1 * phi1 + alpha2 * phi2 + LAMBDA1 * T * zeta
            delta_d = (T * a_d + f * r_d + u1) / K
            xi = delta_d - delta
            delta_c = delta_d + beta1 * phi1 + beta2 * phi2 + LAMBDA2 * T_E * xi
        elif law == 2:
            delta_c = math.copysign(1.0, K) * (K1 * e + K2 * e_dot)
            xi = delta_c - delta
        else:
            u1 = (T * LAMBDA * e_dot - f * e_dot + e + (1.0 / (4.0 * MU1 * MU1) + R2 * R2) * zeta
                  - 2.0 * R2 * R2 * LAMBDA * e + alpha1 * phi1 + alpha2 * phi2 + LAMBDA1 * T * zeta)
            delta_d = (T * a_d + f * r_d + u1) / K
            xi = delta_d - delta
            delta_c = delta_d + K * zeta - xi + beta1 * phi1 + beta2 * phi2 + LAMBDA2 * T_E * xi

        sum_sq += (r_d - r) ** 2
        if k == n:
            break

        # Tuning law (33), forward Euler over the sample, then the history shift.
        if law != 2:
            norm = math.sqrt(zeta * zeta + xi * xi)
            alpha1 += H * (eps1 * phi1 * zeta - eps2 * abs(zeta) * alpha1)
            alpha2 += H * (eps1 * phi2 * zeta - eps2 * abs(zeta) * alpha2)
            beta1 += H * (eps1 * phi1 * xi - eps2 * norm * beta1)
            beta2 += H * (eps1 * phi2 * xi - eps2 * norm * beta2)
        x2, x1 = x1, (e, e_dot)

        # Plant over [t_k, t_k + h], δ_c held; the pulse is constant in the step.
        psi, r, delta = rk4_step(psi, r, delta, delta_c, disturbance(t + 0.5 * H), H)
    return math.sqrt(sum_sq / (n + 1))


def fitness(position):
    """Yaw-rate RMSE of law 1 at (σ, ε1, ε2); a diverging run is +∞."""
    try:
        value = simulate(*position)
    except (OverflowError, ValueError, ZeroDivisionError):
        return math.inf
    return value if math.isfinite(value) else math.inf


def pso(f, bounds, particles=20, iterations=20, seed=7, initial=None, max_evaluations=None):
    """Global-best PSO of SPEC §5. Returns (best_fitness, best_position, evaluations made)."""
    rng = random.Random(seed)
    w_inertia, c1, c2 = 0.729, 1.494, 1.494
    lo = [b[0] for b in bounds]
    hi = [b[1] for b in bounds]
    vmax = [0.2 * (b[1] - b[0]) for b in bounds]
    dims = range(len(bounds))
    x = [[lo[d] + rng.random() * (hi[d] - lo[d]) for d in dims] for _ in range(particles)]
    v = [[(2.0 * rng.random() - 1.0) * vmax[d] for d in dims] for _ in range(particles)]
    if initial is not None:
        x[0] = [min(max(initial[d], lo[d]), hi[d]) for d in dims]
    p_best = [list(p) for p in x]
    p_fit = [math.inf] * particles
    g_best, g_fit = list(x[0]), math.inf
    evaluations = 0
    for it in range(iterations + 1):
        if it > 0:
            for i in range(particles):
                for d in dims:
                    vd = (w_inertia * v[i][d] + c1 * rng.random() * (p_best[i][d] - x[i][d])
                          + c2 * rng.random() * (g_best[d] - x[i][d]))
                    v[i][d] = min(max(vd, -vmax[d]), vmax[d])
                    xd = x[i][d] + v[i][d]
                    if xd < lo[d]:
                        x[i][d], v[i][d] = lo[d], 0.0
                    elif xd > hi[d]:
                        x[i][d], v[i][d] = hi[d], 0.0
                    else:
                        x[i][d] = xd
        for i in range(particles):
            if max_evaluations is not None and evaluations >= max_evaluations:
                return g_fit, g_best, evaluations
            fi = f(x[i])
            evaluations += 1
            if fi < p_fit[i]:
                p_fit[i], p_best[i] = fi, list(x[i])
            if fi < g_fit:
                g_fit, g_best = fi, list(x[i])
    return g_fit, g_best, evaluations


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the results to this JSON file")
    ap.add_argument("--runs", type=int, default=5, help="timed closed-loop runs (median reported)")
    ap.add_argument("--evaluations", type=int, default=EVALUATIONS,
                    help=f"PSO evaluations to time (< {EVALUATIONS}: extrapolated to {EVALUATIONS})")
    args = ap.parse_args()
    if not 1 <= args.evaluations <= EVALUATIONS:
        ap.error(f"--evaluations must be in 1..{EVALUATIONS}")

    rmse = {law: simulate(law=law) for law in (1, 2, 3)}
    check = {law: abs(rmse[law] / EXPECTED_RMSE[law] - 1.0) <= RMSE_TOLERANCE for law in rmse}
    for law in rmse:
        print(f"law {law}: yaw-rate RMSE {rmse[law]:.6f} rad/s (project {EXPECTED_RMSE[law]:.6f}, "
              f"{'ok' if check[law] else 'MISMATCH'})", file=sys.stderr)
    if not all(check.values()):
        print("python_reference: the reference does not reproduce the project's RMSE", file=sys.stderr)
        return 1

    times = []
    for _ in range(args.runs):
        t0 = time.perf_counter()
        simulate()
        times.append(time.perf_counter() - t0)
    closed_loop_s = statistics.median(times)
    print(f"closed loop (law 1): {closed_loop_s * 1e3:.1f} ms per run (median of {args.runs})", file=sys.stderr)

    t0 = time.perf_counter()
    best_fit, best_pos, done = pso(fitness, BOUNDS, initial=[SIGMA, EPS1, EPS2], max_evaluations=args.evaluations)
    measured = time.perf_counter() - t0
    pso_s = measured * EVALUATIONS / done
    extrapolated = done < EVALUATIONS
    print(f"PSO 20x20: {done} evaluations in {measured:.1f} s"
          + (f", extrapolated to {EVALUATIONS}: {pso_s:.1f} s" if extrapolated else "")
          + f"; best RMSE {best_fit:.6f} at sigma={best_pos[0]:.4f} eps1={best_pos[1]:.4f} eps2={best_pos[2]:.4f}",
          file=sys.stderr)

    result = {
        "python": sys.version.split()[0],
        "yaw_rate_rmse": {str(law): rmse[law] for law in rmse},
        "rmse_check_passed": all(check.values()),
        "closed_loop_s": closed_loop_s,
        "closed_loop_runs": args.runs,
        "pso_evaluations_timed": done,
        "pso_measured_s": measured,
        "pso_20x20_s": pso_s,
        "pso_extrapolated": extrapolated,
        "pso_best_fitness": best_fit,
        "pso_best_position": {"sigma": best_pos[0], "eps1": best_pos[1], "eps2": best_pos[2]},
    }
    text = json.dumps(result, indent=2)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
