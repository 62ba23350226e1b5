//! Global-best particle swarm optimisation (SPEC §5, paper eq. 9–10).
//!
//! The update of particle `i` in dimension `d` is the paper's
//!
//! ```text
//! V_id(k+1) = W·V_id(k) + c1·κ·(p_id(k) − X_id(k)) + c2·η·(p_gd(k) − X_id(k))     (9)
//! X_id(k+1) = X_id(k) + V_id(k+1)                                                (10)
//! ```
//!
//! with κ, η uniform on [0, 1), then the velocity clamped to ±`velocity_fraction`·range and the
//! position clipped to the bounds.
//!
//! # Conventions
//!
//! * **Iterations.** `history[0]` is the evaluation of the initial (random) swarm; each of the
//!   `iterations` rounds that follow moves every particle once and evaluates it again. A run
//!   therefore makes `particles · (iterations + 1)` evaluations: the paper's 20 particles × 20
//!   iterations are 420 evaluations and 21 history records.
//! * **Synchronous swarm.** In each round all particles are evaluated (in parallel), *then* the
//!   personal and global bests are updated in particle-index order (a later particle replaces the
//!   global best only when it is strictly better, so ties go to the lower index and to the earlier
//!   iteration), *then* all particles move using the global best of that round.
//! * **Random numbers.** One ChaCha8 generator seeded from `seed` supplies every random number, in
//!   a fixed order: first the initial swarm (particle by particle, dimension by dimension: the
//!   position, then the velocity), then per round the pairs (κ, η) particle by particle,
//!   dimension by dimension. Evaluation never touches the generator, so the result depends only
//!   on the bounds, the options and the fitness — never on the thread count or scheduling.
//! * **Bounds.** Initial positions are uniform in `[lo, hi)`, initial velocities uniform in
//!   ±`velocity_fraction`·(hi − lo). A coordinate that leaves the box is clipped to the bound it
//!   crossed and its velocity component is **zeroed** (the particle stops at the wall, and the
//!   attraction terms pull it back if the wall is not where the optimum is).
//! * **Bad fitness.** A non-finite fitness (NaN, ±∞) counts as +∞: the candidate is merely bad, it
//!   never becomes a personal or global best. If every evaluation of a run is non-finite, the
//!   result has `best_fitness = +∞` and the first evaluated position (particle 0 of the initial
//!   swarm). An `Err` from the fitness aborts the run with [`PsoError::Evaluation`] (the failing
//!   particle of lowest index in that round). A panic in the fitness propagates to the caller.

use std::fmt;

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Bounds of one decision variable.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Bound {
    /// Name of the variable (for messages and reports).
    pub name: String,
    /// Lower bound (inclusive).
    pub lo: f64,
    /// Upper bound (inclusive); must be greater than `lo`.
    pub hi: f64,
}

impl Bound {
    /// A bound `lo ≤ x ≤ hi` named `name`.
    pub fn new(name: impl Into<String>, lo: f64, hi: f64) -> Self {
        Bound { name: name.into(), lo, hi }
    }
}

/// Options of [`minimize`]. The default is SPEC §5: 20 particles, 20 iterations (420 evaluations,
/// see the module documentation), W = 0.729, c1 = c2 = 1.494, velocity clamp 20 % of the range,
/// seed 0, and rayon's default thread count (all cores).
#[derive(Clone, Debug, PartialEq)]
pub struct PsoOptions {
    /// Swarm size (≥ 1).
    pub particles: usize,
    /// Update rounds after the initial swarm (≥ 1); evaluations = particles · (iterations + 1).
    pub iterations: usize,
    /// Inertia weight W (finite).
    pub inertia: f64,
    /// Cognitive acceleration c1 (finite, ≥ 0).
    pub c1: f64,
    /// Social acceleration c2 (finite, ≥ 0).
    pub c2: f64,
    /// Velocity clamp as a fraction of each variable's range (finite, > 0).
    pub velocity_fraction: f64,
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// Worker threads for the evaluations; `None` = rayon's default (all cores), `Some(0)` is
    /// refused.
    pub threads: Option<usize>,
    /// Where particle 0 starts (the incumbent, e.g. the published parameters), so
    /// the result is never worse than it; clipped to the bounds. The random draws
    /// are made as usual, so the rest of the swarm does not depend on it.
    pub initial: Option<Vec<f64>>,
}

