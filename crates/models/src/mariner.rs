//! Mariner-class cargo vessel: the 3-DOF (surge, sway, yaw) nonlinear
//! manoeuvring model of Chislett & Strøm-Tejsen (1965) as implemented in
//! Fossen's Marine Systems Simulator, restated in `shared/models/mariner.md`.
//!
//! State, in the source's order (`mariner.md` §2):
//!
//! ```text
//! x = [Δu, v, r, x_N, y_E, ψ, δ_h]
//! ```
//!
//! Δu is the surge speed *perturbation* about U0 (total surge speed U0 + Δu),
//! v the sway speed, r the yaw rate, (x_N, y_E) the North–East position of the
//! body origin, ψ the heading (never wrapped) and δ_h the actual rudder angle
//! in the *hydrodynamic* sign, in which a positive angle turns the bow to port.
//! The command δ_c is in the helm sign (positive turns to starboard), so the
//! servo follows −δ_c, and the actual rudder angle in the helm sign is −δ_h.
//!
//! Hydrodynamics (§3): every quantity is made non-dimensional ("prime
//! system") with the length L and the *instantaneous* total speed
//! U = √((U0 + Δu)² + v²):
//!
//! ```text
//! u' = Δu/U,  v' = v/U,  r' = r·L/U,  δ = δ_h
//! Δu̇ = (U²/L)·X'/m₁₁'
//! [v̇', ṙ']ᵀ = M'⁻¹·[Y', N']ᵀ,   v̇ = (U²/L)·v̇',   ṙ = (U²/L²)·ṙ'
//! ```
//!
//! with the polynomial forces X', Y', N' of §3.2 (tables of coefficients
//! times monomials). There are no separate
//! rigid-body Coriolis terms: they are folded into X_rv' (= m') and Y_r'
//! (= Y_r' − m'). Kinematics (§3.4) and the rudder servo (§3.5):
//!
//! ```text
//! ẋ_N = (U0 + Δu)·cos ψ − v·sin ψ,   ẏ_E = (U0 + Δu)·sin ψ + v·cos ψ,   ψ̇ = r
//! δ̇_h = clamp((−clamp(δ_c, ±δ_max) − δ_h) / 1 s, ±δ̇_max)       δ_max = 40°, δ̇_max = 5 °/s
//! ```

use crate::units::DEG_TO_RAD;
use nalgebra::{Matrix2, RowSVector, SMatrix, SVector, Vector2};
use serde::{Deserialize, Serialize};

use crate::{clamp, finite, math, positive, substep_count};

/// The state vector [Δu, v, r, x_N, y_E, ψ, δ_h] (m/s, m/s, rad/s, m, m, rad, rad).
pub type State = SVector<f64, 7>;

/// Index of Δu, the surge speed perturbation about U0, in [`State`].
pub const SURGE_PERTURBATION: usize = 0;
/// Index of the sway speed v.
pub const SWAY: usize = 1;
/// Index of the yaw rate r.
pub const YAW_RATE: usize = 2;
/// Index of the North position x_N of the body origin.
pub const NORTH: usize = 3;
/// Index of the East position y_E of the body origin.
pub const EAST: usize = 4;
/// Index of the heading ψ.
pub const HEADING: usize = 5;
/// Index of the rudder angle δ_h in the hydrodynamic sign (= −helm angle).
pub const RUDDER_HYDRO: usize = 6;

/// Largest number of internal RK4 steps one call of [`MarinerShip::step`] may
/// take; a longer communication step is refused.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// Length used for the normalisation, L (m).
pub const LENGTH: f64 = 160.93;

/// Nominal (approach) speed U0 of the source (m/s), 15.0 kn.
pub const NOMINAL_SPEED: f64 = 7.7175;

/// Time constant of the rudder servo (s): the source's "δ_c − δ" with no
/// time constant is a first-order lag with τ = 1 s.
pub const SERVO_TIME_CONSTANT: f64 = 1.0;

/// The hydrodynamic coefficients of `mariner.md` §1 and §3 in the prime system
/// (the tables' values × 10⁻⁵; x_G' is already non-dimensional).
pub mod coefficients {
    const E: f64 = 1e-5;

