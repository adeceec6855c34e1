//! The steady loop: pseudo-transient continuation (or, with the relaxed start, SIMPLEC at fixed
//! relaxation and then pseudo-transient continuation when it fails), the time loop when no steady
//! answer exists.
//!
//! By default the loop starts with pseudo-transient continuation at the local Courant number of
//! SIMPLEC's relaxation: SIMPLEC at a fixed 0.8 held the seed ports' SST flows on continuity
//! plateaus or crept towards their steady states, which the growing pseudo-time step reaches.
//! The loop is given a [`StopCriterion`] and watches every iteration ([`Watch`]). When SIMPLEC
//! diverges (a residual far above its best, a linear-solver failure, the divergence limit) the
//! loop goes back to the best state it kept; when it stalls or runs into a limit cycle it goes on
//! from where it is; either way it continues with pseudo-transient continuation: the same
//! predictor and corrector with an implicit Euler pseudo-time term in place of the relaxation, at
//! a local Courant number that grows as the residuals fall (switched evolution relaxation, Mulder
//! & van Leer 1985; Kelley & Keyes 1998). A limit cycle that survives the smallest pseudo-time
//! steps is the unsteadiness of the flow itself, and the time loop takes over. The switch is
//! recorded in the solution, and the answer's kind is what the stop criterion found, never more.

use crate::anderson::Anderson;
use crate::coupling::OuterStep;
use crate::error::SolverError;
use crate::flow::{Flow, Residuals};
use crate::monitor::{Approach, Convergence, IntegralMonitor, Sample};
use crate::settings::SteadyStart;
use crate::simple::SimpleSolver;
use crate::stop::{StopCriterion, Trend, Watch};
use crate::transient::{AverageStop, TimeAverage, TimeControls};
use crate::turbulence::TurbulenceState;
use crate::u_eqn::Inertia;
use geometry::{R, Z};
use serde::Serialize;

/// A finished solve.
#[derive(Debug, Clone)]
pub struct Solution {
    /// The final flow state.
    pub flow: Flow,
    /// Residuals of every iteration.
    pub history: Vec<Residuals>,
    /// Inlet pressure, dp_total, port force and elapsed time of every iteration.
    pub samples: Vec<Sample>,
    /// True when the solve converged (by residuals or by settled integrals).
    pub converged: bool,
    /// How the solve ended.
    pub convergence: Convergence,
    /// Relative variation of dp_total and port force over the last settling window, if measured.
    pub integral_variation: Option<f64>,
    /// The rate of approach and estimated remaining change of the integrals at the last
    /// iteration of the steady loop, if measured.
    pub approach: Option<Approach>,
    /// The algorithm switches, in order (empty when SIMPLEC answered).
    pub fallbacks: Vec<Fallback>,
    /// The time statistics when the answer is (or was sought as) a time average.
    pub time_average: Option<TimeAverage>,
    /// Simulated time (s) and integrals at the end of every time step of the time loop.
    pub time_series: Vec<(f64, Sample)>,
}

/// Why and when the loop changed algorithm.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Fallback {
    /// The iteration at which the switch was made.
    pub iteration: usize,
    /// The algorithm that gave no answer.
    pub from: String,
    /// What it did: "diverging", "stalled", "ran out of iterations" or the error it stopped with.
    pub reason: String,
    /// The iteration whose state the next algorithm started from.
    pub restarted_from: usize,
    /// The algorithm that took over.
    pub to: String,
}

/// The algorithms of the steady loop, in the order it tries them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Algorithm {
    Simplec,
    PseudoTransient,
    TimeAccurate,
}

impl Algorithm {
    /// The name `fallbacks` and the notes give it.
    fn name(self) -> &'static str {
        match self {
            Algorithm::Simplec => "SIMPLEC",
            Algorithm::PseudoTransient => "pseudo-transient continuation",
            Algorithm::TimeAccurate => "time-accurate PIMPLE",
        }
    }
}

