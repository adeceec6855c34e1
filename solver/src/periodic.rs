//! The periodic loop: the time loop of [`crate::transient`] driven by a boundary motion of period
//! `T`, run cycle after cycle until the cycles repeat.
//!
//! Each step sets the patches to the drive's state at the new time level (a moving wall or end
//! plug at `x'(t)`, an inlet at that bulk velocity) and takes the same outer correctors as any
//! time step. The loop stops when each cycle's energy `E = int F_z U dt` and the first harmonic of
//! its port force agree to the tolerance with the cycle's before (or two before, for a flow that
//! alternates), twice in a row; the last cycle's step records and its flow at evenly spaced phases
//! are the answer.

use crate::boundary::PatchCondition;
use crate::error::SolverError;
use crate::flow::{Flow, Residuals};
use crate::report;
use crate::simple::SimpleSolver;
use crate::terms::ddt::TimeScheme;
use crate::transient::TimeControls;
use geometry::{PatchKind, R, Z};
use serde::Serialize;
use std::f64::consts::PI;

/// Controls of the periodic loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicControls {
    /// Period of the drive, s.
    pub period_s: f64,
    /// Time steps per period (the step is `period_s / steps_per_cycle`).
    pub steps_per_cycle: usize,
    /// Cycles run at least before the repeat test may end the loop.
    pub min_cycles: usize,
    /// Cycles run at most.
    pub max_cycles: usize,
    /// Relative difference of two cycles' energies (and of their port forces' first harmonics)
    /// that counts as the same cycle.
    pub energy_tolerance: f64,
    /// Flow states kept per cycle, at evenly spaced phases (0 keeps none).
    pub phases: usize,
    /// Time of the first time level, s (the drive's phase where the flow starts).
    pub start_time_s: f64,
    /// Outer correctors of each step.
    pub outer_correctors: usize,
    /// A step ends when its largest residual is below this.
    pub outer_tolerance: f64,
    /// Momentum relaxation of the outer iterations before the last.
    pub relax_u: f64,
    /// Turbulence relaxation of the outer iterations.
    pub relax_turbulence: f64,
    /// Two axial positions (m) whose face planes' static pressure difference each step records.
    pub probe_planes_m: Option<[f64; 2]>,
    /// The last this many cycles' energies (the first, the start-up from rest, never among them:
    /// [`settled_spread`]) must also lie within `energy_tolerance` of the last one's before a
    /// flow repeating every cycle ends the loop (0: the repeat test alone): the stop is the
    /// verdict, so a flow still settling runs on rather than ending as "not periodic".
    pub spread_cycles: usize,
}

impl PeriodicControls {
    /// Time step, s.
    pub fn dt_s(&self) -> f64 {
        self.period_s / self.steps_per_cycle as f64
    }

    fn time_controls(&self) -> TimeControls {
        TimeControls {
            dt_s: self.dt_s(),
            outer_correctors: self.outer_correctors,
            outer_tolerance: self.outer_tolerance,
            relax_u: self.relax_u,
            relax_turbulence: self.relax_turbulence,
            // Every outer iteration, as the oscillating-flow maps were validated with.
            turbulence_on_final_only: false,
        }
    }
}

/// What the drive sets at a time level.
pub struct DriveState {
    /// The drive's velocity (the bulk velocity through the end planes), m/s.
    pub velocity_m_s: f64,
    /// The patch conditions at that time, one per mesh patch.
    pub patches: Vec<Box<dyn PatchCondition>>,
}

/// The integrals of one time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepRecord {
    /// Time at the end of the step, s.
    pub time_s: f64,
    /// The drive's velocity at that time, m/s.
    pub velocity_m_s: f64,
    /// Area-averaged mean static pressure, inlet plane minus outlet plane, Pa.
    pub dp_static_pa: f64,
    /// Area-averaged total pressure `p + rho |u|^2 / 2`, inlet plane minus outlet plane, Pa (at
    /// end plugs, whose velocity is uniform, the flux-weighted value too; it stays defined when
    /// the flux passes through zero).
    pub dp_total_pa: f64,
    /// Axial force of the fluid on the port walls, full circle, N.
    pub force_z_n: f64,
    /// Area-averaged static pressure on the first probe plane minus that on the second, Pa.
    pub dp_probe_pa: Option<f64>,
    /// Outer iterations the step took.
    pub outer_iterations: usize,
    /// Largest residual of the step's last outer iteration.
    pub final_residual: f64,
}

