"""The closed loop of the three FMUs through fmpy's FMU2Slave (the Gauss-Seidel
master of examples/paper_scenario_fmpy.py): the paper's numbers (SPEC §4), the
agreement with the in-process Rust loop (examples/closed_loop.rs), the SVM
ablation, the divergence of the literal PD sign, the setpoint reference, FMU
states, variable communication steps, and bad controller input."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from helpers import LOG, Fmu, assert_logged_error, fmu_dir, max_abs_diff, paper, run_rust_example, unzipped

DEG = math.pi / 180
# SPEC §4: law -> (yaw-rate RMSE [rad/s], max |δ_c| [deg]).
EXPECTED = {1: (0.003189, 18.07), 2: (0.003215, 18.58), 3: (0.003652, 25.93)}
MODELS = ("NomotoShip", "CourseController", "HeadingReference")


def loop_options(prefix):
    """Reuse the session's extracted FMUs and capture the log under unique instance names."""
    return {"callbacks": LOG.callbacks(), "unzip_dirs": {m: unzipped(m)[1] for m in MODELS}, "names": prefix}


def run(law=1, prefix=None, **kw):
    return paper.run(fmu_dir(), law, **kw, **loop_options(prefix or f"law{law}-{id(kw)}-"))


@pytest.fixture(scope="module")
def paper_runs():
    """The paper scenario (all FMU defaults) per law: (metrics, samples)."""
    return {law: run(law, prefix=f"paper{law}-") for law in (1, 2, 3)}


@pytest.mark.parametrize("law", [1, 2, 3])
def test_paper_scenario_metrics(paper_runs, law):
    m, samples = paper_runs[law]
    rmse, max_dc = m["yaw_rate_rmse"], math.degrees(m["max_abs_rudder_command"])
    exp_rmse, exp_dc = EXPECTED[law]
    print(f"law {law} ({paper.LAWS[law]}): yaw-rate RMSE = {rmse:.6f} rad/s (SPEC {exp_rmse}), "
          f"max|δc| = {max_dc:.3f} deg (SPEC {exp_dc})")
    assert len(samples) == 15001 and samples[-1][0] == pytest.approx(150.0)
    assert rmse == pytest.approx(exp_rmse, rel=0.03)
    assert max_dc == pytest.approx(exp_dc, rel=0.03)


@pytest.mark.parametrize("law", [1, 2, 3])
def test_rust_loop_and_fmu_loop_agree(paper_runs, tmp_path, law):
    _, fmu_samples = paper_runs[law]
    stdout, rust_samples = run_rust_example(tmp_path, "--law", law)
    assert len(rust_samples) == len(fmu_samples) == 15001
    assert max(abs(a[0] - b[0]) for a, b in zip(rust_samples, fmu_samples)) < 1e-9  # same time grid
    diff = max_abs_diff(rust_samples, fmu_samples)
    print(f"law {law}: max |Rust − FMU| over heading, yaw_rate, rudder_angle, rudder_command = {diff:.3e}")
    assert diff < 1e-9
    # The example's own metrics are those of its CSV.
    rmse = paper.metrics(rust_samples, 0.01)["yaw_rate_rmse"]
    line = next(x for x in stdout.splitlines() if x.startswith("yaw_rate_rmse"))
    assert float(line.split()[1]) == pytest.approx(rmse, rel=1e-6)


def test_law4_rust_loop_and_fmu_loop_agree(tmp_path):
    """Law 4 (command filters, compensating signals) through fmpy is the in-process loop."""
    _, fmu_samples = run(4, prefix="law4-")
    _, rust_samples = run_rust_example(tmp_path, "--law", 4)
    diff = max_abs_diff(rust_samples, fmu_samples)
    print(f"law 4: max |Rust − FMU| = {diff:.3e}")
    assert len(fmu_samples) == 15001 and diff < 1e-9


def test_svm_ablation_changes_rmse_by_less_than_a_tenth_percent(paper_runs, tmp_path):
    m_on, on = paper_runs[1]
    m_off, off = run(1, prefix="ablation-", params={("controller", "svm_enabled"): False})
    change = (m_off["yaw_rate_rmse"] - m_on["yaw_rate_rmse"]) / m_on["yaw_rate_rmse"]
    traj = max_abs_diff(on, off)
    print(f"ablation (law 1, svm_enabled=false): RMSE {m_on['yaw_rate_rmse']:.7f} -> {m_off['yaw_rate_rmse']:.7f} "
          f"rad/s, change {100 * change:+.4f} %; max trajectory difference {traj:.3e}")
    assert abs(change) < 1e-3
    assert traj > 0.0, "svm_enabled=false had no effect at all: the parameter did not reach the controller"
    # The Rust example's ablation is the same loop.
    _, rust_off = run_rust_example(tmp_path, "--law", 1, "--svm-enabled", "false")
    assert max_abs_diff(rust_off, off) < 1e-9


class Diverged(Exception):
    pass