/// Courant number pseudo-transient continuation starts at: each cell's implicit inertia equals
/// its steady `a_P`, an effective relaxation of 1/2, where every SIMPLEC failure of the geometry
/// battery that relaxation 0.5 was tried on converged.
const COURANT_START: f64 = 1.0;
/// Largest local Courant number: inertia of 1/20 of `a_P`, SIMPLEC's relaxation 0.95 and more
/// than the default 0.8 (Courant 4), so the step may outgrow the relaxation that failed only
/// while the residuals keep falling.
const COURANT_MAX: f64 = 20.0;
/// Times a continuity plateau halves the Courant numbers before the time loop takes it: the thin
/// gaps behind a 10-degree entry cone at Re_port 3 000 (tests/robust.rs, k-epsilon, started
/// pseudo-transient) drifted onto one at Courant 20 that the time loop then left for a steady
/// state (continuity 1e-5); with the warm-start floor below, 3 more SST battery points answer steady.
const PLATEAU_BACK_OFFS: usize = 1;
/// The normalised residual a cold start's first iterations lie above (continuity 1-10, momentum
/// 0.1-1 on the seed ports): the switched evolution relaxation measures its fall from here at least.
const COLD_START_RESIDUAL: f64 = 1.0;
/// Times pseudo-transient continuation halves its Courant numbers before it gives up: down to
/// 1/16 of the start, an effective relaxation of 0.06.
const BACK_OFFS: usize = 4;
/// Plain iterations before the Anderson acceleration starts (after the turbulence ramp): the
/// first iterations from a cold start are far from the map's linear range.
const ANDERSON_START: usize = 10;
/// The smallest fraction of the last iteration's value an accelerated turbulence field or eddy
/// viscosity may take.
const POSITIVE_FLOOR: f64 = 0.1;
/// Iterations between two saved states (the best one is what a diverging SIMPLEC restarts from).
const SNAPSHOT_EVERY: usize = 10;

/// A state to go back to.
#[derive(Debug, Clone)]
pub(crate) struct Snapshot {
    iteration: usize,
    flow: Flow,
    turbulence: Option<TurbulenceState>,
    mu_cell: Vec<f64>,
    mu_face: Vec<f64>,
}

/// How one phase ended.
enum PhaseEnd {
    Converged(Convergence),
    /// The budget was spent.
    Exhausted,
    Stalled(usize),
    /// Momentum and turbulence converged on a continuity plateau at the iteration.
    ContinuityPlateau(usize),
    /// A limit cycle of this period (iterations) was running at the iteration.
    LimitCycle(usize, usize),
    Diverging(usize, String),
}

/// The record a solve keeps across phases.
struct Record {
    history: Vec<Residuals>,
    samples: Vec<Sample>,
    monitor: IntegralMonitor,
    /// The approach at the last recorded iteration.
    approach: Option<Approach>,
    start: std::time::Instant,
}

impl Record {
    /// dp_total (Pa) of the last recorded iteration.
    fn last_dp_total(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.dp_total_pa)
    }
}

impl SimpleSolver {
    /// Solves from `flow` with the settings' stop criterion; `observe` sees every residual set.
    pub fn solve(
        &mut self,
        flow: Flow,
        observe: impl FnMut(&Residuals),
    ) -> Result<Solution, SolverError> {
        let stop = StopCriterion::steady(&self.settings);
        self.solve_steady(flow, &stop, observe)
    }