impl Default for PsoOptions {
    fn default() -> Self {
        PsoOptions {
            particles: 20,
            iterations: 20,
            inertia: 0.729,
            c1: 1.494,
            c2: 1.494,
            velocity_fraction: 0.2,
            seed: 0,
            threads: None,
            initial: None,
        }
    }
}

/// State of the swarm after one round of evaluations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// 0 = the initial swarm, then 1..=iterations.
    pub iteration: usize,
    /// Best fitness found so far (+∞ while no evaluation was finite).
    pub best_fitness: f64,
    /// Position of `best_fitness`.
    pub best_position: Vec<f64>,
    /// Arithmetic mean of this round's fitness values, non-finite ones counted as +∞ (so the mean
    /// is +∞ when any particle of the round diverged).
    pub mean_fitness: f64,
    /// Evaluations made so far: particles · (iteration + 1).
    pub evaluations: usize,
}

/// Outcome of [`minimize`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PsoResult {
    /// Best position found.
    pub best_position: Vec<f64>,
    /// Its fitness.
    pub best_fitness: f64,
    /// One record per round, `iterations + 1` in all; the last one matches the best above.
    pub history: Vec<IterationRecord>,
    /// Total evaluations: particles · (iterations + 1).
    pub evaluations: usize,
}

/// Why [`minimize`] refused to run or stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum PsoError {
    /// No decision variable was given.
    NoVariables,
    /// A bound with `lo >= hi`, a non-finite end, or a range too large to represent.
    BadBound {
        /// Name of the variable.
        name: String,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
    /// `particles == 0`.
    ZeroParticles,
    /// `iterations == 0`.
    ZeroIterations,
    /// Another option is out of range (or the thread pool could not be built).
    BadOption(String),
    /// The fitness returned an error for `position`.
    Evaluation {
        /// Where the fitness failed.
        position: Vec<f64>,
        /// The fitness's message.
        message: String,
    },
}

impl fmt::Display for PsoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PsoError::NoVariables => write!(f, "PSO: no decision variables"),
            PsoError::BadBound { name, lo, hi } => {
                write!(f, "PSO: bad bounds for `{name}`: [{lo}, {hi}] (need finite lo < hi)")
            }
            PsoError::ZeroParticles => write!(f, "PSO: the swarm needs at least one particle"),
            PsoError::ZeroIterations => write!(f, "PSO: at least one iteration is needed"),
            PsoError::BadOption(message) => write!(f, "PSO: bad option: {message}"),
            PsoError::Evaluation { position, message } => {
                write!(f, "PSO: fitness evaluation failed at {position:?}: {message}")
            }
        }
    }
}

impl std::error::Error for PsoError {}

/// Uniform on [0, 1) with 53 random bits.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    (rng.next_u64() >> 11) as f64 * SCALE
}

fn validate(bounds: &[Bound], opts: &PsoOptions) -> Result<(), PsoError> {
    if bounds.is_empty() {
        return Err(PsoError::NoVariables);
    }
    for b in bounds {
        let ok = b.lo.is_finite() && b.hi.is_finite() && b.lo < b.hi && (b.hi - b.lo).is_finite();
        if !ok {
            return Err(PsoError::BadBound { name: b.name.clone(), lo: b.lo, hi: b.hi });
        }
    }
    if opts.particles == 0 {
        return Err(PsoError::ZeroParticles);
    }
    if let Some(start) = &opts.initial
        && (start.len() != bounds.len() || start.iter().any(|x| !x.is_finite()))
    {
        return Err(PsoError::BadOption(format!(
            "the initial position must hold {} finite values, got {start:?}",
            bounds.len()
        )));
    }
    if opts.iterations == 0 {
        return Err(PsoError::ZeroIterations);
    }
    if !opts.inertia.is_finite() {
        return Err(PsoError::BadOption(format!("inertia must be finite, got {}", opts.inertia)));
    }
    for (name, c) in [("c1", opts.c1), ("c2", opts.c2)] {
        if !(c.is_finite() && c >= 0.0) {
            return Err(PsoError::BadOption(format!("{name} must be finite and >= 0, got {c}")));
        }
    }
    let vf = opts.velocity_fraction;
    if !(vf.is_finite() && vf > 0.0) {
        return Err(PsoError::BadOption(format!("velocity_fraction must be finite and > 0, got {vf}")));
    }
    if let Some(b) = bounds.iter().find(|b| !(vf * (b.hi - b.lo)).is_finite()) {
        return Err(PsoError::BadOption(format!("velocity_fraction {vf} overflows the range of `{}`", b.name)));
    }
    if opts.threads == Some(0) {
        return Err(PsoError::BadOption("threads must be at least 1 (or unset for all cores)".into()));
    }
    if opts.particles.checked_mul(opts.iterations + 1).is_none() || opts.iterations == usize::MAX {
        return Err(PsoError::BadOption("particles * (iterations + 1) overflows".into()));
    }
    Ok(())
}

