//! The time loop: PIMPLE (Ferziger & Peric 2002, sec. 7.3; OpenFOAM's pimpleFoam) on the same
//! momentum predictor, pressure corrector and turbulence update as the steady loop, with the
//! second-order backward time derivative.
//!
//! Each time step iterates the steps (outer correctors) until the step's residuals fall below the
//! outer tolerance, the last iteration unrelaxed, so the answer of a step is that of the implicit
//! scheme. Where a steady RANS answer does not exist (a shedding or flapping jet), the loop runs
//! until the time means of dp_total and the port force over whole periods have settled, and
//! reports them with their range and the dominant frequency.

use crate::coupling::OuterStep;
use crate::cycle::{whole_periods, CycleStats};
use crate::error::SolverError;
use crate::flow::{Flow, Residuals, TimeLevels};
use crate::monitor::Sample;
use crate::pressure;
use crate::simple::SimpleSolver;
use crate::statistics::{self, Drift, MeanInterval};
use crate::terms::ddt::TimeScheme;
use crate::u_eqn::Inertia;
use geometry::{R, Z};
use serde::Serialize;

/// Controls of one time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeControls {
    /// Time step, s.
    pub dt_s: f64,
    /// Outer iterations a step may take at most.
    pub outer_correctors: usize,
    /// A step ends when its largest residual is below this.
    pub outer_tolerance: f64,
    /// Momentum relaxation of the outer iterations before the last.
    pub relax_u: f64,
    /// Turbulence relaxation of the outer iterations.
    pub relax_turbulence: f64,
    /// Turbulence solved on the last outer iteration of a step only (pimpleFoam's
    /// `turbOnFinalIterOnly`, its default): the earlier ones couple momentum and pressure.
    pub turbulence_on_final_only: bool,
}

/// When the time loop's means are known well enough.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AverageStop {
    /// Steps the loop may take at most.
    pub max_steps: usize,
    /// Steps between two looks at the means' confidence intervals.
    pub check_steps: usize,
    /// The loop stops when the 95 % half-width of the mean of dp_total and of the port force,
    /// each relative to its mean, is below this.
    pub mean_tolerance: f64,
    /// Whole periods of dp_total the averaging window must hold for a dominant frequency.
    pub min_periods: usize,
}

impl AverageStop {
    /// The settings' stop: the means known to `integral_tolerance` (the steady loop's settled
    /// integrals hold the same bound), within twice `max_iterations` steps.
    pub fn for_settings(settings: &crate::settings::SolverSettings) -> AverageStop {
        AverageStop {
            max_steps: 2 * settings.max_iterations,
            check_steps: 10,
            mean_tolerance: settings.integral_tolerance,
            min_periods: 3,
        }
    }
}

/// Cell Courant number of the automatic time step, reached over [`COURANT_VOLUME_FRACTION`] of the
/// fluid: the flow moves at most one cell a step there.
pub const COURANT_TIME: f64 = 1.0;
/// The fraction of the fluid's volume held to [`COURANT_TIME`]: the rest is the port bore's
/// finest cells, where the implicit backward scheme runs at a few times that (on the seed sudden
/// port with SST the time mean moved 0.06 % from half to four times this step, 200 times the
/// step of Courant 1 in every cell; BENCHMARKS.md section 1).
pub const COURANT_VOLUME_FRACTION: f64 = 0.95;
/// Outer iterations a step may take after back-offs: those of the time loop before issue 33,
/// which held a laminar central-differencing port with unrelaxed SIMPLE for 100 steps.
pub const MAX_OUTER_CORRECTORS: usize = 10;
/// Outer iterations of a step at most: two relaxed and the unrelaxed last. On the seed sudden port
/// with SST two in all were 0.37 % low, three within 0.015 % of five (steps converged to the outer
/// tolerance; BENCHMARKS.md section 1).
pub const OUTER_CORRECTORS: usize = 3;

