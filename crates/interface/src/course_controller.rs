//! `CourseController`: the three control laws of SPEC §2 (SVM + L2-gain, PD,
//! SVM + inverse dynamic compensation) and law 4 (SVM + L2-gain by
//! command-filtered backstepping), chosen by the Integer parameter `law`.
//!
//! Timing (SPEC §8): `rudder_command` has direct feedthrough — after the inputs
//! are set at t_k it is δ_c(t_k) from those inputs and the internal state as of
//! t_k; `fmi2DoStep(t_k, h)` then advances the tuning law with the t_k values.

use fmi2::{DefaultExperiment, Model, ModelInfo, Variable as V, units};
use models::{ControllerInputs, ControllerOutputs, ControllerParams, CourseController, Law};
use serde::{Deserialize, Serialize};

const HEADING_DESIRED: u32 = 1;
const YAW_RATE_DESIRED: u32 = 2;
const YAW_ACCEL_DESIRED: u32 = 3;
const HEADING: u32 = 4;
const YAW_RATE: u32 = 5;
const RUDDER_ANGLE: u32 = 6;
const RUDDER_COMMAND: u32 = 10;
const ALPHA1: u32 = 11;
const ALPHA2: u32 = 12;
const BETA1: u32 = 13;
const BETA2: u32 = 14;
const E: u32 = 15;
const ZETA: u32 = 16;
const XI: u32 = 17;
const V1: u32 = 18;
const DELTA_D: u32 = 19;
const LAMBDA: u32 = 20;
const LAMBDA1: u32 = 21;
const LAMBDA2: u32 = 22;
const SIGMA: u32 = 23;
const EPS1: u32 = 24;
const EPS2: u32 = 25;
const K1: u32 = 26;
const K2: u32 = 27;
const MU1: u32 = 28;
const R2: u32 = 29;
const K: u32 = 30;
const T: u32 = 31;
const ALPHA: u32 = 32;
const T_E: u32 = 33;
const COMMAND_LIMIT: u32 = 34;
const SVM_ENABLED: u32 = 40;
const LITERAL_PD_SIGN: u32 = 41;
const LITERAL_ZETA: u32 = 42;
const COMMAND_LIMIT_ENABLED: u32 = 43;
const SVM_DICTIONARY: u32 = 44;
const LAW: u32 = 50;
const SVM_TERM_ALPHA: u32 = 60;
const SVM_TERM_BETA: u32 = 61;
const DELTA_FILTERED: u32 = 62;
const CHI1: u32 = 63;
const CHI2: u32 = 64;
const YAW_RATE_COMMAND: u32 = 65;
const SVM_RATE_SCALE: u32 = 70;
const SVM_ACCEL_SCALE: u32 = 71;
const FILTER_RUDDER_LIMIT: u32 = 72;
const FILTER_RUDDER_RATE_LIMIT: u32 = 73;
const FILTER_OMEGA: u32 = 74;
const FILTER_MARGIN: u32 = 75;
const HEADING_WEIGHT: u32 = 76;

const DEG: f64 = std::f64::consts::PI / 180.0;
const ALL_INPUTS: &[u32] = &[HEADING_DESIRED, YAW_RATE_DESIRED, YAW_ACCEL_DESIRED, HEADING, YAW_RATE, RUDDER_ANGLE];
const FEEDTHROUGH_AND_PARAMETERS: &[u32] = &[
    HEADING_DESIRED,
    YAW_RATE_DESIRED,
    YAW_ACCEL_DESIRED,
    HEADING,
    YAW_RATE,
    RUDDER_ANGLE,
    LAW,
    LAMBDA,
    LAMBDA1,
    LAMBDA2,
    SIGMA,
    EPS1,
    EPS2,
    K1,
    K2,
    MU1,
    R2,
    K,
    T,
    ALPHA,
    T_E,
    COMMAND_LIMIT,
    SVM_ENABLED,
    LITERAL_PD_SIGN,
    LITERAL_ZETA,
    COMMAND_LIMIT_ENABLED,
    SVM_DICTIONARY,
    SVM_RATE_SCALE,
    SVM_ACCEL_SCALE,
    FILTER_RUDDER_LIMIT,
    FILTER_RUDDER_RATE_LIMIT,
    FILTER_OMEGA,
    FILTER_MARGIN,
    HEADING_WEIGHT,
];

