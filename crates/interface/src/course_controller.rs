//! `CourseController`: the three control laws of SPEC §2 (SVM + L2-gain, PD,
//! SVM + inverse dynamic compensation) and law 4 (SVM + L2-gain by
//! command-filtered backstepping), chosen by the Integer parameter `law`.
//!
//! Timing (SPEC §8): `rudder_command` has direct feedthrough — after the inputs
//! are set at t_k it is δ_c(t_k) from those inputs and the internal state as of
//! t_k; `fmi2DoStep(t_k, h)` then advances the tuning law with the t_k values.

use fmi2::{DefaultExperiment, Model, ModelInfo, Variable as V, units};
use models::controller::Evaluation;
use models::{AlarmState, ControllerInputs, ControllerOutputs, ControllerParams, CourseController, Indications, Law};
use serde::{Deserialize, Serialize};

/// The start values: the paper's gains, PSO result and nominal model.
const P: ControllerParams = ControllerParams::PAPER;

const ALL_INPUTS: &[u32] = &[HEADING_DESIRED, YAW_RATE_DESIRED, YAW_ACCEL_DESIRED, HEADING, YAW_RATE, RUDDER_ANGLE];
/// What the feedthrough outputs depend on at initialization: the inputs and
/// every parameter of the laws.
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
    LAW4_LAMBDA1,
    LAW4_MU1,
    LAW4_EPS1,
    LAW4_SVM_DICTIONARY,
    OFF_HEADING_LIMIT,
    OFF_HEADING_DELAY,
    WAVE_FILTER_ENABLED,
    WAVE_FILTER_PEAK_FREQUENCY,
    WAVE_FILTER_DAMPING,
    WAVE_FILTER_NOTCH_DAMPING,
    WAVE_FILTER_BANDWIDTH,
    WAVE_FILTER_RATE_GAIN,
];
/// What the wave filter's estimates depend on: the first sample starts the
/// observer at the measurements.
const MEASUREMENTS: &[u32] = &[HEADING, YAW_RATE, RUDDER_ANGLE];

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

/// A Boolean indication at t_k: discrete, direct feedthrough from `deps`.
const fn indication(name: &'static str, vr: u32, description: &'static str, deps: &'static [u32]) -> V {
    V::boolean(name, vr, description)
        .output()
        .discrete()
        .depends_on(deps)
        .initially_depends_on(FEEDTHROUGH_AND_PARAMETERS)
}

/// A tunable gain of the laws.
const fn gain(name: &'static str, vr: u32, description: &'static str) -> V {
    V::real(name, vr, description).tunable()
}