impl TimeControls {
    /// Controls for `flow` on `solver`'s mesh: the step of [`COURANT_TIME`] over
    /// [`COURANT_VOLUME_FRACTION`] of the fluid and [`OUTER_CORRECTORS`] outer iterations.
    pub fn for_flow(solver: &SimpleSolver, flow: &Flow) -> TimeControls {
        TimeControls {
            dt_s: courant_step(solver, flow, COURANT_TIME, COURANT_VOLUME_FRACTION),
            outer_correctors: OUTER_CORRECTORS,
            outer_tolerance: 1e-3,
            relax_u: 0.9,
            relax_turbulence: 0.9,
            turbulence_on_final_only: true,
        }
    }
}

/// The step at which the cell Courant number `dt sum_f |phi_f| / (2 rho V)` is at most `courant`
/// in the cells that hold `volume_fraction` of the fluid's volume, the slowest first (1: all cells).
pub fn courant_step(solver: &SimpleSolver, flow: &Flow, courant: f64, volume_fraction: f64) -> f64 {
    let mesh = &solver.mesh;
    let g = &mesh.mesh;
    let rho = solver.fluid.density_kg_m3;
    let mut out = vec![0.0; g.n_cells()];
    for (f, o, n) in mesh.internal_faces() {
        out[o] += flow.phi[f].abs();
        out[n] += flow.phi[f].abs();
    }
    for (b, o) in mesh.boundary_faces() {
        out[o] += flow.phi[mesh.n_internal() + b].abs();
    }
    // (Courant number per second, volume) of each cell, slowest first.
    let mut rates: Vec<(f64, f64)> = (0..g.n_cells())
        .map(|i| (out[i] / (2.0 * rho * g.cell_volume[i]), g.cell_volume[i]))
        .collect();
    rates.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = rates.iter().map(|r| r.1).sum();
    let mut held = 0.0;
    let mut rate = rates.last().map_or(0.0, |r| r.0);
    for (r, v) in &rates {
        held += v;
        if held >= volume_fraction * total * (1.0 - 1e-12) {
            rate = *r;
            break;
        }
    }
    courant / rate.max(1e-300)
}

/// What a time-averaged answer is.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct TimeAverage {
    /// Time steps taken (with those before a back-off).
    pub time_steps: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Simulated time, s (with that before a back-off).
    pub time_s: f64,
    /// Steps of the averaging window (the last ones; those before are the start-up transient).
    pub averaged_steps: usize,
    /// Dominant frequency of dp_total over the window, Hz (`None` with fewer than the stop's
    /// whole periods: the flow settled to a steady or irregular state).
    pub dominant_frequency_hz: Option<f64>,
    /// Whole periods of dp_total in the window.
    pub periods: usize,
    /// dp_total over the window, Pa.
    pub dp_total_pa: CycleStats,
    /// Port force over the window, N.
    pub force_z_n: CycleStats,
    /// The mean of dp_total with its 95 % confidence interval, Pa (`None` when the window was too
    /// short for independent batches).
    pub dp_total_interval: Option<MeanInterval>,
    /// The mean of the port force with its 95 % confidence interval, N.
    pub force_z_interval: Option<MeanInterval>,
    /// Without intervals (the series too correlated for them: a slow approach to a steady state),
    /// the change of dp_total between the means of the window's halves, Pa.
    pub dp_total_drift: Option<Drift>,
    /// The same of the port force, N.
    pub force_z_drift: Option<Drift>,
    /// True when both means are known to the stop's tolerance (by their intervals or, without
    /// them, by a drift below it); false when the step budget ran out first.
    pub settled: bool,
}

/// The time loop's result: the mean flow of the averaging window and the statistics.
#[derive(Debug, Clone)]
pub struct TransientSolution {
    /// Time mean of the flow over the averaging window.
    pub mean_flow: Flow,
    /// The statistics.
    pub average: TimeAverage,
    /// Residuals of every outer iteration, numbered on from `first_iteration`.
    pub history: Vec<Residuals>,
    /// Integrals of every outer iteration (each row of a step holds the step's final integrals).
    pub samples: Vec<Sample>,
    /// Simulated time (s) and integrals at the end of every step.
    pub time_series: Vec<(f64, Sample)>,
}