const fn input(name: &'static str, vr: u32, description: &'static str, unit: fmi2::Unit) -> V {
    V::real(name, vr, description).input().unit(unit).start(0.0)
}

/// An output computed from the inputs at t_k (direct feedthrough).
const fn feedthrough(name: &'static str, vr: u32, description: &'static str, deps: &'static [u32]) -> V {
    V::real(name, vr, description).output().depends_on(deps).initially_depends_on(FEEDTHROUGH_AND_PARAMETERS)
}

/// A Lagrangian factor: internal state, changes only in fmi2DoStep.
const fn factor(name: &'static str, vr: u32, description: &'static str) -> V {
    V::real(name, vr, description).output().discrete().initially_depends_on(&[])
}

const fn gain(name: &'static str, vr: u32, description: &'static str, start: f64) -> V {
    V::real(name, vr, description).tunable().start(start)
}

static VARIABLES: [V; 51] = [
    V::time(0),
    input("heading_desired", HEADING_DESIRED, "Desired heading ψ_d", units::RAD),
    input("yaw_rate_desired", YAW_RATE_DESIRED, "Desired yaw rate r_d = ψ_d'", units::RAD_PER_S),
    input("yaw_accel_desired", YAW_ACCEL_DESIRED, "Desired yaw acceleration a_d = ψ_d''", units::RAD_PER_S2),
    input("heading", HEADING, "Measured heading ψ", units::RAD),
    input("yaw_rate", YAW_RATE, "Measured yaw rate r", units::RAD_PER_S),
    input("rudder_angle", RUDDER_ANGLE, "Measured rudder angle δ", units::RAD),
    feedthrough("rudder_command", RUDDER_COMMAND, "Commanded rudder angle δ_c(t_k)", ALL_INPUTS).unit(units::RAD),
    factor("alpha1", ALPHA1, "Lagrangian factor α'_1 of the ζ channel (eq. 33)"),
    factor("alpha2", ALPHA2, "Lagrangian factor α'_2 of the ζ channel (eq. 33)"),
    factor("beta1", BETA1, "Lagrangian factor β'_1 of the ξ channel (eq. 33)"),
    factor("beta2", BETA2, "Lagrangian factor β'_2 of the ξ channel (eq. 33)"),
    feedthrough("e", E, "Heading error e = ψ_d − ψ", &[HEADING_DESIRED, HEADING]).unit(units::RAD),
    feedthrough(
        "zeta",
        ZETA,
        "Filtered error ζ = ė + λ·e (eq. 14)",
        &[HEADING_DESIRED, YAW_RATE_DESIRED, HEADING, YAW_RATE],
    )
    .unit(units::RAD_PER_S),
    feedthrough("xi", XI, "Virtual-control error ξ = δ_d − δ (eq. 16)", ALL_INPUTS).unit(units::RAD),
    feedthrough("V1", V1, "Lyapunov function V1 = ½e² + ½T·ζ² + ½T_E·ξ² (eq. 19)", ALL_INPUTS),
    feedthrough("delta_d", DELTA_D, "Virtual control δ_d (desired rudder angle, eq. 16)", ALL_INPUTS).unit(units::RAD),
    gain("lambda", LAMBDA, "λ of ζ = ė + λ·e (eq. 14)", 0.1).unit(units::PER_S),
    gain("lambda1", LAMBDA1, "λ1, gain of the ζ channel (eq. 30)", 2.0),
    gain("lambda2", LAMBDA2, "λ2, gain of the ξ channel (eq. 30)", 2.0),
    gain("sigma", SIGMA, "σ, width of the Gaussian kernel (eq. 46), > 0", 0.4356),
    gain("eps1", EPS1, "ε1, learning rate of the tuning law (eq. 33)", 0.1),
    gain("eps2", EPS2, "ε2, leakage rate of the tuning law (eq. 33)", 0.1),
    gain("k1", K1, "k1, heading-error gain of the PD law (eq. 50)", 5.0),
    gain("k2", K2, "k2, yaw-rate-error gain of the PD law (eq. 50)", 50.0).unit(units::S),
    gain("mu1", MU1, "μ1, L2-gain attenuation level (eq. 51), > 0", 0.25),
    gain("r2", R2, "r2, weight of ė in the evaluation signal (eq. 51)", 1.0),
    gain("K", K, "Nominal rudder gain K of the design model", -0.95).unit(units::PER_S),
    gain("T", T, "Nominal time constant T of the design model", 10.31).unit(units::S),
    gain("alpha", ALPHA, "Nominal cubic coefficient α of the design model", 81.75).unit(units::S2_PER_RAD2),
    gain("T_E", T_E, "Nominal rudder servo time constant T_E", 0.72).unit(units::S),
    gain("command_limit", COMMAND_LIMIT, "Clamp of δ_c when command_limit_enabled", 35.0 * DEG).unit(units::RAD),
    V::boolean("svm_enabled", SVM_ENABLED, "Include the SVM terms Σα'k and Σβ'k (false: ablation)")
        .tunable()
        .bool_start(true),
    V::boolean(
        "literal_pd_sign",
        LITERAL_PD_SIGN,
        "PD as printed (+k1·e + k2·ė): positive feedback for K < 0, diverges",
    )
    .parameter()
    .bool_start(false),
    V::boolean(
        "literal_zeta_in_command",
        LITERAL_ZETA,
        "Eq. (30)/(31) as printed: λ2·T_E·ζ instead of the ξ the stability proof needs",
    )
    .parameter()
    .bool_start(false),
    V::boolean("command_limit_enabled", COMMAND_LIMIT_ENABLED, "Clamp δ_c to ±command_limit")
        .tunable()
        .bool_start(false),
    V::integer(
        "law",
        LAW,
        "Control law: 1 = SVM + L2-gain, 2 = PD, 3 = SVM + inverse dynamic compensation, 4 = SVM + L2-gain with command filters (saturation-aware)",
    )
    .parameter()
    .int_start(1, 1, 4),
    V::boolean(
        "svm_dictionary",
        SVM_DICTIONARY,
        "Support vectors: false = x(k−1), x(k−2) of [e, ė] (eq. 48); true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s]",
    )
    .parameter()
    .bool_start(false),
    feedthrough("svm_term_alpha", SVM_TERM_ALPHA, "SVM term Σα'·k of the heading channel", ALL_INPUTS),
    feedthrough("svm_term_beta", SVM_TERM_BETA, "SVM term Σβ'·k of the servo channel", ALL_INPUTS).unit(units::RAD),
    feedthrough("delta_filtered", DELTA_FILTERED, "Law 4: filtered desired rudder δ_f (C6); else δ_d", ALL_INPUTS)
        .unit(units::RAD),
    feedthrough("chi1", CHI1, "Law 4: compensating signal χ1 (C7)", ALL_INPUTS).unit(units::RAD),
    feedthrough("chi2", CHI2, "Law 4: compensating signal χ2 (C7)", ALL_INPUTS).unit(units::RAD_PER_S),
    feedthrough("yaw_rate_command", YAW_RATE_COMMAND, "Law 4: filtered yaw-rate command r_c (C2); else r_d + λe", ALL_INPUTS)
        .unit(units::RAD_PER_S),
    gain("svm_rate_scale", SVM_RATE_SCALE, "r_s, yaw-rate scale of the SVM dictionary, > 0", 0.05)
        .unit(units::RAD_PER_S),
    gain("svm_accel_scale", SVM_ACCEL_SCALE, "a_s, yaw-acceleration scale of the SVM dictionary, > 0", 0.005)
        .unit(units::RAD_PER_S2),
    gain("filter_rudder_limit", FILTER_RUDDER_LIMIT, "Law 4: magnitude limit M of the rudder command filter", 32.0 * DEG)
        .unit(units::RAD),
    gain(
        "filter_rudder_rate_limit",
        FILTER_RUDDER_RATE_LIMIT,
        "Law 4: rate limit R of the rudder command filter",
        2.0 * DEG,
    )
    .unit(units::RAD_PER_S),
    gain("filter_omega", FILTER_OMEGA, "Law 4: natural frequency ω_f of the command filters, > 0", 10.0)
        .unit(units::PER_S),
    gain("filter_margin", FILTER_MARGIN, "Law 4: share ρ ∈ (0, 1] of M, R the yaw-rate command may use", 0.8),
    gain("heading_weight", HEADING_WEIGHT, "Law 4: weight w > 0 of the heading term of the Lyapunov function (C10)", 0.35),
];