/// Personal and global bests of the swarm.
struct Bests {
    personal: Vec<Vec<f64>>,
    personal_fitness: Vec<f64>,
    global: Vec<f64>,
    global_fitness: f64,
}

impl Bests {
    /// Folds one round of (sanitised) fitness values in, in particle-index order.
    fn update(&mut self, positions: &[Vec<f64>], values: &[f64]) {
        for (i, (x, &f)) in positions.iter().zip(values).enumerate() {
            if f < self.personal_fitness[i] {
                self.personal_fitness[i] = f;
                self.personal[i].clone_from(x);
            }
            if f < self.global_fitness {
                self.global_fitness = f;
                self.global.clone_from(x);
            }
        }
    }
}

/// Everything [`minimize_from`] needs to continue a run after a completed
/// round: the swarm, the bests, the history and where the random numbers
/// stand. A run continued from it gives the same result, bit for bit, as one
/// that was never interrupted.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PsoState {
    /// The seed the run started with.
    pub seed: u64,
    /// Position of the generator in its stream (32-bit words drawn).
    pub word_pos: u128,
    /// The last completed round (0 = the initial swarm).
    pub iteration: usize,
    /// Positions evaluated in that round.
    pub positions: Vec<Vec<f64>>,
    /// Velocities that moved them there.
    pub velocities: Vec<Vec<f64>>,
    /// Personal bests.
    pub personal: Vec<Vec<f64>>,
    /// Their fitness.
    pub personal_fitness: Vec<f64>,
    /// Global best.
    pub global: Vec<f64>,
    /// Its fitness.
    pub global_fitness: f64,
    /// The records of rounds 0..=iteration.
    pub history: Vec<IterationRecord>,
}

/// Minimises `fitness` over the box `bounds` with the global-best PSO described in the module
/// documentation, returning the best position found and one [`IterationRecord`] per round.
///
/// `fitness` is called with a slice of `bounds.len()` coordinates, each within its bound; it may
/// be called concurrently from the worker threads of a dedicated pool of `opts.threads` threads.
/// A non-finite value counts as +∞; an `Err` aborts with [`PsoError::Evaluation`]. `progress` is
/// called on the calling thread with each record as soon as its round is done (`iterations + 1`
/// calls). Evaluations: `particles · (iterations + 1)`.
///
/// Everything is validated before the first evaluation; the outcome is a function of the
/// arguments only (bit-identical for any thread count).
pub fn minimize<F>(
    bounds: &[Bound],
    opts: &PsoOptions,
    fitness: F,
    progress: impl FnMut(&IterationRecord),
) -> Result<PsoResult, PsoError>
where
    F: Fn(&[f64]) -> Result<f64, String> + Sync,
{
    minimize_from(bounds, opts, None, fitness, progress, |_| {})
}