impl SimpleSolver {
    /// One time step of `dt_s` from `levels`: outer iterations until the residuals fall below
    /// the tolerance (the last one unrelaxed); returns their residuals. With the turbulence on
    /// the last iteration only, every iteration of the step carries that one solve's residuals.
    pub fn time_step(
        &mut self,
        flow: &mut Flow,
        levels: &TimeLevels,
        scheme: TimeScheme,
        controls: &TimeControls,
        first_iteration: usize,
    ) -> Result<Vec<Residuals>, SolverError> {
        let mut out: Vec<Residuals> = Vec::new();
        let mut final_pass = false;
        for outer in 0..controls.outer_correctors {
            let alpha = if final_pass { 1.0 } else { controls.relax_u };
            let inertia = Inertia::Transient {
                dt_s: controls.dt_s,
                scheme,
                alpha,
                levels,
            };
            let step = OuterStep {
                iteration: first_iteration + outer,
                inertia,
                relax_turbulence: controls.relax_turbulence,
                turbulence: final_pass || !controls.turbulence_on_final_only,
            };
            let r = self.outer_iteration(flow, &step)?;
            let largest = r.max();
            out.push(r);
            if final_pass {
                break;
            }
            final_pass =
                largest < controls.outer_tolerance || outer + 2 == controls.outer_correctors;
        }
        if controls.turbulence_on_final_only {
            if let Some(last) = out.last().map(|r| r.turbulence.clone()) {
                out.iter_mut().for_each(|r| r.turbulence.clone_from(&last));
            }
        }
        Ok(out)
    }