/// The periodic loop's answer.
#[derive(Debug, Clone)]
pub struct PeriodicSolution {
    /// Every step's record, from the first step.
    pub records: Vec<StepRecord>,
    /// Energy `int F_z U dt` of each complete cycle, J.
    pub cycle_energy_j: Vec<f64>,
    /// Relative change of the energy over the last cycle (`None` after one cycle).
    pub cycle_energy_change: Option<f64>,
    /// True when the cycles repeat to the tolerance ([`repeat_period`]), every cycle or every
    /// second one.
    pub repeating: bool,
    /// Cycles after which the flow repeats: 1, or 2 for a flow that alternates between two
    /// cycles (the vortices shed at the lips meeting those of the cycle before); `None` when
    /// the cycles did not repeat.
    pub period_cycles: Option<usize>,
    /// The last cycle's flow at its phases: (phase in degrees of the drive, flow).
    pub phase_flows: Vec<(f64, Flow)>,
}

impl PeriodicSolution {
    /// The records of the last complete cycle.
    pub fn last_cycle(&self, steps_per_cycle: usize) -> &[StepRecord] {
        let n = self.records.len() / steps_per_cycle * steps_per_cycle;
        &self.records[n.saturating_sub(steps_per_cycle)..n]
    }
}

/// Energy `int F_z U dt` over whole-period records of uniform step `dt_s`, J: the rectangle rule
/// on evenly spaced samples of a periodic integrand, exact for its harmonics below the Nyquist
/// order.
pub fn cycle_energy_j(records: &[StepRecord], dt_s: f64) -> f64 {
    records
        .iter()
        .map(|r| r.force_z_n * r.velocity_m_s)
        .sum::<f64>()
        * dt_s
}

/// What a periodic solve reports while it runs.
#[derive(Debug, Clone, Copy)]
pub enum PeriodicEvent<'a> {
    /// An outer iteration of a time step.
    Iteration(&'a Residuals),
    /// A cycle completed.
    Cycle {
        /// Cycles done (1 for the first).
        cycle: usize,
        /// The most the solve runs.
        max_cycles: usize,
        /// Its energy `int F_z U dt`, J.
        energy_j: f64,
        /// Its energy's relative change from the cycle before (`None` for the first).
        change: Option<f64>,
    },
}