fmi2::fmu_variables! {
    static VARIABLES for CourseControllerFmu, |m, v|,
        validate(m.controller.params.validate()), on_set(m.fresh = false);
    TIME = 0: time;
    HEADING_DESIRED = 1: real via input("heading_desired", "Desired heading ψ_d", units::RAD)
        => field(m.inputs.heading_desired);
    YAW_RATE_DESIRED = 2: real via input("yaw_rate_desired", "Desired yaw rate r_d = ψ_d'", units::RAD_PER_S)
        => field(m.inputs.yaw_rate_desired);
    YAW_ACCEL_DESIRED = 3: real via input("yaw_accel_desired", "Desired yaw acceleration a_d = ψ_d''", units::RAD_PER_S2)
        => field(m.inputs.yaw_accel_desired);
    HEADING = 4: real via input("heading", "Measured heading ψ", units::RAD) => field(m.inputs.heading);
    YAW_RATE = 5: real via input("yaw_rate", "Measured yaw rate r", units::RAD_PER_S) => field(m.inputs.yaw_rate);
    RUDDER_ANGLE = 6: real via input("rudder_angle", "Measured rudder angle δ", units::RAD) => field(m.inputs.rudder_angle);
    RUDDER_COMMAND = 10: real via feedthrough("rudder_command", "Commanded rudder angle δ_c(t_k)", ALL_INPUTS).unit(units::RAD)
        => get(m.outputs().rudder_command);
    ALPHA1 = 11: real via factor("alpha1", "Lagrangian factor α'_1 of the ζ channel (eq. 33)") => get(m.outputs().alpha1);
    ALPHA2 = 12: real via factor("alpha2", "Lagrangian factor α'_2 of the ζ channel (eq. 33)") => get(m.outputs().alpha2);
    BETA1 = 13: real via factor("beta1", "Lagrangian factor β'_1 of the ξ channel (eq. 33)") => get(m.outputs().beta1);
    BETA2 = 14: real via factor("beta2", "Lagrangian factor β'_2 of the ξ channel (eq. 33)") => get(m.outputs().beta2);
    E = 15: real via feedthrough("e", "Heading error e = ψ_d − ψ", &[HEADING_DESIRED, HEADING]).unit(units::RAD)
        => get(m.outputs().e);
    ZETA = 16: real via feedthrough("zeta", "Filtered error ζ = ė + λ·e (eq. 14)", &[HEADING_DESIRED, YAW_RATE_DESIRED, HEADING, YAW_RATE])
        .unit(units::RAD_PER_S)
        => get(m.outputs().zeta);
    XI = 17: real via feedthrough("xi", "Virtual-control error ξ = δ_d − δ (eq. 16)", ALL_INPUTS).unit(units::RAD)
        => get(m.outputs().xi);
    V1 = 18: real via feedthrough("V1", "Lyapunov function V1 = ½e² + ½T·ζ² + ½T_E·ξ² (eq. 19)", ALL_INPUTS)
        => get(m.outputs().v1);
    DELTA_D = 19: real via feedthrough("delta_d", "Virtual control δ_d (desired rudder angle, eq. 16)", ALL_INPUTS).unit(units::RAD)
        => get(m.outputs().delta_d);
    LAMBDA = 20: real via gain("lambda", "λ of ζ = ė + λ·e (eq. 14)").start(P.lambda).unit(units::PER_S)
        => field(m.controller.params.lambda);
    LAMBDA1 = 21: real via gain("lambda1", "λ1, gain of the ζ channel (eq. 30)").start(P.lambda1)
        => field(m.controller.params.lambda1);
    LAMBDA2 = 22: real via gain("lambda2", "λ2, gain of the ξ channel (eq. 30)").start(P.lambda2)
        => field(m.controller.params.lambda2);
    SIGMA = 23: real via gain("sigma", "σ, width of the Gaussian kernel (eq. 46), > 0").start(P.sigma)
        => field(m.controller.params.sigma);
    EPS1 = 24: real via gain("eps1", "ε1, learning rate of the tuning law (eq. 33)").start(P.eps1)
        => field(m.controller.params.eps1);
    EPS2 = 25: real via gain("eps2", "ε2, leakage rate of the tuning law (eq. 33)").start(P.eps2)
        => field(m.controller.params.eps2);
    K1 = 26: real via gain("k1", "k1, heading-error gain of the PD law (eq. 50)").start(P.k1)
        => field(m.controller.params.k1);
    K2 = 27: real via gain("k2", "k2, yaw-rate-error gain of the PD law (eq. 50)").start(P.k2).unit(units::S)
        => field(m.controller.params.k2);
    MU1 = 28: real via gain("mu1", "μ1, L2-gain attenuation level (eq. 51), > 0").start(P.mu1)
        => field(m.controller.params.mu1);
    R2 = 29: real via gain("r2", "r2, weight of ė in the evaluation signal (eq. 51)").start(P.r2)
        => field(m.controller.params.r2);
    K = 30: real via gain("K", "Nominal rudder gain K of the design model").start(P.k).unit(units::PER_S)
        => field(m.controller.params.k);
    T = 31: real via gain("T", "Nominal time constant T of the design model").start(P.t).unit(units::S)
        => field(m.controller.params.t);
    ALPHA = 32: real via gain("alpha", "Nominal cubic coefficient α of the design model").start(P.alpha).unit(units::S2_PER_RAD2)
        => field(m.controller.params.alpha);
    T_E = 33: real via gain("T_E", "Nominal rudder servo time constant T_E").start(P.t_e).unit(units::S)
        => field(m.controller.params.t_e);
    COMMAND_LIMIT = 34: real via gain("command_limit", "Clamp of δ_c when command_limit_enabled").start(P.command_limit).unit(units::RAD)
        => field(m.controller.params.command_limit);
    SVM_ENABLED = 40: boolean("svm_enabled", "Include the SVM terms Σα'k and Σβ'k (false: ablation)")
        .tunable().bool_start(P.svm_enabled)
        => field(m.controller.params.svm_enabled);
    LITERAL_PD_SIGN = 41: boolean("literal_pd_sign", "PD as printed (+k1·e + k2·ė): positive feedback for K < 0, diverges")
        .parameter().bool_start(P.literal_pd_sign)
        => field(m.controller.params.literal_pd_sign);
    LITERAL_ZETA = 42: boolean("literal_zeta_in_command", "Eq. (30)/(31) as printed: λ2·T_E·ζ instead of the ξ the stability proof needs")
        .parameter().bool_start(P.literal_zeta_in_command)
        => field(m.controller.params.literal_zeta_in_command);
    COMMAND_LIMIT_ENABLED = 43: boolean("command_limit_enabled", "Clamp δ_c to ±command_limit")
        .tunable().bool_start(P.command_limit_enabled)
        => field(m.controller.params.command_limit_enabled);
    LAW = 50: integer("law", "Control law: 1 = SVM + L2-gain, 2 = PD, 3 = SVM + inverse dynamic compensation, 4 = SVM + L2-gain with command filters (saturation-aware)")
        .parameter().int_start(P.law.as_i32(), 1, 4)
        => get(m.controller.params.law.as_i32()),
           set(if let Some(law) = Law::from_i32(v) { m.controller.params.law = law }),
           check(match Law::from_i32(v) {
               Some(_) => Ok(()),
               None => Err("law must be 1 (SVM + L2-gain), 2 (PD), 3 (SVM + inverse dynamic compensation) or 4 (SVM + L2-gain with command filters)".into()),
           });
    SVM_DICTIONARY = 44: boolean("svm_dictionary", "Support vectors: false = x(k−1), x(k−2) of [e, ė] (eq. 48); true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s]")
        .parameter().bool_start(P.svm_dictionary)
        => field(m.controller.params.svm_dictionary);
    SVM_TERM_ALPHA = 60: real via feedthrough("svm_term_alpha", "SVM term Σα'·k of the heading channel", ALL_INPUTS)
        => get(m.outputs().svm_term_alpha);
    SVM_TERM_BETA = 61: real via feedthrough("svm_term_beta", "SVM term Σβ'·k of the servo channel", ALL_INPUTS).unit(units::RAD)
        => get(m.outputs().svm_term_beta);
    DELTA_FILTERED = 62: real via feedthrough("delta_filtered", "Law 4: filtered desired rudder δ_f (C6); else δ_d", ALL_INPUTS)
        .unit(units::RAD)
        => get(m.outputs().delta_filtered);
    CHI1 = 63: real via feedthrough("chi1", "Law 4: compensating signal χ1 (C7)", ALL_INPUTS).unit(units::RAD)
        => get(m.outputs().chi1);
    CHI2 = 64: real via feedthrough("chi2", "Law 4: compensating signal χ2 (C7)", ALL_INPUTS).unit(units::RAD_PER_S)
        => get(m.outputs().chi2);
    YAW_RATE_COMMAND = 65: real via feedthrough("yaw_rate_command", "Law 4: filtered yaw-rate command r_c (C2); else r_d + λe", ALL_INPUTS)
        .unit(units::RAD_PER_S)
        => get(m.outputs().yaw_rate_command);
    SVM_RATE_SCALE = 70: real via gain("svm_rate_scale", "r_s, yaw-rate scale of the SVM dictionary, > 0").start(P.svm_rate_scale)
        .unit(units::RAD_PER_S)
        => field(m.controller.params.svm_rate_scale);
    SVM_ACCEL_SCALE = 71: real via gain("svm_accel_scale", "a_s, yaw-acceleration scale of the SVM dictionary, > 0")
        .start(P.svm_accel_scale).unit(units::RAD_PER_S2)
        => field(m.controller.params.svm_accel_scale);
    FILTER_RUDDER_LIMIT = 72: real via gain("filter_rudder_limit", "Law 4: magnitude limit M of the rudder command filter")
        .start(P.filter_rudder_limit).unit(units::RAD)
        => field(m.controller.params.filter_rudder_limit);
    FILTER_RUDDER_RATE_LIMIT = 73: real via gain("filter_rudder_rate_limit", "Law 4: rate limit R of the rudder command filter")
        .start(P.filter_rudder_rate_limit).unit(units::RAD_PER_S)
        => field(m.controller.params.filter_rudder_rate_limit);
    FILTER_OMEGA = 74: real via gain("filter_omega", "Law 4: natural frequency ω_f of the command filters, > 0")
        .start(P.filter_omega).unit(units::PER_S)
        => field(m.controller.params.filter_omega);
    FILTER_MARGIN = 75: real via gain("filter_margin", "Law 4: share ρ ∈ (0, 1] of M, R the yaw-rate command may use")
        .start(P.filter_margin)
        => field(m.controller.params.filter_margin);
    HEADING_WEIGHT = 76: real via gain("heading_weight", "Law 4: weight w > 0 of the heading term of the Lyapunov function (C10)")
        .start(P.heading_weight)
        => field(m.controller.params.heading_weight);
    RUDDER_LIMIT_COMMANDED = 80: boolean via indication("rudder_limit_commanded",
        "Indication: |rudder_command| >= command_limit (the command is clamped, or asks for the stop)", ALL_INPUTS)
        => get(m.indications().rudder_limit_commanded);
    RUDDER_LIMIT_REACHED = 81: boolean via indication("rudder_limit_reached",
        "Indication: measured |rudder_angle| >= 0.999·command_limit", &[RUDDER_ANGLE])
        => get(m.indications().rudder_limit_reached);
    OFF_HEADING_ALARM = 82: boolean via indication("off_heading_alarm",
        "Alarm: |heading_desired − heading| > off_heading_limit at every sample for at least off_heading_delay",
        &[HEADING_DESIRED, HEADING])
        => get(m.indications().off_heading_alarm);
    OFF_HEADING_LIMIT = 83: real via gain("off_heading_limit", "Heading error beyond which the off-heading alarm counts, > 0")
        .start(P.off_heading_limit).unit(units::RAD).positive()
        => field(m.controller.params.off_heading_limit);
    OFF_HEADING_DELAY = 84: real via gain("off_heading_delay", "Time the heading error must stay beyond off_heading_limit before the alarm")
        .start(P.off_heading_delay).unit(units::S).min(0.0)
        => field(m.controller.params.off_heading_delay);
    LAW4_LAMBDA1 = 85: real via gain("law4_lambda1", "Law 4: λ1 of its yaw-rate stage, c2 = λ1·T + 1/(4μ1²) (C5)")
        .start(P.law4_lambda1).unit(units::PER_S).min(0.0)
        => field(m.controller.params.law4_lambda1);
    LAW4_MU1 = 86: real via gain("law4_mu1", "Law 4: L2-gain attenuation level μ1 (C11), > 0")
        .start(P.law4_mu1).positive()
        => field(m.controller.params.law4_mu1);
    LAW4_EPS1 = 87: real via gain("law4_eps1", "Law 4: learning rate ε1 of its tuning law (C12)")
        .start(P.law4_eps1).unit(units::PER_S).min(0.0)
        => field(m.controller.params.law4_eps1);
    LAW4_SVM_DICTIONARY = 88: boolean("law4_svm_dictionary", "Law 4: support vectors, true = fixed 5×5 grid over [r/r_s, ṙ_c/a_s], false = x(k−1), x(k−2) (eq. 48)")
        .parameter().bool_start(P.law4_svm_dictionary)
        => field(m.controller.params.law4_svm_dictionary);
    WAVE_FILTER_ENABLED = 90: boolean("wave_filter_enabled", "Wave filter: the law acts on the low-frequency heading and yaw rate estimated from the measured ones (passive observer after Fossen & Strand 1999)")
        .parameter().bool_start(P.wave_filter.enabled)
        => field(m.controller.params.wave_filter.enabled);
    WAVE_FILTER_PEAK_FREQUENCY = 91: real("wave_filter_peak_frequency", "Wave filter: peak frequency ω₀ of its wave model (the notch), > wave_filter_bandwidth")
        .parameter().unit(units::PER_S).start(P.wave_filter.peak_frequency).positive()
        => field(m.controller.params.wave_filter.peak_frequency);
    WAVE_FILTER_DAMPING = 92: real("wave_filter_damping", "Wave filter: relative damping λ of its wave model, > 0")
        .parameter().start(P.wave_filter.damping).positive()
        => field(m.controller.params.wave_filter.damping);
    WAVE_FILTER_NOTCH_DAMPING = 93: real("wave_filter_notch_damping", "Wave filter: relative damping ζ_n of the notch, > wave_filter_damping")
        .parameter().start(P.wave_filter.notch_damping).positive()
        => field(m.controller.params.wave_filter.notch_damping);
    WAVE_FILTER_BANDWIDTH = 94: real("wave_filter_bandwidth", "Wave filter: bandwidth ω_o of the low-frequency estimate (triple pole of the heading, rate and bias errors), < wave_filter_peak_frequency")
        .parameter().unit(units::PER_S).start(P.wave_filter.bandwidth).positive()
        => field(m.controller.params.wave_filter.bandwidth);
    WAVE_FILTER_RATE_GAIN = 95: real("wave_filter_rate_gain", "Wave filter: gain l_r of the correction of r̂ from the measured yaw rate, ≥ 0")
        .parameter().unit(units::PER_S).start(P.wave_filter.rate_gain).min(0.0)
        => field(m.controller.params.wave_filter.rate_gain);
    HEADING_ESTIMATE = 96: real via feedthrough("heading_estimate", "Wave filter: estimated low-frequency heading ψ̂ the law acts on (the measured heading when the filter is off)", MEASUREMENTS)
        .unit(units::RAD)
        => get(m.estimate()[2]);
    YAW_RATE_ESTIMATE = 97: real via feedthrough("yaw_rate_estimate", "Wave filter: estimated low-frequency yaw rate r̂ the law acts on (the measured yaw rate when off)", MEASUREMENTS)
        .unit(units::RAD_PER_S)
        => get(m.estimate()[3]);
    WAVE_HEADING_ESTIMATE = 98: real via feedthrough("wave_heading_estimate", "Wave filter: estimated wave-frequency yaw ψ̂_w (0 when off)", MEASUREMENTS)
        .unit(units::RAD)
        => get(m.estimate()[1]);
    YAW_BIAS_ESTIMATE = 99: real via feedthrough("yaw_bias_estimate", "Wave filter: estimated bias b̂ of T·r' + b = K·δ (the yaw damping, model error and slow disturbances; 0 when off)", MEASUREMENTS)
        .unit(units::RAD_PER_S)
        => get(m.estimate()[4]);
    WAVE_FILTER_DERIVE_GAINS = 100: boolean("wave_filter_derive_gains", "Wave filter: true = bandwidth sqrt(wave_filter_peak_frequency / T) and rate gain 1/T from the nominal T (wave_filter_bandwidth and wave_filter_rate_gain unused), false = those two as set")
        .parameter().bool_start(P.wave_filter.derive_gains)
        => field(m.controller.params.wave_filter.derive_gains);
    LAW4_LAMBDA = 101: real via gain("law4_lambda", "Law 4: rate λ_h of its heading stage beyond law4_knee (C1); below it, lambda")
        .start(P.law4_lambda).unit(units::PER_S).min(0.0)
        => field(m.controller.params.law4_lambda);
    LAW4_KNEE = 102: real via gain("law4_knee", "Law 4: heading error up to which its heading stage keeps the rate lambda (C1)")
        .start(P.law4_knee).unit(units::RAD).min(0.0)
        => field(m.controller.params.law4_knee);
    LAW4_DECELERATION_SHARE = 103: real via gain("law4_deceleration_share", "Law 4: share of the yaw-rate filter's acceleration limit a_max its heading stage may ask for to stop a turn (C1), > 0")
        .start(P.law4_deceleration_share).positive()
        => field(m.controller.params.law4_deceleration_share);
    LAW4_SIGMA = 104: real via gain("law4_sigma", "Law 4: kernel width σ of its SVM in place of sigma (with the dictionary in the normalised units of [r/r_s, ṙ_c/a_s]), > 0")
        .start(P.law4_sigma).positive()
        => field(m.controller.params.law4_sigma);
    LAW4_WAVE_EPS1 = 105: real via gain("law4_wave_eps1", "Law 4: learning rate ε1 of its tuning law (C12) with the wave filter on, in place of law4_eps1")
        .start(P.law4_wave_eps1).unit(units::PER_S).min(0.0)
        => field(m.controller.params.law4_wave_eps1);
}