    /// Solves from `flow` until `stop` is met: pseudo-transient continuation (the relaxed start:
    /// SIMPLEC, then pseudo-transient continuation if SIMPLEC diverges, stalls or cycles); the
    /// time loop if that finds no steady answer either, reporting the time mean. Each steady phase
    /// has `stop.max_iterations` iterations.
    pub fn solve_steady(
        &mut self,
        mut flow: Flow,
        stop: &StopCriterion,
        mut observe: impl FnMut(&Residuals),
    ) -> Result<Solution, SolverError> {
        self.previous = None;
        self.grad_u = None;
        let mut record = Record {
            history: Vec::new(),
            samples: Vec::new(),
            monitor: IntegralMonitor::new(1, stop.settle_window, stop.integral_tolerance),
            approach: None,
            start: std::time::Instant::now(),
        };
        let mut best = self.snapshot(0, &flow);
        let mut fallbacks = Vec::new();
        let mut time_average = None;
        let mut time_series = Vec::new();
        let (mut end, mut from) = match self.steady_start() {
            SteadyStart::Relaxed => (
                self.simplec(&mut flow, stop, &mut record, &mut best, &mut observe),
                Algorithm::Simplec,
            ),
            SteadyStart::PseudoTransient => {
                // From the Courant number of SIMPLEC's own relaxation (alpha = Co / (1 + Co)).
                let alpha = self.settings.relax_u;
                let courant = (alpha / (1.0 - alpha)).clamp(COURANT_START, COURANT_MAX);
                let end = self.pseudo_transient(
                    &mut flow,
                    stop,
                    &mut record,
                    &mut best,
                    &mut observe,
                    courant,
                );
                (end, Algorithm::PseudoTransient)
            }
        };
        while from != Algorithm::TimeAccurate {
            let (iteration, reason) = match &end {
                PhaseEnd::Converged(_) => break,
                PhaseEnd::Exhausted => (record.history.len(), "ran out of iterations".to_string()),
                PhaseEnd::Stalled(it) => (*it, "stalled".to_string()),
                PhaseEnd::ContinuityPlateau(it) => (
                    *it,
                    "continuity on a plateau with momentum and turbulence converged".to_string(),
                ),
                PhaseEnd::LimitCycle(it, p) => (*it, format!("limit cycle of period {p}")),
                PhaseEnd::Diverging(it, why) => (*it, why.clone()),
            };
            // A flow whose mass balance alone will not settle is stationary, not steady: the
            // time loop answers it; pseudo-time steps would only march the same plateau.
            let to = match (from, &end) {
                (_, PhaseEnd::ContinuityPlateau(_)) => Algorithm::TimeAccurate,
                (Algorithm::Simplec, _) => Algorithm::PseudoTransient,
                _ => Algorithm::TimeAccurate,
            };
            let restarted_from = if matches!(end, PhaseEnd::Diverging(..)) {
                self.restore(&best, &mut flow);
                best.iteration
            } else {
                iteration
            };
            self.previous = None;
            self.grad_u = None;
            fallbacks.push(Fallback {
                iteration,
                from: from.name().to_string(),
                reason,
                restarted_from,
                to: to.name().to_string(),
            });
            record.monitor = IntegralMonitor::new(1, stop.settle_window, stop.integral_tolerance);
            if to == Algorithm::TimeAccurate {
                let controls = TimeControls::for_flow(self, &flow);
                let average_stop = AverageStop::for_settings(&self.settings);
                let first = record.history.len() + 1;
                let offset = record.start.elapsed().as_secs_f64();
                let mut t =
                    self.solve_transient(flow, &controls, &average_stop, first, &mut observe)?;
                // The time loop's clock starts at zero; the record's runs from the solve's start.
                t.samples.iter_mut().for_each(|s| s.seconds += offset);
                t.time_series
                    .iter_mut()
                    .for_each(|(_, s)| s.seconds += offset);
                record.history.extend(t.history);
                record.samples.extend(t.samples);
                flow = t.mean_flow;
                end = if t.average.settled {
                    PhaseEnd::Converged(Convergence::TimeAveraged)
                } else {
                    PhaseEnd::Exhausted
                };
                time_average = Some(t.average);
                time_series = t.time_series;
            } else {
                // A SIMPLEC that was still converging when its budget ran out, or that cycled
                // without diverging, goes on at the Courant number of its own relaxation
                // (alpha = Co / (1 + Co)); one that stalled or diverged starts over at the safe start.
                let alpha = self.settings.relax_u;
                let courant_start = match end {
                    PhaseEnd::Exhausted | PhaseEnd::LimitCycle(..) => {
                        (alpha / (1.0 - alpha)).clamp(COURANT_START, COURANT_MAX)
                    }
                    _ => COURANT_START,
                };
                end = self.pseudo_transient(
                    &mut flow,
                    stop,
                    &mut record,
                    &mut best,
                    &mut observe,
                    courant_start,
                );
            }
            from = to;
        }
        let convergence = match end {
            PhaseEnd::Converged(c) => c,
            _ => Convergence::NotConverged,
        };
        if let Some(model) = &self.turbulence {
            if time_average.is_none() {
                flow.k = Some(model.k().clone());
            }
        }
        if let Some(r) = self.reference_cell {
            let p_ref = flow.p.internal[r];
            flow.p.internal.iter_mut().for_each(|p| *p -= p_ref);
            flow.p.update_boundary(&self.mesh);
        }
        Ok(Solution {
            flow,
            history: record.history,
            samples: record.samples,
            converged: convergence != Convergence::NotConverged,
            convergence,
            integral_variation: record.monitor.variation(),
            approach: record.approach,
            fallbacks,
            time_average,
            time_series,
        })
    }