def test_literal_pd_sign_diverges():
    threshold = 90 * DEG
    seen = []

    def watch(sample):
        t, psi, psi_d = sample[0], sample[1], sample[5]
        seen.append(t)
        if not (abs(psi_d - psi) <= threshold):  # also catches NaN
            raise Diverged(t)

    prefix = "literal-pd-"
    how = None
    try:
        run(2, prefix=prefix, params={("controller", "literal_pd_sign"): True}, on_sample=watch)
    except Diverged as d:
        how = f"|e| > 90 deg at t = {d.args[0]:.2f} s"
    except FMICallException as e:
        # The plant refuses a state that became non-finite: that is divergence too.
        errors = [m for (inst, status, _, m) in LOG.messages if inst.startswith(prefix) and status == "ERROR"]
        assert errors, f"{e} without a logged reason"
        how = f"{e} after t = {seen[-1]:.2f} s: {errors[-1]}"
    print(f"literal PD sign: diverged, {how}")
    assert how is not None, "the literal PD sign (positive feedback for K < 0) did not diverge within 150 s"
    assert seen[-1] < 150.0


@pytest.mark.parametrize("params, saturates", [({}, False), ({"omega_n": 0.5}, True)],
                         ids=["defaults", "fast-filter-saturating"])
def test_heading_reference_setpoint_mode(params, saturates):
    # Defaults: a 30° change stays below both limits. With ω_n = 0.5 rad/s the
    # filter asks for far more, so both the rate and the acceleration limit act.
    ref = Fmu("HeadingReference")
    try:
        ref.init(0.0, 200.0, mode=2, **params)
        ref.set("heading_setpoint", 30 * DEG)
        r_max, a_max = ref.get("max_yaw_rate"), ref.get("max_yaw_accel")
        assert (r_max, a_max) == (pytest.approx(1 * DEG), pytest.approx(0.2 * DEG))
        h = 0.01
        names = ["heading_desired", "yaw_rate_desired", "yaw_accel_desired"]
        out = [ref.get_reals(names)]
        for k in range(20000):
            ref.slave.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            out.append(ref.get_reals(names))
    finally:
        ref.close()
    psi, r, a = zip(*out)
    max_r, max_a = max(map(abs, r)), max(map(abs, a))
    final_err = abs(psi[-1] - 30 * DEG)
    # ψ_d' = r_d and r_d' = a_d: finite differences against the trapezoidal mean of the
    # derivative over each step, and the accumulated integrals over the whole run.
    n = len(psi) - 1
    fd_r = [abs((psi[k + 1] - psi[k]) / h - 0.5 * (r[k] + r[k + 1])) for k in range(n)]
    fd_a = [abs((r[k + 1] - r[k]) / h - 0.5 * (a[k] + a[k + 1])) for k in range(n)]
    drift_psi = drift_r = int_r = int_a = 0.0
    for k in range(n):
        int_r += 0.5 * h * (r[k] + r[k + 1])
        int_a += 0.5 * h * (a[k] + a[k + 1])
        drift_psi = max(drift_psi, abs(psi[k + 1] - psi[0] - int_r))
        drift_r = max(drift_r, abs(r[k + 1] - r[0] - int_a))
    kinks = [round(k * h, 2) for k in range(n) if fd_a[k] > 1e-6]
    t_reach = next(k * h for k in range(len(psi)) if all(abs(p - 30 * DEG) < 0.1 * DEG for p in psi[k:]))
    print(f"setpoint 30 deg {params}: max|r_d| = {math.degrees(max_r):.6f} deg/s (limit {math.degrees(r_max):.3f}), "
          f"max|a_d| = {math.degrees(max_a):.6f} deg/s2 (limit {math.degrees(a_max):.3f}), "
          f"within 0.1 deg from t = {t_reach:.2f} s, |ψ_d(200) − 30°| = {math.degrees(final_err):.2e} deg; "
          f"finite differences: ψ_d vs r_d {max(fd_r):.2e} rad/s, r_d vs a_d {max(fd_a):.2e} rad/s2 "
          f"(> 1e-6 at t = {kinks}); integrals: ψ_d {drift_psi:.2e} rad, r_d {drift_r:.2e} rad/s")
    assert max_r <= r_max + 1e-12
    assert max_a <= a_max + 1e-12
    if saturates:
        assert max_r > 0.999 * r_max and max_a > 0.999 * a_max
    assert final_err < 0.1 * DEG
    assert t_reach < 200.0
    assert max(fd_r) < 1e-6
    # Where a limit engages, a_d has a kink inside a step and the RK4 step of the
    # filter is locally only first-order accurate: a few steps, small, no drift.
    assert len(kinks) <= 4 and max(fd_a) < 0.05 * a_max
    assert drift_psi < 1e-6 and drift_r < 2e-6