    /// Marches `flow` in time until the means of dp_total and the port force are known to
    /// `stop.mean_tolerance` or the step budget is spent; iterations are numbered on from
    /// `first_iteration`.
    pub fn solve_transient(
        &mut self,
        mut flow: Flow,
        controls: &TimeControls,
        stop: &AverageStop,
        first_iteration: usize,
        mut observe: impl FnMut(&Residuals),
    ) -> Result<TransientSolution, SolverError> {
        let rho = self.fluid.density_kg_m3;
        let start = std::time::Instant::now();
        let mut history: Vec<Residuals> = Vec::new();
        let mut samples: Vec<Sample> = Vec::new();
        let mut steps: Vec<Sample> = Vec::new();
        let mut times: Vec<f64> = Vec::new();
        let mut levels = self.levels_of(&flow, None);
        let mut window = WindowMean::new(&flow, stop.check_steps.max(1));
        let mut iteration = first_iteration;
        let mut means = None;
        let mut controls = *controls;
        // The step of Courant 1 in every cell: where backing off ends.
        let floor_s = courant_step(self, &flow, COURANT_TIME, 1.0).min(controls.dt_s);
        let (mut euler, mut time_s, mut taken) = (true, 0.0, 0);
        // What a back-off starts again from: the loop's own start (a step that fails has
        // usually been going wrong for some steps).
        let initial = self.snapshot(first_iteration, &flow);
        for attempt in 1..=stop.max_steps {
            // The first step (and the first after a back-off) has no level n-1: implicit Euler.
            let scheme = if euler {
                TimeScheme::Euler
            } else {
                TimeScheme::Backward
            };
            let backs_off =
                controls.dt_s > floor_s || controls.outer_correctors < MAX_OUTER_CORRECTORS;
            let rs = match self.time_step(&mut flow, &levels, scheme, &controls, iteration) {
                Ok(rs) => rs,
                Err(e) => match backs_off.then_some(&initial) {
                    // The large step is the implicit scheme's to take, not a stability limit; when
                    // a step fails the loop starts again from its own start at half the step and
                    // twice the outer iterations, down to the step of Courant 1 in every cell and
                    // up to MAX_OUTER_CORRECTORS, the series anew.
                    Some(initial) => {
                        self.restore(initial, &mut flow);
                        self.previous = None;
                        self.grad_u = None;
                        controls.dt_s = (0.5 * controls.dt_s).max(floor_s);
                        controls.outer_correctors =
                            (2 * controls.outer_correctors).min(MAX_OUTER_CORRECTORS);
                        levels = self.levels_of(&flow, None);
                        euler = true;
                        steps.clear();
                        times.clear();
                        window = WindowMean::new(&flow, stop.check_steps.max(1));
                        continue;
                    }
                    None => return Err(e),
                },
            };
            euler = false;
            taken += 1;
            time_s += controls.dt_s;
            let step = steps.len() + 1;
            iteration += rs.len();
            for r in &rs {
                observe(r);
            }
            let seconds = start.elapsed().as_secs_f64();
            let sample = Sample::of(
                &self.mesh,
                &flow,
                rho,
                &self.mu_face,
                iteration - 1,
                seconds,
            );
            // One record row per outer iteration; the step's integrals on each of its rows.
            for r in &rs {
                samples.push(Sample {
                    iteration: r.iteration,
                    ..sample
                });
            }
            history.extend(rs);
            steps.push(sample);
            times.push(time_s);
            levels = self.levels_of(&flow, Some(levels));
            window.add(&flow);
            if step.is_multiple_of(stop.check_steps.max(1)) || attempt == stop.max_steps {
                let m = Means::of(&steps);
                let known = m.known_to(stop.mean_tolerance);
                means = Some(m);
                if known {
                    break;
                }
            }
        }
        let means = means.unwrap_or_else(|| Means::of(&steps));
        let settled = means.known_to(stop.mean_tolerance);
        let from = means.from;
        let stats = window_statistics(
            &times[from..],
            &steps[from..],
            &means,
            stop.min_periods,
            stop.mean_tolerance,
        );
        let (stats, periods, frequency) = stats;
        let [dp, force] = stats;
        Ok(TransientSolution {
            mean_flow: window.mean_from(from),
            average: TimeAverage {
                time_steps: taken,
                dt_s: controls.dt_s,
                time_s,
                averaged_steps: steps.len() - from,
                dominant_frequency_hz: frequency,
                periods,
                dp_total_pa: dp,
                force_z_n: force,
                dp_total_interval: means.intervals.map(|i| i[0]),
                force_z_interval: means.intervals.map(|i| i[1]),
                dp_total_drift: means.drifts.map(|d| d[0]),
                force_z_drift: means.drifts.map(|d| d[1]),
                settled,
            },
            history,
            samples,
            time_series: times.iter().zip(&steps).map(|(t, s)| (*t, *s)).collect(),
        })
    }

    /// The old time levels after a step that ended in `flow`: level n is `flow`, level n-1 the
    /// previous level n (or `flow` again on the first step).
    pub(crate) fn levels_of(&self, flow: &Flow, previous: Option<TimeLevels>) -> TimeLevels {
        let rho = self.fluid.density_kg_m3;
        let interp = pressure::interpolated_flux(&self.mesh, rho, &flow.u);
        let u_now = [flow.u[Z].internal.clone(), flow.u[R].internal.clone()];
        let turbulence_now = self
            .turbulence
            .as_ref()
            .map(|model| model.fields().iter().map(|f| f.internal.clone()).collect());
        match previous {
            Some(p) => {
                let [u_n, _] = p.u;
                let [phi_n, _] = p.phi;
                let [interp_n, _] = p.interp;
                TimeLevels {
                    u: [u_now, u_n],
                    phi: [flow.phi.clone(), phi_n],
                    interp: [interp, interp_n],
                    turbulence: match (turbulence_now, p.turbulence) {
                        (Some(now), Some([n, _])) => Some([now, n]),
                        (Some(now), None) => Some([now.clone(), now]),
                        _ => None,
                    },
                }
            }
            None => TimeLevels {
                u: [u_now.clone(), u_now],
                phi: [flow.phi.clone(), flow.phi.clone()],
                interp: [interp.clone(), interp],
                turbulence: turbulence_now.map(|t| [t.clone(), t]),
            },
        }
    }
}