/// CourseController as an FMU: the controller, its held inputs, and a cache of
/// the outputs at the current inputs (recomputed after any set or step).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CourseControllerFmu {
    controller: CourseController,
    inputs: ControllerInputs,
    #[serde(skip)]
    cache: Option<ControllerOutputs>,
}

fn set_param(p: &mut ControllerParams, vr: u32, v: f64) {
    match vr {
        LAMBDA => p.lambda = v,
        LAMBDA1 => p.lambda1 = v,
        LAMBDA2 => p.lambda2 = v,
        SIGMA => p.sigma = v,
        EPS1 => p.eps1 = v,
        EPS2 => p.eps2 = v,
        K1 => p.k1 = v,
        K2 => p.k2 = v,
        MU1 => p.mu1 = v,
        R2 => p.r2 = v,
        K => p.k = v,
        T => p.t = v,
        ALPHA => p.alpha = v,
        T_E => p.t_e = v,
        COMMAND_LIMIT => p.command_limit = v,
        SVM_RATE_SCALE => p.svm_rate_scale = v,
        SVM_ACCEL_SCALE => p.svm_accel_scale = v,
        FILTER_RUDDER_LIMIT => p.filter_rudder_limit = v,
        FILTER_RUDDER_RATE_LIMIT => p.filter_rudder_rate_limit = v,
        FILTER_OMEGA => p.filter_omega = v,
        FILTER_MARGIN => p.filter_margin = v,
        HEADING_WEIGHT => p.heading_weight = v,
        _ => {}
    }
}