    /// SIMPLEC with the settings' relaxation until `stop` is met, the budget is spent, or the
    /// watch sees a divergence or a stall.
    fn simplec(
        &mut self,
        flow: &mut Flow,
        stop: &StopCriterion,
        record: &mut Record,
        best: &mut Snapshot,
        observe: &mut impl FnMut(&Residuals),
    ) -> PhaseEnd {
        let first = record.history.len() + 1;
        let mut watch = Watch::new(*stop, first);
        let mut anderson = Anderson::new(self.settings.anderson_depth);
        // The map is stationary once the turbulence relaxation's ramp is behind.
        let ramp = if self.turbulence.is_some() {
            self.settings.relax_ramp_iterations
        } else {
            0
        };
        let accelerate_from = ramp + ANDERSON_START;
        // The state the accelerated iteration starts from: the last combination once there is one.
        let mut start: Option<Vec<f64>> = None;
        for it in first..first + stop.max_iterations {
            let accelerate = self.settings.anderson_depth > 0 && it >= accelerate_from;
            let x = accelerate.then(|| start.take().unwrap_or_else(|| self.pack_state(flow)));
            let r = match self.relaxed_iteration(flow, it) {
                Ok(r) => r,
                Err(e) => return PhaseEnd::Diverging(it, e.to_string()),
            };
            if let Some(end) = self.record(flow, &r, stop, record, observe, true) {
                return end;
            }
            match watch.observe(&r, record.last_dp_total()) {
                Trend::Diverging => return PhaseEnd::Diverging(it, "diverging".to_string()),
                Trend::Stalled => return PhaseEnd::Stalled(it),
                Trend::LimitCycle(p) => return PhaseEnd::LimitCycle(it, p),
                Trend::ContinuityPlateau => return PhaseEnd::ContinuityPlateau(it),
                Trend::Improving => {}
            }
            self.keep_best(&watch, it, flow, best);
            if let Some(x) = x {
                let (g, blocks) = (self.pack_state(flow), self.state_blocks());
                let next = anderson.step(&x, &g, &blocks);
                start = Some(self.unpack_state(next, &g, flow));
            }
        }
        PhaseEnd::Exhausted
    }

    /// Pseudo-transient continuation until `stop` is met or the budget is spent. The local
    /// Courant number grows with the square root of the fall of the best residual (switched
    /// evolution relaxation on the best, not the latest, residual: a residual that oscillates
    /// does not pump the step up); a divergence sends it back to the best state and a stall goes
    /// on from the current one, both with the Courant numbers halved, at most `BACK_OFFS` times;
    /// so does a limit cycle, which local time steps may make as well as the flow.
    fn pseudo_transient(
        &mut self,
        flow: &mut Flow,
        stop: &StopCriterion,
        record: &mut Record,
        best: &mut Snapshot,
        observe: &mut impl FnMut(&Residuals),
        courant_start: f64,
    ) -> PhaseEnd {
        let first = record.history.len() + 1;
        let mut watch = Watch::new(*stop, first);
        let (mut start, mut cap) = (courant_start, COURANT_MAX);
        let mut courant = start;
        let mut reference: Option<f64> = None;
        let (mut back_offs, mut plateau_back_offs) = (0, 0);
        // The first iteration of the current run at the capped Courant number with the turbulence
        // relaxation's ramp behind: from there the map is stationary (SIMPLEC's at relaxation
        // Co / (1 + Co)), and once the rate window lies in that run the extrapolated stop holds.
        let mut capped_since: Option<usize> = None;
        let ramp = if self.turbulence.is_some() {
            self.settings.relax_ramp_iterations
        } else {
            0
        };
        for it in first..first + stop.max_iterations {
            let relax_turbulence = self.settings.relax_turbulence_at(it + 1 - first);
            if courant >= cap && it + 1 - first >= ramp {
                capped_since.get_or_insert(it);
            } else {
                capped_since = None;
            }
            let stationary =
                capped_since.is_some_and(|since| it >= since + crate::monitor::RATE_WINDOW);
            let step = OuterStep {
                iteration: it,
                inertia: Inertia::PseudoTime { courant },
                relax_turbulence,
                turbulence: true,
            };
            let trend = match self.outer_iteration(flow, &step) {
                Ok(r) => {
                    if let Some(end) = self.record(flow, &r, stop, record, observe, stationary) {
                        return end;
                    }
                    let trend = watch.observe(&r, record.last_dp_total());
                    self.keep_best(&watch, it, flow, best);
                    trend
                }
                Err(_) => Trend::Diverging,
            };
            // A plateau may be the flow's (stationary, not steady) or the large pseudo-time step's
            // own slow mode: once, the step is halved; a plateau that persists goes to the time
            // loop.
            if trend == Trend::ContinuityPlateau {
                if plateau_back_offs == PLATEAU_BACK_OFFS || back_offs == BACK_OFFS {
                    return PhaseEnd::ContinuityPlateau(it);
                }
                plateau_back_offs += 1;
            }
            if trend != Trend::Improving {
                if back_offs == BACK_OFFS {
                    return match trend {
                        Trend::Stalled => PhaseEnd::Stalled(it),
                        Trend::LimitCycle(p) => PhaseEnd::LimitCycle(it, p),
                        _ => PhaseEnd::Diverging(it, "diverging".to_string()),
                    };
                }
                back_offs += 1;
                if trend == Trend::Diverging {
                    self.restore(best, flow);
                }
                self.previous = None;
                self.grad_u = None;
                start *= 0.5;
                cap = (0.5 * cap).max(start);
                courant = start;
                reference = None;
                capped_since = None;
                watch = Watch::new(*stop, it + 1);
                continue;
            }
            // The first run measures the fall from a cold start's normalised residuals (O(1-10),
            // see `divergence_limit`) at least: a warm start near its answer takes the cap's
            // step at once; after a back-off the step grows again from where the residuals are.
            let floor = if back_offs == 0 {
                COLD_START_RESIDUAL
            } else {
                0.0
            };
            let r0 = *reference.get_or_insert(watch.best_residual().max(floor));
            courant = (start * (r0 / watch.best_residual()).sqrt()).clamp(start, cap);
        }
        PhaseEnd::Exhausted
    }