impl SimpleSolver {
    /// Marches `flow` under `drive` (its state at a time, s) from `controls.start_time_s` until
    /// the cycle energy repeats or `max_cycles` are spent; `observe` sees every outer iteration
    /// and every completed cycle.
    pub fn solve_periodic(
        &mut self,
        mut flow: Flow,
        controls: &PeriodicControls,
        mut drive: impl FnMut(f64) -> DriveState,
        mut observe: impl FnMut(PeriodicEvent),
    ) -> Result<PeriodicSolution, SolverError> {
        if controls.steps_per_cycle < 4 || controls.max_cycles == 0 {
            return Err(SolverError::Setup(format!(
                "a periodic solve needs at least 4 steps per cycle and 1 cycle (got {} and {})",
                controls.steps_per_cycle, controls.max_cycles
            )));
        }
        let time = controls.time_controls();
        let dt = time.dt_s;
        let n = controls.steps_per_cycle;
        let start = drive(controls.start_time_s);
        self.set_patches(&mut flow, start.patches)?;
        self.previous = None;
        self.grad_u = None;
        let mut levels = self.levels_of(&flow, None);
        let mut records = Vec::new();
        let mut signatures: Vec<CycleSignature> = Vec::new();
        let mut change = None;
        let mut period_cycles = None;
        let mut phase_flows = Vec::new();
        let mut last_phase_flows = Vec::new();
        // The steps (within a cycle) nearest evenly spaced phases.
        let phase_steps: Vec<usize> = (0..controls.phases)
            .map(|j| (j * n + controls.phases / 2) / controls.phases)
            .collect();
        let mut iteration = 1;
        for step in 1..=controls.max_cycles * n {
            let t = controls.start_time_s + step as f64 * dt;
            let state = drive(t);
            self.set_patches(&mut flow, state.patches)?;
            let scheme = if step == 1 {
                TimeScheme::Euler
            } else {
                TimeScheme::Backward
            };
            let rs = self.time_step(&mut flow, &levels, scheme, &time, iteration)?;
            iteration += rs.len();
            for r in &rs {
                observe(PeriodicEvent::Iteration(r));
            }
            let last = rs.last().map_or(0.0, |r| r.max());
            let mut record = self.step_record(&flow, t, state.velocity_m_s, rs.len(), last);
            record.dp_probe_pa = controls.probe_planes_m.and_then(|[a, b]| {
                let rho = self.fluid.density_kg_m3;
                let pa = report::plane_static_pressure(&self.mesh, &flow, rho, a)?.1;
                let pb = report::plane_static_pressure(&self.mesh, &flow, rho, b)?.1;
                Some(pa - pb)
            });
            records.push(record);
            levels = self.levels_of(&flow, Some(levels));
            let in_cycle = step % n;
            if phase_steps.contains(&in_cycle) {
                // The drive's phase in degrees, rounded to 1e-6 so that a whole period reads 0.
                let phase = ((360.0 * (t / controls.period_s).fract()) * 1e6).round() / 1e6 % 360.0;
                phase_flows.push((phase, flow.clone()));
            }
            if in_cycle == 0 {
                let cycle = &records[records.len() - n..];
                let e = cycle_energy_j(cycle, dt);
                if let Some(previous) = signatures.last() {
                    let c: f64 = (e - previous.energy_j) / f64::max(e.abs(), 1e-300);
                    change = Some(c.abs());
                }
                let times: Vec<f64> = cycle.iter().map(|r| r.time_s).collect();
                let force: Vec<f64> = cycle.iter().map(|r| r.force_z_n).collect();
                let h = harmonics(&times, &force, 2.0 * PI / controls.period_s);
                signatures.push(CycleSignature {
                    energy_j: e,
                    force_cos_n: h.cos,
                    force_sin_n: h.sin,
                });
                observe(PeriodicEvent::Cycle {
                    cycle: signatures.len(),
                    max_cycles: controls.max_cycles,
                    energy_j: e,
                    change,
                });
                last_phase_flows = std::mem::take(&mut phase_flows);
                period_cycles =
                    repeat_period(&signatures, controls.min_cycles, controls.energy_tolerance);
                let energies: Vec<f64> = signatures.iter().map(|c| c.energy_j).collect();
                // A period-2 flow's spread is its alternation: its repeat test compares like
                // with like already.
                let spread_ok = period_cycles == Some(2)
                    || settled_spread(&energies, controls.spread_cycles)
                        .is_none_or(|d| d <= controls.energy_tolerance);
                if period_cycles.is_some() && spread_ok {
                    break;
                }
            }
        }
        last_phase_flows.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(PeriodicSolution {
            records,
            cycle_energy_j: signatures.iter().map(|c| c.energy_j).collect(),
            cycle_energy_change: change,
            repeating: period_cycles.is_some(),
            period_cycles,
            phase_flows: last_phase_flows,
        })
    }

    /// The integrals of `flow` at the end of a step.
    fn step_record(
        &self,
        flow: &Flow,
        t: f64,
        velocity: f64,
        outer: usize,
        final_residual: f64,
    ) -> StepRecord {
        let mesh = &self.mesh;
        let rho = self.fluid.density_kg_m3;
        let plane = |kind| report::area_averaged_pressure(mesh, flow, rho, kind).unwrap_or(0.0);
        let total = |kind| area_averaged_total_pressure(mesh, flow, rho, kind).unwrap_or(0.0);
        let (fp, fv) = report::wall_force_z(mesh, flow, &self.mu_face, PatchKind::PortWall);
        StepRecord {
            time_s: t,
            velocity_m_s: velocity,
            dp_static_pa: plane(PatchKind::Inlet) - plane(PatchKind::Outlet),
            dp_total_pa: total(PatchKind::Inlet) - total(PatchKind::Outlet),
            force_z_n: fp + fv,
            dp_probe_pa: None,
            outer_iterations: outer,
            final_residual,
        }
    }
}

