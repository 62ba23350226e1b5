"""NomotoShip as a pythonfmu FMU — the Python way to export the plant, a performance peer.

The same plant as the project's Rust NomotoShip.fmu (SPEC §1) with the same
interface names (SPEC §8): input `rudder_command` (and `yaw_disturbance`),
outputs `heading`, `yaw_rate`, `rudder_angle`, the same parameters and start
values (the paper scenario: c_r = −2, a 1.5 °/s pulse at 50 s ≤ t < 51 s, no
steering-gear limits), classical RK4 with internal step 0.01 s, the command
held over the step, the step split at pulse edges and cut into equal
sub-steps no longer than `internal_step`.

Build (bench/pythonfmu_peer.py does this):

    .venv/bin/pythonfmu build -f bench/pythonfmu_ship/NomotoShip.py -d target/bench/pythonfmu
"""

import math

from pythonfmu import Boolean, DefaultExperiment, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

DEG = math.pi / 180.0

# name, start value, description (all Real parameters).
PARAMETERS = (
    ("K", -0.95, "rudder gain K (1/s)"),
    ("T", 10.31, "time constant T (s)"),
    ("alpha", 81.75, "cubic yaw damping alpha (s2/rad2)"),
    ("T_E", 0.72, "rudder servo time constant (s)"),
    ("heading_start", 10.0 * DEG, "initial heading (rad)"),
    ("yaw_rate_start", 0.0, "initial yaw rate (rad/s)"),
    ("rudder_angle_start", 0.0, "initial rudder angle (rad)"),
    ("modeling_error_heading", 0.0, "c_psi of the modelling error (1/s)"),
    ("modeling_error_yaw_rate", -2.0, "c_r of the modelling error"),
    ("modeling_error_yaw_rate3", 0.0, "c_r3 of the modelling error (s2/rad2)"),
    ("disturbance_amplitude", 1.5 * DEG, "yaw disturbance pulse amplitude (rad/s)"),
    ("disturbance_start", 50.0, "pulse on (s)"),
    ("disturbance_end", 51.0, "pulse off (s)"),
    ("rudder_limit", 35.0 * DEG, "rudder angle limit (rad)"),
    ("rudder_rate_limit", 2.3 * DEG, "rudder rate limit (rad/s)"),
    ("internal_step", 0.01, "largest internal RK4 step (s)"),
)


class NomotoShip(Fmi2Slave):
    """First-order nonlinear Nomoto ship with rudder servo (Luo & Cong 2016, eq. 3-5)."""

    description = "Nomoto ship + rudder servo (pythonfmu peer of helmsman's NomotoShip)"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=150.0, step_size=0.01)

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name, start, text in PARAMETERS:
            setattr(self, name, start)
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed, description=text))
        self.rudder_limit_enabled = False
        self.rudder_rate_limit_enabled = False
        for name in ("rudder_limit_enabled", "rudder_rate_limit_enabled"):
            self.register_variable(Boolean(name, causality=Fmi2Causality.parameter,
                                           variability=Fmi2Variability.fixed))
        self.rudder_command = 0.0
        self.yaw_disturbance = 0.0
        self.register_variable(Real("rudder_command", causality=Fmi2Causality.input,
                                    description="commanded rudder angle (rad)"))
        self.register_variable(Real("yaw_disturbance", causality=Fmi2Causality.input,
                                    description="external yaw disturbance (rad/s)"))
        self.heading = self.heading_start
        self.yaw_rate = self.yaw_rate_start
        self.rudder_angle = self.rudder_angle_start
        self.register_variable(Real("heading", causality=Fmi2Causality.output, description="psi (rad)"))
        self.register_variable(Real("yaw_rate", causality=Fmi2Causality.output, description="r (rad/s)"))
        self.register_variable(Real("rudder_angle", causality=Fmi2Causality.output, description="delta (rad)"))

    def exit_initialization_mode(self):
        self.heading = self.heading_start
        self.yaw_rate = self.yaw_rate_start
        self.rudder_angle = self.rudder_angle_start

    def derivatives(self, psi, r, delta, delta_c, w):
        if self.rudder_limit_enabled:
            delta_c = min(max(delta_c, -self.rudder_limit), self.rudder_limit)
        delta_dot = (delta_c - delta) / self.T_E
        if self.rudder_rate_limit_enabled:
            delta_dot = min(max(delta_dot, -self.rudder_rate_limit), self.rudder_rate_limit)
        error = (self.modeling_error_heading * psi + self.modeling_error_yaw_rate * r
                 + self.modeling_error_yaw_rate3 * r * r * r)
        r_dot = (self.K * delta - r - self.alpha * r * r * r - error - w) / self.T
        return r, r_dot, delta_dot

    def rk4(self, psi, r, delta, delta_c, w, h):
        k1 = self.derivatives(psi, r, delta, delta_c, w)
        k2 = self.derivatives(psi + 0.5 * h * k1[0], r + 0.5 * h * k1[1], delta + 0.5 * h * k1[2], delta_c, w)
        k3 = self.derivatives(psi + 0.5 * h * k2[0], r + 0.5 * h * k2[1], delta + 0.5 * h * k2[2], delta_c, w)
        k4 = self.derivatives(psi + h * k3[0], r + h * k3[1], delta + h * k3[2], delta_c, w)
        psi += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        r += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        delta += h / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
        if self.rudder_limit_enabled:
            delta = min(max(delta, -self.rudder_limit), self.rudder_limit)
        return psi, r, delta

    def pulse(self, t):
        return self.disturbance_amplitude if self.disturbance_start <= t < self.disturbance_end else 0.0

    def do_step(self, current_time, step_size):
        t_end = current_time + step_size
        tol = 1e-9 * max(1.0, abs(current_time))
        bounds = [current_time]
        for edge in (self.disturbance_start, self.disturbance_end):
            if current_time + tol < edge < t_end - tol and edge > bounds[-1]:
                bounds.append(edge)
        bounds.append(t_end)
        psi, r, delta = self.heading, self.yaw_rate, self.rudder_angle
        for a, b in zip(bounds, bounds[1:]):
            w = self.yaw_disturbance + self.pulse(0.5 * (a + b))
            n = max(1, math.ceil((b - a) / self.internal_step * (1.0 - 1e-9)))
            hs = (b - a) / n
            for _ in range(n):
                psi, r, delta = self.rk4(psi, r, delta, self.rudder_command, w, hs)
        if not (math.isfinite(psi) and math.isfinite(r) and math.isfinite(delta)):
            return False
        self.heading, self.yaw_rate, self.rudder_angle = psi, r, delta
        return True
