//! The time loop: PIMPLE (Ferziger & Peric 2002, sec. 7.3; OpenFOAM's pimpleFoam) on the same
//! momentum predictor, pressure corrector and turbulence update as the steady loop, with the
//! second-order backward time derivative.
//!
//! Each time step iterates the steps (outer correctors) until the step's residuals fall below the
//! outer tolerance, the last iteration unrelaxed, so the answer of a step is that of the implicit
//! scheme. Where a steady RANS answer does not exist (a shedding or flapping jet), the loop runs
//! until the time means of dp_total and the port force over whole periods have settled, and
//! reports them with their range and the dominant frequency.

use crate::cycle::{whole_periods, CycleStats};
use crate::error::SolverError;
use crate::flow::{Flow, Residuals, TimeLevels};
use crate::monitor::Sample;
use crate::pressure;
use crate::simple::SimpleSolver;
use crate::terms::ddt::TimeScheme;
use crate::u_eqn::Inertia;
use geometry::{R, Z};
use serde::Serialize;

/// Controls of the time loop.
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
    /// Steps the loop may take at most.
    pub max_steps: usize,
    /// Steps per block: the means of the last two blocks are compared.
    pub block_steps: usize,
    /// Whole periods each block must hold before its mean counts.
    pub min_periods: usize,
    /// Relative change of the block means (of dp_total and the force) that counts as settled.
    pub mean_tolerance: f64,
}

/// Largest cell Courant number of the automatic time step: the jet's vortices move at most one
/// cell a step, which the second-order implicit scheme follows without visible damping.
pub const COURANT_TIME: f64 = 1.0;

impl TimeControls {
    /// Controls for `flow` on `solver`'s mesh: the step of [`COURANT_TIME`], blocks of 400 steps
    /// (a few shedding periods at a Strouhal number of 0.1-0.5 on the port's scale), at most twice
    /// the settings' `max_iterations` steps (10 blocks by default: the 35 time-averaged points of
    /// the geometry battery settled within 7) of at most 10 outer iterations each.
    pub fn for_flow(solver: &SimpleSolver, flow: &Flow) -> TimeControls {
        TimeControls {
            dt_s: courant_step(solver, flow, COURANT_TIME),
            outer_correctors: 10,
            outer_tolerance: 1e-3,
            relax_u: 0.9,
            relax_turbulence: 0.9,
            max_steps: 2 * solver.settings.max_iterations,
            block_steps: 400,
            min_periods: 3,
            // 1 %: well inside the 3 % the steady answers agree with simpleFoam to.
            mean_tolerance: 1e-2,
        }
    }
}

/// The step at which the largest cell Courant number `dt sum_f |phi_f| / (2 rho V)` is `courant`.
pub fn courant_step(solver: &SimpleSolver, flow: &Flow, courant: f64) -> f64 {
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
    let rate = (0..g.n_cells())
        .map(|i| out[i] / (2.0 * rho * g.cell_volume[i]))
        .fold(0.0f64, f64::max);
    courant / rate.max(1e-300)
}

/// What a time-averaged answer is.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct TimeAverage {
    /// Time steps taken.
    pub time_steps: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Simulated time, s.
    pub time_s: f64,
    /// Dominant frequency of dp_total, Hz (`None` when the flow settled to a steady state).
    pub dominant_frequency_hz: Option<f64>,
    /// Whole periods in the averaging block.
    pub periods: usize,
    /// dp_total over the averaging block, Pa.
    pub dp_total_pa: CycleStats,
    /// Port force over the averaging block, N.
    pub force_z_n: CycleStats,
    /// True when the block means settled; false when the step budget ran out first.
    pub settled: bool,
}

/// The time loop's result: the mean flow of the last block and the statistics.
#[derive(Debug, Clone)]
pub struct TransientSolution {
    /// Time mean of the flow over the last block.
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
    /// the tolerance (the last one unrelaxed); returns their residuals.
    pub fn time_step(
        &mut self,
        flow: &mut Flow,
        levels: &TimeLevels,
        scheme: TimeScheme,
        controls: &TimeControls,
        first_iteration: usize,
    ) -> Result<Vec<Residuals>, SolverError> {
        let mut out = Vec::new();
        let mut final_pass = false;
        for outer in 0..controls.outer_correctors {
            let alpha = if final_pass { 1.0 } else { controls.relax_u };
            let inertia = Inertia::Transient {
                dt_s: controls.dt_s,
                scheme,
                alpha,
                levels,
            };
            let r = self.iterate(
                flow,
                first_iteration + outer,
                inertia,
                controls.relax_turbulence,
            )?;
            out.push(r);
            if final_pass {
                break;
            }
            final_pass =
                r.max() < controls.outer_tolerance || outer + 2 == controls.outer_correctors;
        }
        Ok(out)
    }