/// Area-averaged total pressure `p - 2/3 rho k + rho |u|^2 / 2` on the faces of `kind`, Pa.
fn area_averaged_total_pressure(
    mesh: &crate::fvmesh::FvMesh,
    flow: &Flow,
    rho: f64,
    kind: PatchKind,
) -> Option<f64> {
    let patch = mesh.mesh.patch(kind)?;
    let ni = mesh.n_internal();
    let (mut sum, mut area) = (0.0, 0.0);
    for f in patch.faces() {
        let b = f - ni;
        let (uz, ur) = (flow.u[Z].boundary[b], flow.u[R].boundary[b]);
        let p0 = flow.p.boundary[b] - flow.static_pressure_offset(rho, b)
            + 0.5 * rho * (uz * uz + ur * ur);
        sum += p0 * mesh.mesh.face_area[f];
        area += mesh.mesh.face_area[f];
    }
    (area > 0.0).then(|| sum / area)
}

/// First-harmonic and higher-harmonic content of one period of evenly spaced samples `x_j` at
/// times `t_j` of a drive of angular frequency `omega`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Harmonics {
    /// Mean over the period.
    pub mean: f64,
    /// `a_1` of `x = mean + a_1 cos(w t) + b_1 sin(w t) + ...`.
    pub cos: f64,
    /// `b_1`.
    pub sin: f64,
    /// RMS of everything but the mean and the first harmonic over the first harmonic's RMS.
    pub higher_share: f64,
}

/// The Fourier coefficients of one period: the rectangle rule on evenly spaced samples is exact
/// for every harmonic below half the sample count.
pub fn harmonics(t: &[f64], x: &[f64], omega_rad_s: f64) -> Harmonics {
    let n = x.len().max(1) as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut a, mut b) = (0.0, 0.0);
    for (&tj, &xj) in t.iter().zip(x) {
        a += xj * (omega_rad_s * tj).cos();
        b += xj * (omega_rad_s * tj).sin();
    }
    let (a, b) = (2.0 * a / n, 2.0 * b / n);
    let variance = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let first = 0.5 * (a * a + b * b);
    let higher = (variance - first).max(0.0);
    Harmonics {
        mean,
        cos: a,
        sin: b,
        higher_share: if first > 0.0 {
            (higher / first).sqrt()
        } else {
            0.0
        },
    }
}

/// What a cycle's figures are made of: the energy the port force takes out of the drive and the
/// force's first harmonic (`c_eq` comes from the one, `L_eq` from the other).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleSignature {
    /// `E = int F_z U dt` over the cycle, J.
    pub energy_j: f64,
    /// `a_1` of the port force, N.
    pub force_cos_n: f64,
    /// `b_1` of the port force, N.
    pub force_sin_n: f64,
}

impl CycleSignature {
    /// True when `self` and `other` agree to the relative tolerance `tol`: the energies, and the
    /// force's first harmonics as a phasor (its part in phase with acceleration can scatter from
    /// cycle to cycle while the energy happens to repeat).
    pub fn agrees_with(&self, other: &Self, tol: f64) -> bool {
        let within = |d: f64, of: f64| d < tol * f64::max(of, 1e-300);
        let harmonic = self.force_cos_n.hypot(self.force_sin_n);
        let off =
            (self.force_cos_n - other.force_cos_n).hypot(self.force_sin_n - other.force_sin_n);
        within((self.energy_j - other.energy_j).abs(), self.energy_j.abs()) && within(off, harmonic)
    }
}

/// The spread of the cycle `energies` of a flow started from rest: [`energy_spread`] over the
/// last `n` cycles, or as many as ran after the first (at least two), which is never among them:
/// the start-up from rest is no part of the periodic state whose scatter the spread measures.
pub fn settled_spread(energies: &[f64], n: usize) -> Option<f64> {
    let after_start = energies.get(1..)?;
    energy_spread(after_start, n.min(after_start.len())).filter(|_| after_start.len() >= 2)
}