/// The means of dp_total and the port force over the same window: the steps after the longer of
/// their two MSER-5 transients.
struct Means {
    /// The window's first step (0-based).
    from: usize,
    /// [dp_total, force] with their intervals, when both have one (their batches independent).
    intervals: Option<[MeanInterval; 2]>,
    /// [dp_total, force] drifts over the window when there are no intervals.
    drifts: Option<[Drift; 2]>,
}

impl Means {
    /// The means of `steps` after their transient, with their batch-means intervals; when the
    /// batches are too correlated for an interval (a slow approach to a steady state), with the
    /// drift between the halves of the window instead.
    fn of(steps: &[Sample]) -> Means {
        let dp: Vec<f64> = steps.iter().map(|x| x.dp_total_pa).collect();
        let force: Vec<f64> = steps.iter().map(|x| x.force_z_n).collect();
        let cut = statistics::mser5_truncation(&dp).max(statistics::mser5_truncation(&force));
        // Both intervals use the same last samples, as do both drifts.
        let intervals = statistics::batch_means(&dp, cut)
            .zip(statistics::batch_means(&force, cut))
            .map(|(a, b)| [a, b]);
        let drifts = match intervals {
            Some(_) => None,
            None => statistics::drift(&dp, cut)
                .zip(statistics::drift(&force, cut))
                .map(|(a, b)| [a, b]),
        };
        let from = match (intervals, drifts) {
            (Some([i, _]), _) => steps.len() - i.samples,
            (_, Some([d, _])) => steps.len() - d.samples,
            _ => cut.min(steps.len().saturating_sub(1)),
        };
        Means {
            from,
            intervals,
            drifts,
        }
    }

    /// Both means known to `tolerance`: by their intervals, or, without them, by a drift between
    /// the window's halves below it.
    fn known_to(&self, tolerance: f64) -> bool {
        let by_intervals = self
            .intervals
            .is_some_and(|i| i.iter().all(|i| i.relative_half_width() < tolerance));
        let by_drift = self
            .drifts
            .is_some_and(|d| d.iter().all(|d| d.relative_change() < tolerance));
        by_intervals || by_drift
    }

    /// The window's mean of quantity `q` (0: dp_total, 1: force), if there is one to report.
    fn mean(&self, q: usize) -> Option<f64> {
        self.intervals
            .map(|i| i[q].mean)
            .or(self.drifts.map(|d| d[q].mean))
    }
}

/// Statistics of the window: ([dp_total, force], whole periods, dominant frequency). The means
/// are the window's (those of the intervals or drifts when there are any), the ranges of all its
/// steps. A dominant frequency is that of dp_total's whole periods when it completes
/// `min_periods` of them with an amplitude of at least `tolerance` of its mean: a smaller swing
/// is below what the stop resolves, and its mean crossings are noise (the seed sudden port with
/// SST swings by 9e-4 and crosses its mean every five steps).
type WindowStats = ([CycleStats; 2], usize, Option<f64>);

fn window_statistics(
    t: &[f64],
    s: &[Sample],
    means: &Means,
    min_periods: usize,
    tolerance: f64,
) -> WindowStats {
    let dp: Vec<f64> = s.iter().map(|x| x.dp_total_pa).collect();
    let force: Vec<f64> = s.iter().map(|x| x.force_z_n).collect();
    let mut stats = [range_of(&dp), range_of(&force)];
    for (q, stat) in stats.iter_mut().enumerate() {
        if let Some(m) = means.mean(q) {
            stat.mean = m;
        }
    }
    let swings = stats[0].amplitude() >= tolerance * stats[0].mean.abs();
    match whole_periods(t, &dp) {
        Some((_, periods, period)) if periods >= min_periods && swings => {
            (stats, periods, Some(1.0 / period))
        }
        _ => (stats, 0, None),
    }
}