    /// Records iteration `r` (residuals, the integrals' sample); `Some` when `stop` is met.
    /// `extrapolate` allows the extrapolated stop: only a stationary iteration (SIMPLEC at fixed
    /// relaxation, or pseudo-time steps at a Courant number that has stayed at its cap over the
    /// rate window, once the turbulence relaxation's ramp is behind it) contracts at a steady
    /// rate; pseudo-time steps that grow with the residuals' fall do not, and on a battery port
    /// (b17-37 reversed, open) they approached a state 2e-3 from the mean of the unsteady flow
    /// the time loop then found.
    fn record(
        &self,
        flow: &Flow,
        r: &Residuals,
        stop: &StopCriterion,
        record: &mut Record,
        observe: &mut impl FnMut(&Residuals),
        extrapolate: bool,
    ) -> Option<PhaseEnd> {
        observe(r);
        record.history.push(r.clone());
        let seconds = record.start.elapsed().as_secs_f64();
        let rho = self.fluid.density_kg_m3;
        let sample = Sample::of(&self.mesh, flow, rho, &self.mu_face, r.iteration, seconds);
        record.samples.push(sample);
        if r.max() < stop.tolerance {
            return Some(PhaseEnd::Converged(Convergence::Residuals));
        }
        record
            .monitor
            .push(r.iteration, [sample.dp_total_pa, sample.force_z_n]);
        record.approach = record.monitor.approach(&record.history, stop.tolerance);
        let asymptotic = r.transport() < stop.plateau_tolerance;
        if asymptotic && r.continuity < stop.plateau_continuity && record.monitor.settled() {
            return Some(PhaseEnd::Converged(Convergence::Integrals));
        }
        let ramp = if self.turbulence.is_some() {
            self.settings.relax_ramp_iterations
        } else {
            0
        };
        let stationary = extrapolate && r.iteration >= ramp + crate::monitor::RATE_WINDOW;
        let remaining = record
            .approach
            .and_then(|a| a.remaining)
            .filter(|_| stationary);
        // The continuity gate of the settled-integrals stop holds here too: a battery port
        // (b16-23) fell to momentum residuals of 3e-5 at continuity 2e-2 and sat on that plateau,
        // 1 % from the mean of the time loop that answered it.
        if asymptotic
            && r.continuity < stop.plateau_continuity
            && remaining.is_some_and(|e| e < stop.integral_tolerance)
        {
            return Some(PhaseEnd::Converged(Convergence::Extrapolated));
        }
        None
    }

    /// Saves the state of iteration `it` when it is the best so far and the last save is old.
    fn keep_best(&self, watch: &Watch, it: usize, flow: &Flow, best: &mut Snapshot) {
        if watch.best_iteration() == it && it >= best.iteration + SNAPSHOT_EVERY {
            *best = self.snapshot(it, flow);
        }
    }