    /// Mass m'.
    pub const M: f64 = 798.0 * E;
    /// Yaw moment of inertia I_z'.
    pub const IZ: f64 = 39.2 * E;
    /// Longitudinal centre of gravity x_G' (negative: aft of the body origin).
    pub const XG: f64 = -0.023;

    /// Added mass X_u̇'.
    pub const X_UDOT: f64 = -42.0 * E;
    /// Added mass Y_v̇'.
    pub const Y_VDOT: f64 = -748.0 * E;
    /// Added mass Y_ṙ'.
    pub const Y_RDOT: f64 = -9.354 * E;
    /// Added mass N_v̇'.
    pub const N_VDOT: f64 = 4.646 * E;
    /// Added mass N_ṙ'.
    pub const N_RDOT: f64 = -43.8 * E;

    /// The monomials of the surge force, in the order of [`X`] (§3.2):
    /// u', u'², u'³, v'², r'², r'v', δ², u'δ², v'δ, u'v'δ.
    pub fn surge_monomials(u: f64, v: f64, r: f64, d: f64) -> [f64; 10] {
        [u, u * u, u * u * u, v * v, r * r, r * v, d * d, u * d * d, v * d, u * v * d]
    }

    /// Surge coefficients ×10⁵ in the order of [`surge_monomials`]: X_u, X_uu,
    /// X_uuu, X_vv, X_rr, X_rv (= m': it carries the rigid-body m·v·r term),
    /// X_δδ, X_uδδ, X_vδ, X_uvδ.
    pub const X: [f64; 10] = [-184.0, -110.0, -215.0, -899.0, 18.0, 798.0, -95.0, -190.0, 93.0, 93.0];

    /// The monomials of the sway force and yaw moment, in the order of
    /// [`Y`] and [`N`] (§3.2): 1, u', u'², v', v'u', r', r'u', v'³, v'²r',
    /// δ, u'δ, u'²δ, δ³, v'δ², v'²δ.
    pub fn sway_yaw_monomials(u: f64, v: f64, r: f64, d: f64) -> [f64; 15] {
        [1.0, u, u * u, v, v * u, r, r * u, v * v * v, v * v * r, d, u * d, u * u * d, d * d * d, v * d * d, v * v * d]
    }

    /// Sway coefficients ×10⁵ in the order of [`sway_yaw_monomials`]: Y₀ (single-screw
    /// asymmetry), Y₀u, Y₀uu, Y_v, Y_vu, Y_r (already Y_r' − m'), Y_ru,
    /// Y_vvv, Y_vvr, Y_δ, Y_uδ, Y_uuδ, Y_δδδ, Y_vδδ, Y_vvδ.
    pub const Y: [f64; 15] = [
        -4.0, -8.0, -4.0, -1160.0, -1160.0, -499.0, -499.0, -8078.0, 15356.0, 278.0, 556.0, 278.0, -90.0, -4.0, 1190.0,
    ];

    /// Yaw coefficients ×10⁵ in the order of [`sway_yaw_monomials`]: N₀, N₀u, …, N_vvδ.
    pub const N: [f64; 15] =
        [3.0, 6.0, 3.0, -264.0, -264.0, -166.0, -166.0, 1636.0, -5483.0, -139.0, -278.0, -139.0, 45.0, 13.0, -489.0];
}

use coefficients as c;

/// Surge inertia m₁₁' = m' − X_u̇'.
pub const M11: f64 = c::M - c::X_UDOT;

/// The prime sway–yaw inertia matrix (not symmetric, as intended):
/// M' = [[m' − Y_v̇', m'x_G' − Y_ṙ'], [m'x_G' − N_v̇', I_z' − N_ṙ']].
pub fn mass_matrix() -> Matrix2<f64> {
    Matrix2::new(c::M - c::Y_VDOT, c::M * c::XG - c::Y_RDOT, c::M * c::XG - c::N_VDOT, c::IZ - c::N_RDOT)
}

/// The prime surge force X'(u', v', r', δ_h) of §3.2: the row
/// [`coefficients::X`] times the surge monomials.
pub fn surge_force(u: f64, v: f64, r: f64, d: f64) -> f64 {
    (RowSVector::from(c::X) * SVector::from(c::surge_monomials(u, v, r, d)))[0] * 1e-5
}