/// CourseController as an FMU: the controller, its held inputs, and the
/// evaluation of the law at those inputs (made when an output is first read,
/// dropped by any set or step), which `fmi2DoStep` then advances with, so
/// that each sample is computed once.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CourseControllerFmu {
    controller: CourseController,
    /// The off-heading alarm's timer, advanced with the controller in do_step.
    alarms: AlarmState,
    inputs: ControllerInputs,
    /// The evaluation at `inputs`, valid while `fresh`: a plain field written
    /// in place (an `Option` of it cost a 250-byte copy per sample).
    #[serde(skip)]
    cache: Evaluation,
    #[serde(skip)]
    fresh: bool,
}

impl CourseControllerFmu {
    fn outputs(&mut self) -> &ControllerOutputs {
        if !self.fresh {
            self.controller.evaluate_into(&self.inputs, &mut self.cache);
            self.fresh = true;
        }
        self.cache.outputs()
    }

    fn indications(&mut self) -> Indications {
        let rudder_command = self.outputs().rudder_command;
        self.alarms.indications(&self.controller.params, &self.inputs, rudder_command)
    }

    /// The wave filter's [ξ̂₁, ξ̂₂, ψ̂, r̂, b̂] at this sample; the measurements
    /// (no wave, no bias) when it is off.
    fn estimate(&self) -> [f64; 5] {
        if self.controller.params.wave_filter.enabled {
            self.controller.wave_estimate(&self.inputs)
        } else {
            [0.0, 0.0, self.inputs.heading, self.inputs.yaw_rate, 0.0]
        }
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
            alarms: AlarmState::default(),
            inputs: ControllerInputs::default(),
            cache: Evaluation::default(),
            fresh: false,
        }
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), String> {
        self.controller.params.validate()?;
        self.controller = CourseController::new(self.controller.params.clone());
        self.alarms = AlarmState::default();
        self.fresh = false;
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        if h > 3600.0 {
            return Err(format!("a sample time of {h} s is not a controller sample time"));
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        // The cached evaluation is of these inputs and this state: every set
        // and step drops it.
        if !self.fresh {
            self.controller.evaluate_into(&self.inputs, &mut self.cache);
        }
        let stepped = self.controller.advance(&self.inputs, &self.cache, h);
        self.fresh = false;
        stepped?;
        // After the controller accepted the step (and so h and the inputs).
        self.alarms.advance(&self.controller.params, &self.inputs, h);
        Ok(())
    }

    fn validate_state(&self) -> Result<(), String> {
        self.controller.validate_state()?;
        self.alarms.validate()?;
        let i = &self.inputs;
        for v in [i.heading_desired, i.yaw_rate_desired, i.yaw_accel_desired, i.heading, i.yaw_rate, i.rudder_angle] {
            if !v.is_finite() {
                return Err(format!("an input holds the non-finite value {v}"));
            }
        }
        Ok(())
    }
}