impl CourseControllerFmu {
    fn outputs(&mut self) -> &ControllerOutputs {
        self.cache.get_or_insert_with(|| self.controller.outputs(&self.inputs))
    }
}

impl Model for CourseControllerFmu {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "CourseController",
        description: "Ship course-keeping controller of Luo & Cong (2016): SVM + L2-gain, PD, SVM + inverse dynamic compensation, and a saturation-aware SVM + L2-gain law",
        version: crate::VERSION,
        author: crate::AUTHOR,
        variables: &VARIABLES,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 150.0, step_size: 0.01 },
        documentation: include_str!("../doc/CourseController.html"),
    };

    fn instantiate() -> Self {
        CourseControllerFmu {
            controller: CourseController::new(ControllerParams::default()),
            inputs: ControllerInputs::default(),
            cache: None,
        }
    }

    fn check_real(&self, vr: u32, v: f64) -> Result<(), String> {
        if vr < RUDDER_COMMAND {
            return Ok(()); // an input: the layer has checked it is finite
        }
        let mut p = self.controller.params.clone();
        set_param(&mut p, vr, v);
        p.validate()
    }

    fn check_integer(&self, vr: u32, v: i32) -> Result<(), String> {
        match (vr, Law::from_i32(v)) {
            (LAW, None) => {
                Err("law must be 1 (SVM + L2-gain), 2 (PD), 3 (SVM + inverse dynamic compensation) or 4 (SVM + L2-gain with command filters)".into())
            }
            _ => Ok(()),
        }
    }

    fn set_real(&mut self, vr: u32, v: f64) {
        self.cache = None;
        let i = &mut self.inputs;
        match vr {
            HEADING_DESIRED => i.heading_desired = v,
            YAW_RATE_DESIRED => i.yaw_rate_desired = v,
            YAW_ACCEL_DESIRED => i.yaw_accel_desired = v,
            HEADING => i.heading = v,
            YAW_RATE => i.yaw_rate = v,
            RUDDER_ANGLE => i.rudder_angle = v,
            _ => set_param(&mut self.controller.params, vr, v),
        }
    }

    fn set_integer(&mut self, vr: u32, v: i32) {
        self.cache = None;
        if let (LAW, Some(law)) = (vr, Law::from_i32(v)) {
            self.controller.params.law = law;
        }
    }

    fn set_boolean(&mut self, vr: u32, v: bool) {
        self.cache = None;
        let p = &mut self.controller.params;
        match vr {
            SVM_ENABLED => p.svm_enabled = v,
            LITERAL_PD_SIGN => p.literal_pd_sign = v,
            LITERAL_ZETA => p.literal_zeta_in_command = v,
            COMMAND_LIMIT_ENABLED => p.command_limit_enabled = v,
            SVM_DICTIONARY => p.svm_dictionary = v,
            _ => {}
        }
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        let i = &self.inputs;
        let p = &self.controller.params;
        match vr {
            HEADING_DESIRED => i.heading_desired,
            YAW_RATE_DESIRED => i.yaw_rate_desired,
            YAW_ACCEL_DESIRED => i.yaw_accel_desired,
            HEADING => i.heading,
            YAW_RATE => i.yaw_rate,
            RUDDER_ANGLE => i.rudder_angle,
            LAMBDA => p.lambda,
            LAMBDA1 => p.lambda1,
            LAMBDA2 => p.lambda2,
            SIGMA => p.sigma,
            EPS1 => p.eps1,
            EPS2 => p.eps2,
            K1 => p.k1,
            K2 => p.k2,
            MU1 => p.mu1,
            R2 => p.r2,
            K => p.k,
            T => p.t,
            ALPHA => p.alpha,
            T_E => p.t_e,
            COMMAND_LIMIT => p.command_limit,
            SVM_RATE_SCALE => p.svm_rate_scale,
            SVM_ACCEL_SCALE => p.svm_accel_scale,
            FILTER_RUDDER_LIMIT => p.filter_rudder_limit,
            FILTER_RUDDER_RATE_LIMIT => p.filter_rudder_rate_limit,
            FILTER_OMEGA => p.filter_omega,
            FILTER_MARGIN => p.filter_margin,
            HEADING_WEIGHT => p.heading_weight,
            _ => {
                let o = self.outputs();
                match vr {
                    RUDDER_COMMAND => o.rudder_command,
                    ALPHA1 => o.alpha1,
                    ALPHA2 => o.alpha2,
                    BETA1 => o.beta1,
                    BETA2 => o.beta2,
                    E => o.e,
                    ZETA => o.zeta,
                    XI => o.xi,
                    V1 => o.v1,
                    DELTA_D => o.delta_d,
                    SVM_TERM_ALPHA => o.svm_term_alpha,
                    SVM_TERM_BETA => o.svm_term_beta,
                    DELTA_FILTERED => o.delta_filtered,
                    CHI1 => o.chi1,
                    CHI2 => o.chi2,
                    YAW_RATE_COMMAND => o.yaw_rate_command,
                    _ => f64::NAN,
                }
            }
        }
    }

    fn get_integer(&mut self, vr: u32) -> i32 {
        match vr {
            LAW => self.controller.params.law.as_i32(),
            _ => 0,
        }
    }

    fn get_boolean(&mut self, vr: u32) -> bool {
        let p = &self.controller.params;
        match vr {
            SVM_ENABLED => p.svm_enabled,
            LITERAL_PD_SIGN => p.literal_pd_sign,
            LITERAL_ZETA => p.literal_zeta_in_command,
            COMMAND_LIMIT_ENABLED => p.command_limit_enabled,
            SVM_DICTIONARY => p.svm_dictionary,
            _ => false,
        }
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), String> {
        self.controller.params.validate()?;
        self.controller = CourseController::new(self.controller.params.clone());
        self.cache = None;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        if h > 3600.0 {
            return Err(format!("a sample time of {h} s is not a controller sample time"));
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        self.controller.step(&self.inputs, h)?;
        self.cache = None;
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        self.controller.validate_state()?;
        let i = &self.inputs;
        for v in [i.heading_desired, i.yaw_rate_desired, i.yaw_accel_desired, i.heading, i.yaw_rate, i.rudder_angle] {
            if !v.is_finite() {
                return Err(format!("an input holds the non-finite value {v}"));
            }
        }
        Ok(())
    }
}