/// The spread (largest less smallest) of the last `n` of `energies` relative to the last one;
/// `None` with fewer than `n` (or `n` = 0).
pub fn energy_spread(energies: &[f64], n: usize) -> Option<f64> {
    if n == 0 {
        return None;
    }
    let last = energies.get(energies.len().checked_sub(n)?..)?;
    let (lo, hi) = last
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &e| {
            (lo.min(e), hi.max(e))
        });
    Some((hi - lo) / last[n - 1].abs().max(1e-300))
}

/// The cycles after which `cycles` (one per cycle, the last the newest) repeat to the relative
/// tolerance `tol`, after at least `min_cycles` of them: 1 when each of the last two agrees with
/// the one before it, 2 when each of the last two agrees with the one two cycles before it (a
/// period-2 flow, whose consecutive cycles never agree); `None` otherwise. Two agreements, not
/// one, because cycles that scatter by several percent can match one neighbour by chance.
pub fn repeat_period(cycles: &[CycleSignature], min_cycles: usize, tol: f64) -> Option<usize> {
    let k = cycles.len();
    let agree = |a: usize, b: usize| cycles[a].agrees_with(&cycles[b], tol);
    if k >= min_cycles.max(3) && agree(k - 1, k - 2) && agree(k - 2, k - 3) {
        return Some(1);
    }
    if k >= min_cycles.max(4) && agree(k - 1, k - 3) && agree(k - 2, k - 4) {
        return Some(2);
    }
    None
}