/// The prime sway force and yaw moment [Y', N']ᵀ = C·m(u', v', r', δ_h) of
/// §3.2, C the 2 × 15 table of [`coefficients::Y`] and [`coefficients::N`].
pub fn sway_yaw_forces(u: f64, v: f64, r: f64, d: f64) -> Vector2<f64> {
    let table = SMatrix::<f64, 2, 15>::from_rows(&[RowSVector::from(c::Y), RowSVector::from(c::N)]) * 1e-5;
    table * SVector::from(c::sway_yaw_monomials(u, v, r, d))
}

/// Parameters of the ship and its steering gear.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MarinerParams {
    /// Nominal speed U0 (m/s): the self-propelled equilibrium speed built into
    /// the model (X'(0, 0, 0, 0) = 0; there is no engine input).
    pub u0: f64,
    /// Rudder angle limit δ_max (rad) applied to the command; 40° in the source.
    pub rudder_limit: f64,
    /// Rudder rate limit δ̇_max (rad/s); 5 °/s in the source.
    pub rudder_rate_limit: f64,
    /// Largest internal RK4 step (s); each communication step is cut into
    /// equal sub-steps no longer than this.
    pub internal_step: f64,
}

impl Default for MarinerParams {
    /// The source's values: U0 = 7.7175 m/s, 40°, 5 °/s; RK4 at 0.05 s as in
    /// the reference results of `mariner.md` §5–§6.
    fn default() -> Self {
        Self {
            u0: NOMINAL_SPEED,
            rudder_limit: 40.0 * DEG_TO_RAD,
            rudder_rate_limit: 5.0 * DEG_TO_RAD,
            internal_step: 0.05,
        }
    }
}

impl MarinerParams {
    /// Checks that the parameters describe a ship that can be integrated; the
    /// message names the offending parameter.
    pub fn validate(&self) -> Result<(), String> {
        positive("U0", self.u0)?;
        positive("rudder_limit", self.rudder_limit)?;
        positive("rudder_rate_limit", self.rudder_rate_limit)?;
        positive("internal_step", self.internal_step)?;
        Ok(())
    }

    /// The state derivative ẋ for the helm-sign command δ_c, and the total
    /// speed U at `x`.
    pub fn derivatives(&self, x: &State, delta_c: f64) -> (State, f64) {
        let (du, v, r, psi, delta) = (x[SURGE_PERTURBATION], x[SWAY], x[YAW_RATE], x[HEADING], x[RUDDER_HYDRO]);
        let u = self.u0 + du;
        let speed = math::hypot(u, v);

        // Prime system with the instantaneous speed (pitfall 4).
        let (u_p, v_p, r_p) = (du / speed, v / speed, r * LENGTH / speed);
        let x_p = surge_force(u_p, v_p, r_p, delta);
        let yn_p = sway_yaw_forces(u_p, v_p, r_p, delta);

        // Dynamics (§3.3): Δu̇' = X'/m₁₁', [v̇', ṙ'] = M'⁻¹·[Y', N'].
        let acc_p = mass_matrix().try_inverse().map_or(Vector2::repeat(f64::NAN), |m_inv| m_inv * yn_p);
        let scale = speed * speed / LENGTH;
        let du_dot = scale * x_p / M11;
        let v_dot = scale * acc_p[0];
        let r_dot = scale / LENGTH * acc_p[1];

        // Kinematics (§3.4).
        let (sin, cos) = math::sin_cos(psi);
        let north_dot = u * cos - v * sin;
        let east_dot = u * sin + v * cos;

        // Servo (§3.5): the hydrodynamic sign follows the negated, clamped
        // helm command through a 1 s lag, rate-limited.
        let target = -clamp(delta_c, -self.rudder_limit, self.rudder_limit);
        let delta_dot = clamp((target - delta) / SERVO_TIME_CONSTANT, -self.rudder_rate_limit, self.rudder_rate_limit);

        (State::from([du_dot, v_dot, r_dot, north_dot, east_dot, r, delta_dot]), speed)
    }
}