/// [`minimize`], continued from `resume` (a state an earlier run with the same
/// bounds and options handed to `on_round`) when given; `on_round` sees the
/// state after every completed round, to checkpoint it. The rounds already in
/// `resume` are not evaluated again (nor passed to `progress`).
pub fn minimize_from<F>(
    bounds: &[Bound],
    opts: &PsoOptions,
    resume: Option<PsoState>,
    fitness: F,
    mut progress: impl FnMut(&IterationRecord),
    mut on_round: impl FnMut(&PsoState),
) -> Result<PsoResult, PsoError>
where
    F: Fn(&[f64]) -> Result<f64, String> + Sync,
{
    validate(bounds, opts)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads.unwrap_or(0))
        .thread_name(|i| format!("pso-{i}"))
        .build()
        .map_err(|e| PsoError::BadOption(format!("cannot build the thread pool: {e}")))?;

    let n = opts.particles;
    let lo: Vec<f64> = bounds.iter().map(|b| b.lo).collect();
    let hi: Vec<f64> = bounds.iter().map(|b| b.hi).collect();
    let vmax: Vec<f64> = bounds.iter().map(|b| opts.velocity_fraction * (b.hi - b.lo)).collect();

    let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
    let mut positions = Vec::new();
    let mut velocities = Vec::new();
    let mut bests;
    let mut history = Vec::new();
    let first;
    if let Some(st) = resume {
        check_resume(&st, bounds.len(), opts)?;
        rng.set_word_pos(st.word_pos);
        positions = st.positions;
        velocities = st.velocities;
        bests = Bests {
            personal: st.personal,
            personal_fitness: st.personal_fitness,
            global: st.global,
            global_fitness: st.global_fitness,
        };
        history = st.history;
        first = st.iteration + 1;
    } else {
        for _ in 0..n {
            let mut x = Vec::with_capacity(bounds.len());
            let mut v = Vec::with_capacity(bounds.len());
            for d in 0..bounds.len() {
                // lo + u·range < hi for u < 1 except by round-off; the min keeps it inside.
                x.push((lo[d] + unit(&mut rng) * (hi[d] - lo[d])).min(hi[d]));
                v.push((2.0 * unit(&mut rng) - 1.0) * vmax[d]);
            }
            positions.push(x);
            velocities.push(v);
        }
        if let Some(start) = &opts.initial {
            for (d, x) in positions[0].iter_mut().enumerate() {
                *x = start[d].clamp(lo[d], hi[d]);
            }
        }
        bests = Bests {
            personal: positions.clone(),
            personal_fitness: vec![f64::INFINITY; n],
            global: positions[0].clone(),
            global_fitness: f64::INFINITY,
        };
        first = 0;
    }

    let evaluate = |positions: &[Vec<f64>]| -> Result<Vec<f64>, PsoError> {
        let raw: Vec<Result<f64, String>> =
            pool.install(|| positions.par_iter().with_max_len(1).map(|x| fitness(x)).collect());
        raw.into_iter()
            .zip(positions)
            .map(|(r, x)| match r {
                Ok(f) if f.is_finite() => Ok(f),
                Ok(_) => Ok(f64::INFINITY),
                Err(message) => Err(PsoError::Evaluation { position: x.clone(), message }),
            })
            .collect()
    };

    for iteration in first..=opts.iterations {
        if iteration > 0 {
            for ((x, v), p) in positions.iter_mut().zip(velocities.iter_mut()).zip(&bests.personal) {
                for d in 0..x.len() {
                    let r1 = unit(&mut rng);
                    let r2 = unit(&mut rng);
                    let vd =
                        opts.inertia * v[d] + opts.c1 * r1 * (p[d] - x[d]) + opts.c2 * r2 * (bests.global[d] - x[d]);
                    // NaN only from ∞ − ∞ with ranges near f64::MAX; treat it as no motion.
                    v[d] = if vd.is_nan() { 0.0 } else { vd.clamp(-vmax[d], vmax[d]) };
                    let xd = x[d] + v[d];
                    if xd < lo[d] {
                        x[d] = lo[d];
                        v[d] = 0.0;
                    } else if xd > hi[d] {
                        x[d] = hi[d];
                        v[d] = 0.0;
                    } else {
                        x[d] = xd;
                    }
                }
            }
        }
        let values = evaluate(&positions)?;
        bests.update(&positions, &values);
        let record = IterationRecord {
            iteration,
            best_fitness: bests.global_fitness,
            best_position: bests.global.clone(),
            mean_fitness: values.iter().sum::<f64>() / n as f64,
            evaluations: n * (iteration + 1),
        };
        progress(&record);
        history.push(record);
        on_round(&PsoState {
            seed: opts.seed,
            word_pos: rng.get_word_pos(),
            iteration,
            positions: positions.clone(),
            velocities: velocities.clone(),
            personal: bests.personal.clone(),
            personal_fitness: bests.personal_fitness.clone(),
            global: bests.global.clone(),
            global_fitness: bests.global_fitness,
            history: history.clone(),
        });
    }

    Ok(PsoResult {
        best_position: bests.global,
        best_fitness: bests.global_fitness,
        history,
        evaluations: n * (opts.iterations + 1),
    })
}