/// `2 pi f`, rad/s.
pub fn angular_frequency(frequency_hz: f64) -> f64 {
    2.0 * PI * frequency_hz
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cycles of energy `e` whose port force is `a` in phase with acceleration (`b_1 = -a`) and
    /// 10 N in phase with velocity.
    fn cycles(e: &[f64], a: &[f64]) -> Vec<CycleSignature> {
        e.iter()
            .zip(a)
            .map(|(&energy_j, &a)| CycleSignature {
                energy_j,
                force_cos_n: 10.0,
                force_sin_n: -a,
            })
            .collect()
    }

    #[test]
    fn the_energy_spread_is_over_the_last_cycles_only() {
        // A start-up cycle 10 % off, then settled: spread over the last four holds the start-up,
        // over the last two not; too few cycles give none.
        let e = [1.1, 1.001, 1.0, 1.0];
        assert!((energy_spread(&e, 4).unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(energy_spread(&e, 2), Some(0.0));
        assert_eq!(energy_spread(&e, 5), None);
        assert_eq!(energy_spread(&e, 0), None);
        // The settled spread leaves the start-up out: the last three after it, 0.1 %.
        assert!((settled_spread(&e, 4).unwrap() - 0.001).abs() < 1e-12);
        // Scatter after the start-up stays in it.
        let scatter = [2.0, 1.0, 1.03, 1.0, 1.0];
        assert!((settled_spread(&scatter, 4).unwrap() - 0.03).abs() < 1e-12);
        assert_eq!(settled_spread(&[1.0, 1.0], 4), None);
    }

    #[test]
    fn a_flow_repeats_every_cycle_every_second_cycle_or_not_at_all() {
        let tol = 5e-3;
        let steady = [100.0; 12];
        // Converging geometrically to 100 with ratio 0.3: repeats once two changes in a row are
        // below 0.5 %, and not a cycle before.
        let converging: Vec<f64> = (0..8).map(|k| 100.0 + 50.0 * 0.3f64.powi(k)).collect();
        let at = (1..=8)
            .find(|&k| repeat_period(&cycles(&converging[..k], &steady), 3, tol).is_some())
            .unwrap();
        let change = |k: usize| (converging[k - 1] - converging[k]) / converging[k];
        assert!(change(at - 1) < tol && change(at - 2) < tol && change(at - 3) >= tol);
        assert_eq!(
            repeat_period(&cycles(&converging[..at], &steady), 3, tol),
            Some(1)
        );
        // Never before the minimum, however close.
        assert_eq!(repeat_period(&cycles(&steady[..3], &steady), 4, tol), None);
        assert_eq!(
            repeat_period(&cycles(&steady[..3], &steady), 3, tol),
            Some(1)
        );
        // Alternating between 275 and 458 (a period-2 laminar orifice flow): every second cycle.
        let alternating = [300.0, 470.0, 275.5, 458.2, 275.1, 458.0];
        assert_eq!(
            repeat_period(&cycles(&alternating[..5], &steady), 3, tol),
            None
        );
        assert_eq!(
            repeat_period(&cycles(&alternating, &steady), 3, tol),
            Some(2)
        );
        // Drifting by 1 % a cycle: neither.
        let drifting: Vec<f64> = (0..10).map(|k| 100.0 * 1.01f64.powi(k)).collect();
        assert_eq!(repeat_period(&cycles(&drifting, &steady), 3, tol), None);
    }

    #[test]
    fn cycles_that_scatter_do_not_repeat_by_one_chance_match() {
        let tol = 5e-3;
        let steady = [100.0; 6];
        // Energies scattering by 5-10 % whose last two happen to meet within 0.2 %.
        let scatter = [100.0, 95.0, 108.0, 97.0, 108.2];
        assert_eq!(repeat_period(&cycles(&scatter[..4], &steady), 3, tol), None);
        assert_eq!(repeat_period(&cycles(&scatter, &steady), 3, tol), None);
        // Equal energies while the part in phase with acceleration (L_eq) moves by 3 %.
        let inertia = [100.0, 103.0, 99.0, 102.0, 100.0];
        assert_eq!(repeat_period(&cycles(&steady[..5], &inertia), 3, tol), None);
        // A 0.1 % change of either is the same cycle.
        let a = cycles(&[100.0, 100.1], &[100.0, 99.9]);
        assert!(a[1].agrees_with(&a[0], tol));
    }

    #[test]
    fn harmonics_recover_a_trigonometric_polynomial() {
        // x = 1 + 2 cos + 3 sin + 0.5 cos(3 w t): exact to rounding on 32 samples.
        let w = 2.0 * PI * 7.0;
        let n = 32;
        let t: Vec<f64> = (1..=n).map(|j| j as f64 / (7.0 * n as f64)).collect();
        let x: Vec<f64> = t
            .iter()
            .map(|&t| 1.0 + 2.0 * (w * t).cos() + 3.0 * (w * t).sin() + 0.5 * (3.0 * w * t).cos())
            .collect();
        let h = harmonics(&t, &x, w);
        assert!((h.mean - 1.0).abs() < 1e-12);
        assert!((h.cos - 2.0).abs() < 1e-12);
        assert!((h.sin - 3.0).abs() < 1e-12);
        // RMS of 0.5 cos(3wt) over that of the first harmonic, sqrt(13)/sqrt(2) ... exactly.
        let expect = (0.125f64 / 6.5).sqrt();
        assert!((h.higher_share - expect).abs() < 1e-12);
    }

    #[test]
    fn cycle_energy_of_a_linear_damper_is_pi_c_omega_x_squared() {
        // F = c U with U = X w cos(w t): E = pi c w X^2 (the definition of c_eq inverted).
        let (c, x, f) = (3.5, 2e-3, 11.0);
        let w = 2.0 * PI * f;
        let n = 50;
        let dt = 1.0 / (f * n as f64);
        let records: Vec<StepRecord> = (1..=n)
            .map(|j| {
                let u = x * w * (w * j as f64 * dt).cos();
                StepRecord {
                    time_s: j as f64 * dt,
                    velocity_m_s: u,
                    dp_static_pa: 0.0,
                    dp_total_pa: 0.0,
                    force_z_n: c * u,
                    dp_probe_pa: None,
                    outer_iterations: 1,
                    final_residual: 0.0,
                }
            })
            .collect();
        let e = cycle_energy_j(&records, dt);
        assert!((e / (PI * c * w * x * x) - 1.0).abs() < 1e-12);
    }
}