/// One classical RK4 step of the model with δ_c held constant.
fn rk4(p: &MarinerParams, x: &State, h: f64, delta_c: f64) -> State {
    let f = |x: &State| p.derivatives(x, delta_c).0;
    let k1 = f(x);
    let k2 = f(&(x + k1 * (0.5 * h)));
    let k3 = f(&(x + k2 * (0.5 * h)));
    let k4 = f(&(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// The ship: parameters and the state at the current time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MarinerShip {
    /// Speed and steering-gear parameters.
    pub params: MarinerParams,
    /// [Δu, v, r, x_N, y_E, ψ, δ_h] in the order of [`State`].
    pub state: [f64; 7],
}

impl MarinerShip {
    /// A ship with the given parameters and state [Δu, v, r, x_N, y_E, ψ, δ_h].
    pub fn new(params: MarinerParams, state: [f64; 7]) -> Self {
        Self { params, state }
    }

    /// Sailing straight at U0 from the origin, heading North, rudder amidships
    /// (`mariner.md` §6, start A).
    pub fn at_rest_state() -> [f64; 7] {
        [0.0; 7]
    }

    /// The state as a vector.
    pub fn state_vector(&self) -> State {
        State::from(self.state)
    }

    /// State derivative and total speed at the current state for command δ_c.
    pub fn derivatives(&self, delta_c: f64) -> (State, f64) {
        self.params.derivatives(&self.state_vector(), delta_c)
    }

    /// Heading ψ (rad), unwrapped.
    pub fn heading(&self) -> f64 {
        self.state[HEADING]
    }

    /// Yaw rate r (rad/s).
    pub fn yaw_rate(&self) -> f64 {
        self.state[YAW_RATE]
    }

    /// Actual rudder angle in the helm sign (rad): −δ_h.
    pub fn rudder_angle(&self) -> f64 {
        -self.state[RUDDER_HYDRO]
    }

    /// North position of the body origin (m).
    pub fn north(&self) -> f64 {
        self.state[NORTH]
    }

    /// East position of the body origin (m).
    pub fn east(&self) -> f64 {
        self.state[EAST]
    }

    /// Total surge speed U0 + Δu (m/s).
    pub fn surge_speed(&self) -> f64 {
        self.params.u0 + self.state[SURGE_PERTURBATION]
    }

    /// Sway speed v (m/s).
    pub fn sway_speed(&self) -> f64 {
        self.state[SWAY]
    }

    /// Total speed U = √((U0 + Δu)² + v²) (m/s).
    pub fn speed(&self) -> f64 {
        math::hypot(self.surge_speed(), self.sway_speed())
    }

    /// Course over ground χ = ψ + atan2(v, U0 + Δu) (rad), unwrapped like ψ.
    pub fn course_over_ground(&self) -> f64 {
        self.heading() + math::atan2(self.sway_speed(), self.surge_speed())
    }

    /// Checks the parameters and that the state is finite and the rudder
    /// within its limit (e.g. after deserialising a saved state).
    pub fn validate_state(&self) -> Result<(), String> {
        self.params.validate()?;
        const NAMES: [&str; 7] =
            ["surge_perturbation", "sway_speed", "yaw_rate", "north", "east", "heading", "rudder_angle"];
        for (name, v) in NAMES.iter().zip(self.state) {
            if !v.is_finite() {
                return Err(format!("state {name} = {v} is not finite"));
            }
        }
        if self.rudder_angle().abs() > self.params.rudder_limit * (1.0 + 1e-12) {
            return Err(format!(
                "state rudder_angle = {} lies outside rudder_limit = {}",
                self.rudder_angle(),
                self.params.rudder_limit
            ));
        }
        if self.surge_speed() <= 0.0 {
            return Err(format!("state surge speed U0 + Δu = {} must be > 0", self.surge_speed()));
        }
        Ok(())
    }

    /// Refuses a communication step that is not finite and positive or that
    /// would need more than [`MAX_SUBSTEPS`] internal steps.
    pub fn check_step(&self, h: f64) -> Result<(), String> {
        crate::check_substeps(h, self.params.internal_step, MAX_SUBSTEPS)
    }

    /// Advances the ship by `h` with classical RK4, the helm-sign rudder
    /// command held constant (zero-order hold). The step is cut into equal
    /// sub-steps no longer than `internal_step`, so any communication step is
    /// covered exactly. On error the ship is unchanged.
    pub fn step(&mut self, h: f64, rudder_command: f64) -> Result<(), String> {
        let p = &self.params;
        p.validate()?;
        self.check_step(h)?;
        finite("input rudder_command", rudder_command).map_err(|e| e.replacen("parameter ", "", 1))?;
        let n = substep_count(h, p.internal_step);
        let hs = h / n as f64;
        let mut x = self.state_vector();
        for i in 0..n {
            x = rk4(p, &x, hs, rudder_command);
            if !x.iter().all(|v| v.is_finite()) {
                return Err(format!(
                    "state became non-finite after {} of {n} internal steps: {:?}",
                    i + 1,
                    x.as_slice()
                ));
            }
        }
        if p.u0 + x[SURGE_PERTURBATION] <= 0.0 {
            return Err(format!("the ship stopped (surge speed {} m/s): the model is invalid", p.u0 + x[0]));
        }
        self.state = x.into();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const D: f64 = DEG_TO_RAD;

    fn ship(state: [f64; 7]) -> MarinerShip {
        MarinerShip::new(MarinerParams::default(), state)
    }

    /// Relative agreement to `tol` (absolute below 1e-12).
    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-12)
    }

    fn assert_derivative(state: [f64; 7], delta_c_deg: f64, expected: [f64; 7], speed: Option<f64>) {
        let (dx, u) = ship(state).derivatives(delta_c_deg * D);
        for i in 0..7 {
            assert!(
                close(dx[i], expected[i], 1e-9),
                "state {state:?}, δc {delta_c_deg}°: component {i} = {:.10e}, expected {:.10e}",
                dx[i],
                expected[i]
            );
        }
        if let Some(s) = speed {
            assert!(close(u, s, 1e-10), "U = {u}, expected {s}");
        }
    }

    #[test]
    fn mass_matrix_is_the_spec_s() {
        let m = mass_matrix();
        let e = 1e-5;
        println!("det M' = {:e}", m.determinant());
        for (got, want) in [(m[(0, 0)], 1546.0), (m[(0, 1)], -9.0), (m[(1, 0)], -23.0), (m[(1, 1)], 83.0)] {
            assert!(close(got, want * e, 1e-12), "{got} vs {}", want * e);
        }
        assert!(close(m.determinant(), 1.28111e-5, 1e-9), "det {}", m.determinant());
        assert!(close(M11, 840.0 * e, 1e-12));
    }

    #[test]
    fn speed_coupled_coefficients_factor_exactly() {
        // (Y₀ + Y₀u·u + Y₀uu·u²) = Y₀(1+u)², (Y_v + Y_vu·u) = Y_v(1+u), … and for N.
        for u in [-0.3, -0.1, 0.0, 0.05, 0.2] {
            let (lin, quad) = (1.0 + u, (1.0 + u) * (1.0 + u));
            for k in [c::Y, c::N] {
                assert!(close(k[0] + k[1] * u + k[2] * u * u, k[0] * quad, 1e-12), "Y₀/N₀ at u' = {u}");
                assert!(close(k[3] + k[4] * u, k[3] * lin, 1e-12), "Y_v/N_v at u' = {u}");
                assert!(close(k[5] + k[6] * u, k[5] * lin, 1e-12), "Y_r/N_r at u' = {u}");
                assert!(close(k[9] + k[10] * u + k[11] * u * u, k[9] * quad, 1e-12), "Y_δ/N_δ at u' = {u}");
            }
        }
        // The table is applied as written: the linear derivatives of §8.
        let zero = sway_yaw_forces(0.0, 0.0, 0.0, 0.0);
        let dv = (sway_yaw_forces(0.0, 1e-6, 0.0, 0.0) - zero) / 1e-6;
        let dr = (sway_yaw_forces(0.0, 0.0, 1e-6, 0.0) - zero) / 1e-6;
        let dd = (sway_yaw_forces(0.0, 0.0, 0.0, 1e-6) - zero) / 1e-6;
        for (got, want) in [(dv, [-1160.0, -264.0]), (dr, [-499.0, -166.0]), (dd, [278.0, -139.0])] {
            assert!(close(got[0], want[0] * 1e-5, 1e-6) && close(got[1], want[1] * 1e-5, 1e-6), "{got:?}");
        }
        assert!(close(zero[0], -4e-5, 1e-12) && close(zero[1], 3e-5, 1e-12), "Y₀, N₀: {zero:?}");
        assert_eq!(surge_force(0.0, 0.0, 0.0, 0.0), 0.0, "U0 is the self-propelled equilibrium");
    }

    #[test]
    fn derivative_test_vectors_of_section_5() {
        let z = [0.0; 7];
        let base = [0.0, -8.8110909304e-04, 8.1606032497e-05, 7.7175, 0.0, 0.0, 0.0];
        assert_derivative(z, 0.0, base, Some(7.7175));
        let mut rate_limited = base;
        rate_limited[6] = -8.7266462600e-02;
        assert_derivative(z, 10.0, rate_limited, None);
        assert_derivative(
            [-0.5, 0.3, 0.004, 100.0, -50.0, 0.7, -0.2],
            25.0,
            [
                3.7956317389e-03,
                -2.8482796942e-02,
                -4.9864267639e-06,
                5.3269831806,
                4.8790938138,
                4.0e-03,
                -8.7266462600e-02,
            ],
            Some(7.2237321552),
        );
        assert_derivative(
            [-1.7, -0.73, 0.0108, 0.0, 0.0, 2.0, -0.6109],
            35.0,
            [
                -5.6115986011e-04,
                -6.0565273556e-04,
                3.2742410558e-05,
                -1.8403764673,
                5.7754844566,
                1.08e-02,
                3.4761801985e-05,
            ],
            Some(6.0616174615),
        );
        // Command clamped to 40°.
        assert_derivative(
            [0.2, 0.1, -0.002, 0.0, 0.0, -0.3, 0.5],
            -45.0,
            [
                -1.3724810006e-02,
                3.2765479372e-02,
                -1.7150785195e-03,
                7.5934286733,
                -2.2442475873,
                -2.0e-03,
                8.7266462600e-02,
            ],
            None,
        );
    }

    #[test]
    fn trajectory_checkpoints_of_section_5() {
        // 35° starboard step from the zero state, RK4 at 0.05 s.
        let checkpoints: [(f64, [f64; 7]); 4] = [
            (10.0, [-0.081715, -0.301481, 0.010685, 76.9507, -0.1472, 0.043530, -0.609267]),
            (60.0, [-1.145098, -0.969508, 0.014152, 407.0288, 110.9821, 0.862987, -0.610865]),
            (120.0, [-1.603805, -0.804337, 0.011588, 572.7575, 443.8349, 1.615509, -0.610865]),
            (300.0, [-1.750878, -0.730219, 0.010823, -155.9411, 1003.3439, 3.593625, -0.610865]),
        ];
        let mut s = ship(MarinerShip::at_rest_state());
        let mut t = 0.0;
        for (tc, want) in checkpoints {
            while t < tc - 1e-9 {
                s.step(0.05, 35.0 * D).unwrap();
                t += 0.05;
            }
            for (i, (got, want)) in s.state.iter().zip(want).enumerate() {
                // The spec prints 6 decimals (4 for positions).
                let tol = if i == NORTH || i == EAST { 1e-4 } else { 1e-6 };
                assert!((got - want).abs() <= tol, "t = {tc}: component {i} = {got}, expected {want}");
            }
        }
    }

    #[test]
    fn positive_helm_turns_to_starboard_and_the_rudder_output_is_in_helm_sign() {
        let mut s = ship(MarinerShip::at_rest_state());
        s.step(20.0, 10.0 * D).unwrap();
        assert!(s.yaw_rate() > 0.0 && s.heading() > 0.0 && s.east() > 0.0);
        assert!((s.rudder_angle() - 10.0 * D).abs() < 0.01 * D, "rudder {}", s.rudder_angle() / D);
        assert!(s.state[RUDDER_HYDRO] < 0.0, "the state holds the hydrodynamic sign");
        assert!(s.speed() < NOMINAL_SPEED && s.course_over_ground() != s.heading());
    }

    #[test]
    fn servo_slews_at_5_deg_per_s_then_lags_with_1_s() {
        // 0 → 35° reaches 34.9° after 9.9 s; 0 → 10° reaches 9.9° after 4.9 s (§3.5).
        for (cmd, t, want) in [(35.0, 9.9, 34.9), (10.0, 4.9, 9.9)] {
            let mut s = ship(MarinerShip::at_rest_state());
            s.step(t, cmd * D).unwrap();
            assert!((s.rudder_angle() / D - want).abs() < 0.01, "{cmd}°: {} after {t} s", s.rudder_angle() / D);
        }
        let mut s = ship(MarinerShip::at_rest_state());
        s.step(3.0, 35.0 * D).unwrap();
        assert!((s.rudder_angle() / D - 15.0).abs() < 1e-9, "{}", s.rudder_angle() / D);
        // A command beyond the stop is clamped to 40°.
        s.step(60.0, 90.0 * D).unwrap();
        assert!(s.rudder_angle() <= 40.0 * D && s.rudder_angle() > 39.99 * D);
    }

    #[test]
    fn zero_rudder_drifts_to_starboard_at_0_170_deg_per_s() {
        // Pitfall 7: the single-screw asymmetry turns the ship with zero rudder.
        let mut s = ship(MarinerShip::at_rest_state());
        s.step(2000.0, 0.0).unwrap();
        assert!((s.yaw_rate() / D - 0.170).abs() < 0.0015, "r = {} deg/s", s.yaw_rate() / D);
        let mut s = ship(MarinerShip::at_rest_state());
        s.step(100.0, 0.0).unwrap();
        assert!((s.heading() / D - 8.1).abs() < 0.06, "ψ(100 s) = {} deg", s.heading() / D);
    }

    #[test]
    fn any_step_pattern_covers_the_same_trajectory() {
        let base = ship(MarinerShip::at_rest_state());
        // One 10 s step takes exactly the 200 sub-steps of 0.05 s.
        let mut a = base.clone();
        let mut b = base.clone();
        a.step(10.0, 20.0 * D).unwrap();
        for _ in 0..200 {
            b.step(0.05, 20.0 * D).unwrap();
        }
        let d = (a.state_vector() - b.state_vector()).amax();
        assert!(d < 1e-9, "one 10 s step vs 200 steps of 0.05 s: {d}");
        // Irregular steps against a fine integration: RK4 error only.
        let pattern = [0.013, 0.2, 0.037, 1.0, 0.75];
        let mut c = base.clone();
        let mut total = 0.0;
        for h in pattern.iter().cycle().take(40) {
            c.step(*h, 20.0 * D).unwrap();
            total += h;
        }
        let mut fine = MarinerShip { params: MarinerParams { internal_step: 0.001, ..Default::default() }, ..base };
        fine.step(total, 20.0 * D).unwrap();
        let e = (c.state_vector() - fine.state_vector()).amax();
        assert!(e < 1e-6, "irregular steps vs RK4 at 0.001 s over {total} s: {e}");
        assert!(c.heading() > 2.0 * D && c.yaw_rate() > 0.5 * D, "the ship turned: ψ = {}", c.heading() / D);
    }

    #[test]
    fn bad_input_is_refused_and_changes_nothing() {
        let mut s = ship(MarinerShip::at_rest_state());
        s.step(1.0, 5.0 * D).unwrap();
        let before = s.clone();
        for h in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
            assert!(s.step(h, 0.0).is_err(), "h = {h}");
        }
        assert!(s.check_step(50_000.0).is_ok());
        let err = s.check_step(50_000.05).unwrap_err();
        assert!(err.contains("1000001"), "{err}");
        s = before.clone();
        assert!(s.step(0.1, f64::NAN).unwrap_err().contains("rudder_command"));
        assert_eq!(s, before);
        for (name, f) in [
            ("U0", (|p: &mut MarinerParams| p.u0 = 0.0) as fn(&mut MarinerParams)),
            ("rudder_limit", |p| p.rudder_limit = -1.0),
            ("rudder_rate_limit", |p| p.rudder_rate_limit = f64::NAN),
            ("internal_step", |p| p.internal_step = 0.0),
        ] {
            let mut bad = before.clone();
            f(&mut bad.params);
            let snapshot = format!("{bad:?}");
            let e = bad.step(0.1, 0.0).unwrap_err();
            assert!(e.contains(name), "{e}");
            assert_eq!(format!("{bad:?}"), snapshot);
        }
        let mut stopped = ship([-NOMINAL_SPEED, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(stopped.validate_state().is_err());
        let snapshot = format!("{stopped:?}");
        assert!(stopped.step(0.1, 0.0).is_err());
        assert_eq!(format!("{stopped:?}"), snapshot);
        let mut wild = ship(MarinerShip::at_rest_state());
        wild.state[RUDDER_HYDRO] = 50.0 * D;
        assert!(wild.validate_state().unwrap_err().contains("rudder_limit"));
    }
}