/// Refuses a state that does not belong to a run with these options.
fn check_resume(st: &PsoState, dims: usize, opts: &PsoOptions) -> Result<(), PsoError> {
    let n = opts.particles;
    let bad = |why: String| Err(PsoError::BadOption(format!("cannot resume: {why}")));
    if st.seed != opts.seed {
        return bad(format!("the state was written with seed {}, not {}", st.seed, opts.seed));
    }
    if st.iteration > opts.iterations || st.history.len() != st.iteration + 1 {
        return bad(format!("the state is at round {} of a run of {} rounds", st.iteration, opts.iterations));
    }
    let shapes = [&st.positions, &st.velocities, &st.personal];
    if shapes.iter().any(|m| m.len() != n || m.iter().any(|x| x.len() != dims))
        || st.personal_fitness.len() != n
        || st.global.len() != dims
    {
        return bad(format!("the state is not of {n} particles in {dims} dimensions"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::Duration;

    fn cube(dim: usize, lo: f64, hi: f64) -> Vec<Bound> {
        (0..dim).map(|d| Bound::new(format!("x{d}"), lo, hi)).collect()
    }

    fn sphere(x: &[f64]) -> Result<f64, String> {
        Ok(x.iter().map(|v| v * v).sum())
    }

    fn rosenbrock(x: &[f64]) -> Result<f64, String> {
        Ok(x.windows(2).map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2)).sum())
    }

    fn rastrigin(x: &[f64]) -> Result<f64, String> {
        Ok(x.iter().map(|v| v * v - 10.0 * (2.0 * std::f64::consts::PI * v).cos() + 10.0).sum::<f64>())
    }

    fn opts(particles: usize, iterations: usize, seed: u64) -> PsoOptions {
        PsoOptions { particles, iterations, seed, ..PsoOptions::default() }
    }

    fn run(bounds: &[Bound], o: &PsoOptions, f: fn(&[f64]) -> Result<f64, String>) -> PsoResult {
        minimize(bounds, o, f, |_| {}).unwrap()
    }

    #[test]
    fn defaults_are_spec_section_5() {
        let o = PsoOptions::default();
        assert_eq!((o.particles, o.iterations), (20, 20));
        assert_eq!((o.inertia, o.c1, o.c2, o.velocity_fraction), (0.729, 1.494, 1.494, 0.2));
        assert_eq!((o.seed, o.threads), (0, None));
    }

    #[test]
    fn sphere_converges_in_2_and_3_d() {
        for dim in [2, 3] {
            let r = run(&cube(dim, -5.0, 5.0), &opts(20, 20, 1), sphere);
            assert!(r.best_fitness < 1e-2, "{dim}-D default budget: {}", r.best_fitness);
            let r = run(&cube(dim, -5.0, 5.0), &opts(30, 150, 1), sphere);
            assert!(r.best_fitness < 1e-12, "{dim}-D: {}", r.best_fitness);
            assert!(r.best_position.iter().all(|v| v.abs() < 1e-6), "{:?}", r.best_position);
        }
    }

    #[test]
    fn rosenbrock_converges_in_2_and_3_d() {
        for dim in [2, 3] {
            let r = run(&cube(dim, -2.0, 2.0), &opts(40, 400, 3), rosenbrock);
            assert!(r.best_fitness < 1e-2, "{dim}-D: {}", r.best_fitness);
            assert!(r.best_position.iter().all(|v| (v - 1.0).abs() < 0.1), "{:?}", r.best_position);
        }
    }

    #[test]
    fn optimum_outside_the_box_is_found_on_its_faces() {
        // Unconstrained minimum at (1.5, -0.5, 0.25): the constrained one is (1, 0, 0.25).
        let bounds = cube(3, 0.0, 1.0);
        let f = |x: &[f64]| {
            if x.iter().any(|v| !(0.0..=1.0).contains(v)) {
                return Err(format!("out of the box: {x:?}"));
            }
            Ok((x[0] - 1.5).powi(2) + (x[1] + 0.5).powi(2) + (x[2] - 0.25).powi(2))
        };
        let r = minimize(&bounds, &opts(20, 60, 7), f, |_| {}).unwrap();
        assert_eq!(r.best_position[0], 1.0);
        assert_eq!(r.best_position[1], 0.0);
        assert!((r.best_position[2] - 0.25).abs() < 1e-4, "{:?}", r.best_position);
        assert!((r.best_fitness - 0.5).abs() < 1e-8, "{}", r.best_fitness);
    }

    #[test]
    fn bit_identical_across_thread_counts_and_runs() {
        let bounds = cube(3, -5.12, 5.12);
        let mut o = opts(20, 30, 11);
        let mut results = Vec::new();
        for threads in [Some(1), Some(2), Some(4), None, Some(1)] {
            o.threads = threads;
            let mut seen = Vec::new();
            let r = minimize(
                &bounds,
                &o,
                |x| {
                    // Uneven, slightly slow evaluations to shuffle the completion order.
                    if x[0] > 0.0 {
                        std::thread::sleep(Duration::from_micros(200));
                    }
                    rastrigin(x)
                },
                |rec| seen.push(rec.clone()),
            )
            .unwrap();
            assert_eq!(seen, r.history);
            results.push(r);
        }
        for r in &results[1..] {
            assert_eq!(r, &results[0]);
        }
    }

    #[test]
    fn different_seeds_give_different_trajectories() {
        let bounds = cube(2, -5.12, 5.12);
        let a = run(&bounds, &opts(10, 5, 0), rastrigin);
        let b = run(&bounds, &opts(10, 5, 1), rastrigin);
        assert_ne!(a.history[0].best_position, b.history[0].best_position);
        assert_ne!(a.history, b.history);
    }

    #[test]
    fn evaluation_count_history_and_progress() {
        let calls = AtomicUsize::new(0);
        let caller = std::thread::current().id();
        let mut records = Vec::new();
        let o = PsoOptions { threads: Some(3), ..PsoOptions::default() };
        let r = minimize(
            &cube(3, -1.0, 1.0),
            &o,
            |x| {
                calls.fetch_add(1, Ordering::Relaxed);
                sphere(x)
            },
            |rec| {
                assert_eq!(std::thread::current().id(), caller);
                records.push(rec.clone());
            },
        )
        .unwrap();
        assert_eq!(calls.load(Ordering::Relaxed), 420);
        assert_eq!(r.evaluations, 420);
        assert_eq!(r.history.len(), 21);
        assert_eq!(records, r.history);
        for (k, rec) in r.history.iter().enumerate() {
            assert_eq!(rec.iteration, k);
            assert_eq!(rec.evaluations, 20 * (k + 1));
            assert!(rec.mean_fitness >= rec.best_fitness);
            if k > 0 {
                assert!(rec.best_fitness <= r.history[k - 1].best_fitness);
            }
        }
        let last = r.history.last().unwrap();
        assert_eq!((&last.best_position, last.best_fitness), (&r.best_position, r.best_fitness));
    }

    #[test]
    fn evaluations_run_concurrently() {
        let in_flight = AtomicUsize::new(0);
        let peak = AtomicUsize::new(0);
        let o = PsoOptions { particles: 8, iterations: 2, threads: Some(4), ..PsoOptions::default() };
        minimize(
            &cube(2, -1.0, 1.0),
            &o,
            |x| {
                let now = in_flight.fetch_add(1, Ordering::SeqCst) + 1;
                peak.fetch_max(now, Ordering::SeqCst);
                std::thread::sleep(Duration::from_millis(20));
                in_flight.fetch_sub(1, Ordering::SeqCst);
                sphere(x)
            },
            |_| {},
        )
        .unwrap();
        assert!(peak.load(Ordering::SeqCst) >= 2, "peak {}", peak.load(Ordering::SeqCst));
    }

    #[test]
    fn bad_inputs_are_refused_before_any_evaluation() {
        let good = cube(2, 0.0, 1.0);
        let calls = AtomicUsize::new(0);
        let check = |bounds: &[Bound], o: &PsoOptions| {
            minimize(
                bounds,
                o,
                |x| {
                    calls.fetch_add(1, Ordering::Relaxed);
                    sphere(x)
                },
                |_| {},
            )
            .unwrap_err()
        };
        let d = PsoOptions::default();
        assert_eq!(check(&[], &d), PsoError::NoVariables);
        for (lo, hi) in [(1.0, 1.0), (2.0, 1.0), (f64::NAN, 1.0), (0.0, f64::INFINITY), (-f64::MAX, f64::MAX)] {
            let b = vec![good[0].clone(), Bound::new("bad", lo, hi)];
            match check(&b, &d) {
                PsoError::BadBound { name, .. } => assert_eq!(name, "bad"),
                e => panic!("{e:?}"),
            }
        }
        assert_eq!(check(&good, &PsoOptions { particles: 0, ..d.clone() }), PsoError::ZeroParticles);
        assert_eq!(check(&good, &PsoOptions { iterations: 0, ..d.clone() }), PsoError::ZeroIterations);
        let bad_options = [
            PsoOptions { inertia: f64::NAN, ..d.clone() },
            PsoOptions { c1: -1.0, ..d.clone() },
            PsoOptions { c2: f64::INFINITY, ..d.clone() },
            PsoOptions { velocity_fraction: 0.0, ..d.clone() },
            PsoOptions { velocity_fraction: f64::NAN, ..d.clone() },
            PsoOptions { threads: Some(0), ..d.clone() },
            PsoOptions { particles: usize::MAX, iterations: 2, ..d.clone() },
            PsoOptions { iterations: usize::MAX, ..d.clone() },
        ];
        for o in &bad_options {
            assert!(matches!(check(&good, o), PsoError::BadOption(_)), "{o:?}");
        }
        let wide = cube(1, -10.0, 10.0);
        let huge = PsoOptions { velocity_fraction: f64::MAX, ..d.clone() };
        assert!(matches!(check(&wide, &huge), PsoError::BadOption(m) if m.contains("x0")));
        assert_eq!(calls.load(Ordering::Relaxed), 0);
    }

    #[test]
    fn fitness_error_aborts_with_the_position() {
        let seen = Mutex::new(Vec::new());
        let mut records = 0;
        let err = minimize(
            &cube(2, 0.0, 1.0),
            &PsoOptions { threads: Some(4), ..PsoOptions::default() },
            |x| {
                seen.lock().unwrap().push(x.to_vec());
                if x[0] > 0.9 { Err(format!("diverged at {}", x[0])) } else { sphere(x) }
            },
            |_| records += 1,
        )
        .unwrap_err();
        match &err {
            PsoError::Evaluation { position, message } => {
                assert!(position[0] > 0.9);
                assert_eq!(message, &format!("diverged at {}", position[0]));
                assert!(seen.lock().unwrap().contains(position));
            }
            e => panic!("{e:?}"),
        }
        assert!(err.to_string().contains("diverged at"));
        assert!(records <= 20);
        // Deterministic: the same error whatever the thread count.
        let again = minimize(
            &cube(2, 0.0, 1.0),
            &PsoOptions { threads: Some(1), ..PsoOptions::default() },
            |x| if x[0] > 0.9 { Err(format!("diverged at {}", x[0])) } else { sphere(x) },
            |_| {},
        )
        .unwrap_err();
        assert_eq!(again, err);
    }

    #[test]
    fn non_finite_fitness_is_infinity_and_never_best() {
        // The unconstrained optimum (−1, 0) lies where the fitness is NaN (x0 < 0), and it is −∞
        // where x1 < −0.5: neither may win, so the best is (0, 0) with fitness 1.
        let f = |x: &[f64]| {
            if x[0] < 0.0 {
                Ok(f64::NAN)
            } else if x[1] < -0.5 {
                Ok(f64::NEG_INFINITY)
            } else {
                Ok((x[0] + 1.0).powi(2) + x[1] * x[1])
            }
        };
        let r = minimize(&cube(2, -2.0, 2.0), &opts(20, 40, 5), f, |_| {}).unwrap();
        assert!(r.best_fitness.is_finite());
        assert!(r.best_position[0] >= 0.0 && r.best_position[1] >= -0.5, "{:?}", r.best_position);
        assert!((r.best_fitness - 1.0).abs() < 1e-2, "{}", r.best_fitness);
        assert!(r.history.iter().all(|h| h.best_fitness.is_finite()));
        assert!(r.history.iter().any(|h| h.mean_fitness == f64::INFINITY));

        // All evaluations diverge: the run still completes, with +∞ and the first position.
        let mut first = None;
        let r = minimize(
            &cube(2, -2.0, 2.0),
            &opts(5, 3, 5),
            |_| Ok(f64::NAN),
            |rec| {
                first.get_or_insert(rec.best_position.clone());
            },
        )
        .unwrap();
        assert_eq!(r.best_fitness, f64::INFINITY);
        assert_eq!(Some(r.best_position), first);
    }

    #[test]
    fn ties_go_to_the_lower_index() {
        // A flat fitness: the global best is particle 0 of the initial swarm forever.
        let bounds = cube(2, 0.0, 1.0);
        let r = run(&bounds, &opts(10, 5, 2), |_| Ok(1.0));
        assert_eq!(r.best_fitness, 1.0);
        assert!(r.history.iter().all(|h| h.best_position == r.history[0].best_position));
        // Particle 0's initial position is the first thing drawn.
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let x0 = unit(&mut rng);
        let _v0 = unit(&mut rng);
        let y0 = unit(&mut rng);
        assert_eq!(r.best_position, vec![x0, y0]);
    }

    #[test]
    fn errors_display_the_problem() {
        let b = PsoError::BadBound { name: "sigma".into(), lo: 2.0, hi: 0.01 };
        assert!(b.to_string().contains("sigma") && b.to_string().contains("[2, 0.01]"));
        assert!(PsoError::NoVariables.to_string().contains("no decision variables"));
        assert!(PsoError::ZeroParticles.to_string().contains("particle"));
        assert!(PsoError::ZeroIterations.to_string().contains("iteration"));
        assert!(PsoError::BadOption("c1 bad".into()).to_string().contains("c1 bad"));
        let e: Box<dyn std::error::Error> = Box::new(PsoError::NoVariables);
        assert!(!e.to_string().is_empty());
    }

    #[test]
    fn an_initial_position_is_never_beaten_by_worse() {
        // A needle at (0.3, 0.3) that random particles are unlikely to hit exactly.
        let needle =
            |x: &[f64]| Ok(if (x[0] - 0.3).abs() < 1e-9 && (x[1] - 0.3).abs() < 1e-9 { -1.0 } else { x[0] * x[0] });
        let bounds = [Bound::new("a", -1.0, 1.0), Bound::new("b", -1.0, 1.0)];
        let o = PsoOptions { particles: 5, iterations: 3, initial: Some(vec![0.3, 0.3]), ..PsoOptions::default() };
        let r = minimize(&bounds, &o, needle, |_| {}).unwrap();
        assert_eq!(r.best_fitness, -1.0);
        assert_eq!(r.history[0].best_position, vec![0.3, 0.3]);
        let bad = PsoOptions { initial: Some(vec![0.3]), ..o };
        assert!(matches!(minimize(&bounds, &bad, needle, |_| {}), Err(PsoError::BadOption(_))));
    }

    #[test]
    fn a_run_resumed_from_any_round_equals_the_uninterrupted_one() {
        let bounds = cube(3, -5.12, 5.12);
        let o = PsoOptions { threads: Some(2), ..opts(8, 6, 13) };
        let mut states = Vec::new();
        let full = minimize_from(&bounds, &o, None, rastrigin, |_| {}, |st| states.push(st.clone())).unwrap();
        assert_eq!(states.len(), 7);
        for st in states {
            let k = st.iteration;
            let mut seen = Vec::new();
            let again = minimize_from(&bounds, &o, Some(st), rastrigin, |r| seen.push(r.iteration), |_| {}).unwrap();
            assert_eq!(again, full, "resumed after round {k}");
            assert_eq!(seen, ((k + 1)..=6).collect::<Vec<_>>());
        }
        let mut other = None;
        minimize_from(&bounds, &o, None, rastrigin, |_| {}, |st| other = Some(st.clone())).unwrap();
        let wrong_seed = PsoOptions { seed: 14, ..o.clone() };
        let e = minimize_from(&bounds, &wrong_seed, other.clone(), rastrigin, |_| {}, |_| {}).unwrap_err();
        assert!(e.to_string().contains("seed 13"), "{e}");
        let e = minimize_from(&cube(2, -1.0, 1.0), &o, other, rastrigin, |_| {}, |_| {}).unwrap_err();
        assert!(e.to_string().contains("2 dimensions"), "{e}");
    }
}