    /// Marches `flow` in time until the block means of dp_total and the port force settle or the
    /// step budget is spent; iterations are numbered on from `first_iteration`.
    pub fn solve_transient(
        &mut self,
        mut flow: Flow,
        controls: &TimeControls,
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
        let mut sum = MeanFlow::new(&flow);
        let mut iteration = first_iteration;
        let mut previous_block: Option<[CycleStats; 2]> = None;
        let mut last_block: Option<(Flow, BlockStats, usize)> = None;
        let mut settled = false;
        for step in 1..=controls.max_steps {
            // The first step has no level n-1: implicit Euler.
            let scheme = if step == 1 {
                TimeScheme::Euler
            } else {
                TimeScheme::Backward
            };
            let rs = self.time_step(&mut flow, &levels, scheme, controls, iteration)?;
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
            times.push(step as f64 * controls.dt_s);
            levels = self.levels_of(&flow, Some(levels));
            sum.add(&flow);
            if step % controls.block_steps == 0 {
                let from = steps.len() - controls.block_steps;
                let stats = block_statistics(&times[from..], &steps[from..], controls.min_periods)
                    .unwrap_or_else(|| steady_statistics(&steps[from..]));
                let change = previous_block.map(|previous| {
                    (0..2)
                        .map(|q| {
                            let now = stats.0[q];
                            let scale = now.mean.abs().max(now.amplitude()).max(1e-300);
                            (now.mean - previous[q].mean).abs() / scale
                        })
                        .fold(0.0, f64::max)
                });
                previous_block = Some(stats.0);
                last_block = Some((sum.take(), stats, step));
                if change.is_some_and(|c| c < controls.mean_tolerance) {
                    settled = true;
                    break;
                }
            }
        }
        let (mean_flow, stats, step_count) = match last_block {
            Some(block) => block,
            None => {
                let stats = steady_statistics(&steps);
                (flow, stats, steps.len())
            }
        };
        let ([dp, force], periods, frequency) = stats;
        Ok(TransientSolution {
            mean_flow,
            average: TimeAverage {
                time_steps: step_count,
                dt_s: controls.dt_s,
                time_s: step_count as f64 * controls.dt_s,
                dominant_frequency_hz: frequency,
                periods,
                dp_total_pa: dp,
                force_z_n: force,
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
            .map(|model| model.fields().map(|f| f.internal.clone()));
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

/// Whole-period statistics of a block: ([dp_total, force], periods, frequency); `None` when
/// dp_total does not complete `min_periods` periods in it.
type BlockStats = ([CycleStats; 2], usize, Option<f64>);

fn block_statistics(t: &[f64], s: &[Sample], min_periods: usize) -> Option<BlockStats> {
    let dp: Vec<f64> = s.iter().map(|x| x.dp_total_pa).collect();
    let force: Vec<f64> = s.iter().map(|x| x.force_z_n).collect();
    let (dp_stats, periods, period) = whole_periods(t, &dp)?;
    if periods < min_periods {
        return None;
    }
    // The force over the same whole periods of dp_total: its own crossings may differ by a phase.
    let (force_stats, _, _) =
        whole_periods(t, &force).unwrap_or((steady_stats(&force), periods, period));
    Some(([dp_stats, force_stats], periods, Some(1.0 / period)))
}

/// Mean and range of the samples of a block without a period.
fn steady_statistics(s: &[Sample]) -> BlockStats {
    let dp: Vec<f64> = s.iter().map(|x| x.dp_total_pa).collect();
    let force: Vec<f64> = s.iter().map(|x| x.force_z_n).collect();
    ([steady_stats(&dp), steady_stats(&force)], 0, None)
}

fn steady_stats(x: &[f64]) -> CycleStats {
    let n = x.len().max(1) as f64;
    CycleStats {
        mean: x.iter().sum::<f64>() / n,
        min: x.iter().copied().fold(f64::INFINITY, f64::min),
        max: x.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The running sum of the flow over a block, for its time mean.
struct MeanFlow {
    sum: Flow,
    count: usize,
}

impl MeanFlow {
    fn new(flow: &Flow) -> MeanFlow {
        let mut sum = flow.clone();
        scale_flow(&mut sum, 0.0);
        MeanFlow { sum, count: 0 }
    }

    fn add(&mut self, flow: &Flow) {
        let s = &mut self.sum;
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
        self.count += 1;
    }

    /// The mean so far; the sum starts again.
    fn take(&mut self) -> Flow {
        let mut mean = self.sum.clone();
        scale_flow(&mut mean, 1.0 / self.count.max(1) as f64);
        scale_flow(&mut self.sum, 0.0);
        self.count = 0;
        mean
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
