"""NomotoShip alone through fmpy: accuracy against an independent integration
of SPEC §1, variable communication steps, FMU state save/restore and
serialization, and the refusal of bad input (SPEC §6)."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from conftest import fmu_path
from helpers import Fmu, assert_logged_error

DEG = math.pi / 180
# The FMU's start values (modelDescription), which are the paper scenario (SPEC §1, §4).
K, T, ALPHA, T_E, C_R = -0.95, 10.31, 81.75, 0.72, -2.0
PSI0 = 10 * DEG
OUT = ["heading", "yaw_rate", "rudder_angle"]


def rudder_profile(t):
    """δ_c(t): 0, a step to +5° at 2 s, to −5° at 15 s, a ramp to +3° over 20–25 s, then held.
    Right-continuous at the steps (the value after the event)."""
    eps = 1e-9
    if t < 2 - eps:
        return 0.0
    if t < 15 - eps:
        return 5 * DEG
    if t < 20:
        return -5 * DEG
    if t < 25:
        return -5 * DEG + 8 * DEG * (t - 20) / 5
    return 3 * DEG


def reference_heading(t_end, interval, h=1e-4):
    """SPEC §1 integrated independently: RK4 at h, the input held over each
    communication interval at its value at the interval's start (what a
    co-simulation FMU without canInterpolateInputs receives from fmpy).
    T·r' + r + α·r³ + c_r·r = K·δ, ψ' = r, T_E·δ' = δ_c − δ; no pulse before 50 s."""

    def f(r, d, u):
        return r, (K * d - r - ALPHA * r ** 3 - C_R * r) / T, (u - d) / T_E

    psi, r, d = PSI0, 0.0, 0.0
    n_sub = round(interval / h)
    out = [psi]
    for k in range(round(t_end / interval)):
        u = rudder_profile(k * interval)
        for _ in range(n_sub):
            a1, b1, c1 = f(r, d, u)
            a2, b2, c2 = f(r + 0.5 * h * b1, d + 0.5 * h * c1, u)
            a3, b3, c3 = f(r + 0.5 * h * b2, d + 0.5 * h * c2, u)
            a4, b4, c4 = f(r + h * b3, d + h * c3, u)
            psi += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
            r += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
            d += h / 6 * (c1 + 2 * c2 + 2 * c3 + c4)
        out.append(psi)
    return np.array(out)


def test_simulate_fmu_matches_independent_integration():
    # A piecewise-linear input table with repeated times for the steps. fmpy's
    # simulate_fmu sets the input once per communication point, at its value
    # just after any event there (it splits steps at input events, which lie on
    # the output grid here), and interpolates the ramp linearly at that point;
    # the FMU holds the value over the step (zero-order hold, SPEC §8).
    knots = [(0, 0.0), (2, 0.0), (2, 5 * DEG), (15, 5 * DEG), (15, -5 * DEG), (20, -5 * DEG), (25, 3 * DEG),
             (30, 3 * DEG)]
    signals = np.array([(t, u, 0.0) for t, u in knots],
                       dtype=[("time", np.float64), ("rudder_command", np.float64), ("yaw_disturbance", np.float64)])
    calls = []
    res = simulate_fmu(str(fmu_path("NomotoShip")), start_time=0.0, stop_time=30.0, output_interval=0.01,
                       input=signals, output=OUT + ["rudder_command"], fmi_call_logger=calls.append)
    assert len(res) == 3001
    np.testing.assert_allclose(res["time"], np.arange(3001) * 0.01, rtol=0, atol=1e-12)
    # What fmpy actually sent: one doStep per output interval, and the input values of the profile.
    steps = [c for c in calls if c.startswith("fmi2DoStep")]
    assert len(steps) == 3000 and all("-> OK" in c for c in steps)
    assert res["rudder_command"][201] == pytest.approx(5 * DEG, abs=1e-15)  # held over [2.00, 2.01]
    assert res["rudder_command"][2001] == pytest.approx(rudder_profile(20.0), abs=1e-15)

    ref = reference_heading(30.0, 0.01)
    err = np.abs(res["heading"] - ref)
    print(f"simulate_fmu vs independent RK4 (1e-4 s): max |Δψ| = {err.max():.3e} rad "
          f"at t = {res['time'][err.argmax()]:.2f} s; ψ(30) = {math.degrees(res['heading'][-1]):.4f} deg")
    assert err.max() < 1e-6
    # The test is sensitive: the ship turned far, so a wrong model or input timing shows.
    assert abs(res["heading"][-1] - PSI0) > 10 * DEG