def test_closed_loop_fmu_states_replay_identically():
    internals = ["alpha1", "alpha2", "beta1", "beta2", "V1"]
    with paper.ClosedLoop(fmu_dir(), law=1, t_end=150.0, **loop_options("state-")) as loop:
        h = 0.01
        ctl_vrs = loop.ctl.refs(*internals)

        def segment(k0, k1):
            rec = []
            for k in range(k0, k1 + 1):
                t = k * h
                s = loop.sample(t)
                rec.append((s, tuple(loop.ctl.slave.getReal(ctl_vrs))))
                if k < k1:
                    loop.step(t, h)
            return rec

        for k in range(6000):  # to t = 60 s
            loop.sample(k * h)
            loop.step(k * h, h)
        states = loop.get_states()
        first = segment(6000, 8000)  # 60 s .. 80 s
        loop.set_states(states)
        second = segment(6000, 8000)
        loop.free_states(states)
    assert len(first) == 2001
    assert first == second
    # The controller's tuning state moved over the segment, so the restore had work to do.
    assert first[0][1] != first[-1][1]
    print(f"state restore at 60 s: 2001 samples identical; alpha1 {first[0][1][0]:.3e} -> {first[-1][1][0]:.3e}")


def run_steps(steps, law=1, prefix="steps-"):
    """The closed loop with a given sequence of communication (= controller sample) steps."""
    samples = []
    with paper.ClosedLoop(fmu_dir(), law=law, t_end=sum(steps), **loop_options(prefix)) as loop:
        t = 0.0
        for h in steps:
            samples.append(loop.sample(t))
            loop.step(t, h)
            t += h
        samples.append(loop.sample(t))
    return samples


def rmse_of(samples):
    return math.sqrt(sum((s[6] - s[2]) ** 2 for s in samples) / len(samples))


def test_closed_loop_with_other_communication_steps(paper_runs):
    m, samples = paper_runs[1]
    ref_rmse = m["yaw_rate_rmse"]
    m2, s2 = run(1, prefix="step002-", step=0.02)
    # A mixed sequence of 0.01, 0.02 and 0.03 s steps (canHandleVariableCommunicationStepSize).
    pattern = [0.01, 0.02, 0.03]
    mixed = [pattern[i % 3] for i in range(round(150.0 / 0.06) * 3)]
    s3 = run_steps(mixed)
    mixed_rmse = rmse_of(s3)
    print(f"yaw-rate RMSE: step 0.01 s {ref_rmse:.6f}, step 0.02 s {m2['yaw_rate_rmse']:.6f} "
          f"({100 * (m2['yaw_rate_rmse'] / ref_rmse - 1):+.2f} %), mixed 0.01/0.02/0.03 s {mixed_rmse:.6f} "
          f"({100 * (mixed_rmse / ref_rmse - 1):+.2f} %)")
    assert len(s2) == 7501 and s2[-1][0] == pytest.approx(150.0)
    assert m2["yaw_rate_rmse"] == pytest.approx(ref_rmse, rel=0.10)
    assert s3[-1][0] == pytest.approx(150.0)
    assert mixed_rmse == pytest.approx(ref_rmse, rel=0.10)
    # Still tracking at the end: heading error small, not merely a similar RMSE.
    assert abs(s2[-1][5] - s2[-1][1]) < 2 * DEG and abs(s3[-1][5] - s3[-1][1]) < 2 * DEG


# --------------------------------------------------------------------------- bad controller input


def refused(fmu, call, *words):
    with pytest.raises(FMICallException) as exc:
        call()
    assert exc.value.status == 3, exc.value  # fmi2Error
    errors = assert_logged_error(fmu, *words)
    print(f"{fmu.name}: {errors[-1]}")


@pytest.mark.parametrize("name, value", [("sigma", 0.0), ("sigma", -0.5), ("lambda1", math.inf),
                                         ("k1", math.nan), ("eps1", -math.inf), ("T_E", 0.0)])
def test_bad_tunable_gain_is_refused(name, value):
    ctl = Fmu("CourseController")
    try:
        ctl.init(0.0, 150.0)
        ctl.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
        before = ctl.get(name)
        out_before = ctl.get("rudder_command")
        refused(ctl, lambda: ctl.set(name, value), f"'{name}'")
        assert ctl.get(name) == before
        assert ctl.get("rudder_command") == out_before
    finally:
        ctl.close()


@pytest.mark.parametrize("value", [7, 0, -1])
def test_unknown_law_is_refused(value):
    ctl = Fmu("CourseController")
    try:
        ctl.slave.setupExperiment(startTime=0.0)
        ctl.slave.enterInitializationMode()
        ctl.set("law", 2)
        refused(ctl, lambda: ctl.set("law", value), "'law'")
        assert ctl.get("law") == 2
    finally:
        ctl.close()


def test_law_is_fixed_after_initialization():
    ctl = Fmu("CourseController")
    try:
        ctl.init(0.0, 150.0)
        refused(ctl, lambda: ctl.set("law", 2), "'law'", "fixed")
        assert ctl.get("law") == 1
    finally:
        ctl.close()


def test_unknown_reference_mode_is_refused():
    ref = Fmu("HeadingReference")
    try:
        ref.slave.setupExperiment(startTime=0.0)
        ref.slave.enterInitializationMode()
        refused(ref, lambda: ref.set("mode", 6), "'mode'")
        assert ref.get("mode") == 1
    finally:
        ref.close()