    /// The steady loop's first algorithm: the settings', else the turbulence model's, else
    /// (laminar flow) pseudo-transient continuation.
    pub fn steady_start(&self) -> SteadyStart {
        self.settings.steady_start.unwrap_or_else(|| {
            self.turbulence
                .as_ref()
                .map_or(SteadyStart::PseudoTransient, |m| m.steady_start())
        })
    }

    /// The lengths of the blocks of [`SimpleSolver::pack_state`]: u_z, u_r, p (cells), phi
    /// (faces), then in turbulent flow the model's two fields and mu_t (cells).
    fn state_blocks(&self) -> Vec<usize> {
        let (nc, nf) = (self.mesh.n_cells(), self.mesh.mesh.n_faces());
        let mut blocks = vec![nc, nc, nc, nf];
        if let Some(model) = &self.turbulence {
            // Each transported field and mu_t.
            blocks.extend(vec![nc; model.base().fields.len() + 1]);
        }
        blocks
    }

    /// Everything the next outer iteration reads, as one vector: the velocity, pressure and
    /// face fluxes, and the turbulence fields with the eddy viscosity (the Rhie-Chow history,
    /// the gradients and the effective viscosity follow from these).
    fn pack_state(&self, flow: &Flow) -> Vec<f64> {
        let mut x = Vec::with_capacity(self.state_blocks().iter().sum());
        x.extend_from_slice(&flow.u[Z].internal);
        x.extend_from_slice(&flow.u[R].internal);
        x.extend_from_slice(&flow.p.internal);
        x.extend_from_slice(&flow.phi);
        if let Some(model) = &self.turbulence {
            for field in model.fields() {
                x.extend_from_slice(&field.internal);
            }
            x.extend_from_slice(model.mu_t());
        }
        x
    }

    /// Sets the state to `x` (see [`SimpleSolver::pack_state`]) and returns it as set. The
    /// turbulence fields and mu_t stay positive: a value the combination takes below a tenth of
    /// `g`'s (the state the last iteration left) is raised to it.
    fn unpack_state(&mut self, mut x: Vec<f64>, g: &[f64], flow: &mut Flow) -> Vec<f64> {
        let (nc, nf) = (self.mesh.n_cells(), self.mesh.mesh.n_faces());
        let mesh = &self.mesh;
        for c in [Z, R] {
            flow.u[c].internal.copy_from_slice(&x[c * nc..(c + 1) * nc]);
            flow.u[c].update_boundary(mesh);
        }
        flow.p.internal.copy_from_slice(&x[2 * nc..3 * nc]);
        flow.p.update_boundary(mesh);
        flow.phi.copy_from_slice(&x[3 * nc..3 * nc + nf]);
        if let Some(model) = self.turbulence.as_mut() {
            let start = 3 * nc + nf;
            for (v, g) in x[start..].iter_mut().zip(&g[start..]) {
                *v = v.max(POSITIVE_FLOOR * g);
            }
            let base = model.base_mut();
            let n_fields = base.fields.len();
            for (k, field) in base.fields.iter_mut().enumerate() {
                let offset = start + k * nc;
                field.internal.copy_from_slice(&x[offset..offset + nc]);
                field.update_boundary(mesh);
            }
            let offset = start + n_fields * nc;
            base.mu_t.copy_from_slice(&x[offset..offset + nc]);
            let (cell, face) = model.effective_viscosity(mesh, &self.fluid);
            self.mu_cell = cell;
            self.mu_face = face;
            flow.sync_k(model.k());
        }
        let interp = crate::pressure::interpolated_flux(mesh, self.fluid.density_kg_m3, &flow.u);
        self.previous = Some((flow.phi.clone(), interp));
        self.grad_u = None;
        x
    }

    pub(crate) fn snapshot(&self, iteration: usize, flow: &Flow) -> Snapshot {
        Snapshot {
            iteration,
            flow: flow.clone(),
            turbulence: self.turbulence.as_ref().map(|ke| ke.state()),
            mu_cell: self.mu_cell.clone(),
            mu_face: self.mu_face.clone(),
        }
    }

    pub(crate) fn restore(&mut self, s: &Snapshot, flow: &mut Flow) {
        *flow = s.flow.clone();
        if let (Some(ke), Some(state)) = (self.turbulence.as_mut(), &s.turbulence) {
            ke.restore(state);
        }
        self.mu_cell.clone_from(&s.mu_cell);
        self.mu_face.clone_from(&s.mu_face);
    }
}