def run_ship(steps, switch_time, t_end):
    """Steps a NomotoShip (pulse 50–51 s on, as by default) with the given
    communication steps; δ_c = 5° before `switch_time`, −3° from it on.
    Returns {time rounded to 1e-9 s: (ψ, r, δ)} at every communication point."""
    ship = Fmu("NomotoShip")
    try:
        ship.init(0.0, t_end)
        t = 0.0
        out = {0.0: tuple(ship.get_reals(OUT))}
        for h in steps:
            ship.set("rudder_command", 5 * DEG if t < switch_time - 1e-9 else -3 * DEG)
            ship.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            out[round(t, 9)] = tuple(ship.get_reals(OUT))
        return out
    finally:
        ship.close()


def test_variable_step_sizes_reproduce_the_fixed_step_trajectory():
    pattern = [0.003, 0.017, 0.25, 1.0]
    t_end = 60.0
    irregular = []
    while sum(irregular) < t_end - 1e-9:
        irregular.append(pattern[len(irregular) % len(pattern)])
    total = sum(irregular)
    fixed = [0.01] * round(total / 0.01)
    # The switch of δ_c at a communication point both runs share.
    ts = np.cumsum(irregular)
    switch = next(t for t in ts if t >= 15.0 and abs(t * 100 - round(t * 100)) < 1e-6)
    a = run_ship(irregular, switch, total)
    b = run_ship(fixed, switch, total)
    common = [t for t in a if t in b]
    assert len(common) > 100 and max(common) > 55.0
    worst = max(abs(x - y) for t in common for x, y in zip(a[t], b[t]))
    print(f"{len(irregular)} irregular steps vs {len(fixed)} steps of 0.01 s: {len(common)} common times, "
          f"max |Δ| = {worst:.3e}")
    assert worst < 1e-9
    # Sensitivity: the pulse (50–51 s) and the rudder moved the ship.
    assert abs(a[round(max(common), 9)][0] - PSI0) > 10 * DEG


def step_with_profile(ship, t0, n, h=0.01):
    """n steps from t0 with a time-varying δ_c; returns the outputs after each step."""
    out = []
    for k in range(n):
        t = t0 + k * h
        ship.set("rudder_command", 0.1 * math.sin(0.7 * t) + 0.02)
        ship.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out.append(tuple(ship.get_reals(OUT)))
    return out


def test_fmu_state_and_serialization_replay_bit_identical():
    ship = Fmu("NomotoShip")
    other = Fmu("NomotoShip")
    try:
        ship.init(0.0, 60.0)
        other.init(0.0, 60.0)
        step_with_profile(ship, 0.0, 1000)  # to t = 10 s
        state = ship.slave.getFMUstate()
        blob = ship.slave.serializeFMUstate(state)
        assert isinstance(blob, bytes) and len(blob) > 0
        original = step_with_profile(ship, 10.0, 1100)  # to 21 s, across nothing special

        ship.slave.setFMUstate(state)
        assert ship.get("time") == pytest.approx(10.0, abs=1e-9)
        replay = step_with_profile(ship, 10.0, 1100)
        assert replay == original

        restored = ship.slave.deSerializeFMUstate(blob)
        ship.slave.setFMUstate(restored)
        assert step_with_profile(ship, 10.0, 1100) == original

        # A serialized state moves to another instance of the same FMU.
        there = other.slave.deSerializeFMUstate(blob)
        other.slave.setFMUstate(there)
        assert step_with_profile(other, 10.0, 1100) == original
        # ... and round-trips to the same bytes.
        assert other.slave.serializeFMUstate(there) == blob

        ship.slave.freeFMUstate(state)
        ship.slave.freeFMUstate(restored)
        other.slave.freeFMUstate(there)
        assert original[-1] != original[0]
    finally:
        ship.close()
        other.close()


# --------------------------------------------------------------------------- bad input


def refused(fmu, call, *words):
    """`call` raises fmpy's FMICallException with fmi2Error and the FMU logged an error naming `words`."""
    before = len(fmu.log())
    with pytest.raises(FMICallException) as exc:
        call()
    assert exc.value.status == 3, exc.value  # fmi2Error
    assert len(fmu.log()) > before
    errors = assert_logged_error(fmu, *words)
    print(f"{fmu.name}: {errors[-1]}")


@pytest.mark.parametrize("value, words", [(0.0, ("T_E", "> 0")), (math.nan, ("T_E", "finite")),
                                          (-1.0, ("T_E",)), (math.inf, ("T_E", "finite"))],
                         ids=["zero", "nan", "negative", "inf"])