/// Mean and range of samples.
fn range_of(x: &[f64]) -> CycleStats {
    let n = x.len().max(1) as f64;
    CycleStats {
        mean: x.iter().sum::<f64>() / n,
        min: x.iter().copied().fold(f64::INFINITY, f64::min),
        max: x.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The running sums of the flow in chunks of steps, for the time mean over a window that starts
/// where the series' transient ends (known only at the stop). Adjacent chunks merge in pairs
/// when there are more than [`MAX_CHUNKS`], so memory stays bounded and a window's start falls
/// at most one chunk (at most 2/[`MAX_CHUNKS`] of the run) late.
struct WindowMean {
    /// (first step, steps, sum) of each closed chunk.
    chunks: Vec<(usize, usize, Flow)>,
    /// The open chunk.
    open: (usize, usize, Flow),
    chunk_steps: usize,
    steps: usize,
}

/// Closed chunks kept at most before pairs merge.
const MAX_CHUNKS: usize = 64;

impl WindowMean {
    fn new(flow: &Flow, chunk_steps: usize) -> WindowMean {
        let mut zero = flow.clone();
        scale_flow(&mut zero, 0.0);
        WindowMean {
            chunks: Vec::new(),
            open: (0, 0, zero),
            chunk_steps,
            steps: 0,
        }
    }

    fn add(&mut self, flow: &Flow) {
        add_flow(&mut self.open.2, flow);
        self.open.1 += 1;
        self.steps += 1;
        if self.open.1 == self.chunk_steps {
            let mut zero = self.open.2.clone();
            scale_flow(&mut zero, 0.0);
            let closed = std::mem::replace(&mut self.open, (self.steps, 0, zero));
            self.chunks.push(closed);
        }
        if self.chunks.len() > MAX_CHUNKS {
            let pairs = std::mem::take(&mut self.chunks);
            let mut it = pairs.into_iter();
            while let Some((first, n, mut sum)) = it.next() {
                match it.next() {
                    Some((_, m, other)) => {
                        add_flow(&mut sum, &other);
                        self.chunks.push((first, n + m, sum));
                    }
                    None => self.chunks.push((first, n, sum)),
                }
            }
            self.chunk_steps *= 2;
        }
    }

    /// The time mean of the steps from the first chunk that starts at or after `from` (0-based).
    fn mean_from(&self, from: usize) -> Flow {
        let mut mean = self.open.2.clone();
        let mut count = self.open.1;
        for (first, n, sum) in &self.chunks {
            if *first >= from {
                add_flow(&mut mean, sum);
                count += n;
            }
        }
        scale_flow(&mut mean, 1.0 / count.max(1) as f64);
        mean
    }
}

/// `s += flow` on every field a mean is taken of.
fn add_flow(s: &mut Flow, flow: &Flow) {
    for c in [Z, R] {
        add_to(&mut s.u[c].internal, &flow.u[c].internal);
        add_to(&mut s.u[c].boundary, &flow.u[c].boundary);
    }
    add_to(&mut s.p.internal, &flow.p.internal);
    add_to(&mut s.p.boundary, &flow.p.boundary);
    add_to(&mut s.phi, &flow.phi);
    if let (Some(sk), Some(fk)) = (s.k.as_mut(), flow.k.as_ref()) {
        add_to(&mut sk.internal, &fk.internal);
        add_to(&mut sk.boundary, &fk.boundary);
    }
}

fn add_to(a: &mut [f64], b: &[f64]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}

fn scale_flow(f: &mut Flow, s: f64) {
    let scale = |v: &mut [f64]| v.iter_mut().for_each(|x| *x *= s);
    for c in [Z, R] {
        scale(&mut f.u[c].internal);
        scale(&mut f.u[c].boundary);
    }
    scale(&mut f.p.internal);
    scale(&mut f.p.boundary);
    scale(&mut f.phi);
    if let Some(k) = f.k.as_mut() {
        scale(&mut k.internal);
        scale(&mut k.boundary);
    }
}