def test_bad_parameter_value_is_refused(value, words):
    ship = Fmu("NomotoShip")
    try:
        ship.slave.setupExperiment(startTime=0.0)
        ship.slave.enterInitializationMode()
        ship.set("heading_start", 0.3)
        refused(ship, lambda: ship.set("T_E", value), *words)
        # The instance is unchanged; the FMU's policy moves it to the error state, where getReal works.
        assert ship.get("T_E") == 0.72
        assert ship.get("heading_start") == 0.3
    finally:
        ship.close()
    # A refused call of several values changes none of them, not even the valid first one.
    ship = Fmu("NomotoShip")
    try:
        ship.slave.setupExperiment(startTime=0.0)
        ship.slave.enterInitializationMode()
        refused(ship, lambda: ship.slave.setReal([ship.vr("T"), ship.vr("T_E")], [20.0, value]), *words)
        assert ship.get("T") == 10.31 and ship.get("T_E") == 0.72
    finally:
        ship.close()


def initialized_ship(steps=10):
    ship = Fmu("NomotoShip")
    ship.init(0.0, 100.0)
    ship.set("rudder_command", 0.1)
    for k in range(steps):
        ship.slave.doStep(currentCommunicationPoint=k * 0.01, communicationStepSize=0.01)
    return ship


def test_step_at_wrong_communication_point_is_refused():
    ship = initialized_ship()
    try:
        before = ship.get_reals(["time"] + OUT)
        assert before[0] == pytest.approx(0.1, abs=1e-12)
        refused(ship, lambda: ship.slave.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.01),
                "currentCommunicationPoint")
        assert ship.get_reals(["time"] + OUT) == before
    finally:
        ship.close()


def test_round_off_in_the_communication_point_is_accepted():
    # SPEC §6: masters pass k·h or running sums; ~1e-13 s of round-off is normal.
    ship = initialized_ship()
    try:
        t = sum([0.01] * 10) + 1e-13
        ship.slave.doStep(currentCommunicationPoint=t, communicationStepSize=0.01)
        assert ship.get("time") == pytest.approx(0.11, abs=1e-12)
    finally:
        ship.close()


@pytest.mark.parametrize("h", [0.0, -0.01, math.nan, math.inf])
def test_bad_step_size_is_refused(h):
    ship = initialized_ship()
    try:
        before = ship.get_reals(["time"] + OUT)
        refused(ship, lambda: ship.slave.doStep(currentCommunicationPoint=0.1, communicationStepSize=h),
                "communicationStepSize")
        assert ship.get_reals(["time"] + OUT) == before
    finally:
        ship.close()


def test_fixed_parameter_after_initialization_is_refused():
    ship = initialized_ship()
    try:
        before = ship.get_reals(["time"] + OUT)
        refused(ship, lambda: ship.set("K", -1.5), "'K'", "fixed")
        assert ship.get("K") == -0.95
        assert ship.get_reals(["time"] + OUT) == before
    finally:
        ship.close()


def test_non_finite_input_is_refused():
    ship = initialized_ship()
    try:
        refused(ship, lambda: ship.set("rudder_command", math.nan), "rudder_command")
        assert ship.get("rudder_command") == 0.1
    finally:
        ship.close()


def test_error_state_refuses_steps_until_a_state_is_restored():
    ship = initialized_ship()
    try:
        good = ship.slave.getFMUstate()
        with pytest.raises(FMICallException):
            ship.slave.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.0)
        # In the error state doStep is refused with a message naming the state ...
        refused(ship, lambda: ship.slave.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.01),
                "fmi2DoStep", "error")
        # ... and fmi2SetFMUstate brings the instance back.
        ship.slave.setFMUstate(good)
        ship.slave.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.01)
        assert ship.get("time") == pytest.approx(0.11, abs=1e-12)
        ship.slave.freeFMUstate(good)
    finally:
        ship.close()


def test_corrupt_serialized_state_is_refused():
    ship = initialized_ship()
    try:
        state = ship.slave.getFMUstate()
        blob = bytearray(ship.slave.serializeFMUstate(state))
        blob[len(blob) // 2] ^= 0xFF
        refused(ship, lambda: ship.slave.deSerializeFMUstate(bytes(blob)), "serialized state")
        ship.slave.freeFMUstate(state)
    finally:
        ship.close()


def test_wrong_guid_is_refused_at_instantiation():
    name = "ship-wrong-guid"
    with pytest.raises(Exception, match="Failed to instantiate"):
        Fmu("NomotoShip", name=name, guid="{00000000-0000-0000-0000-000000000000}")
    from helpers import LOG

    errors = [m for (inst, status, _, m) in LOG.messages if inst == name and status == "ERROR"]
    assert any("fmuGUID" in m and "00000000-0000-0000-0000-000000000000" in m for m in errors), errors
    print(errors[-1])
