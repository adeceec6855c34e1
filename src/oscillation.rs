//! Oscillating flow through the port: the periodic solve of a case under the relative motion
//! `x(t) = X sin(2 pi F t)` and what the absorber reads off it.
//!
//! **Frame.** The solve runs in the port's frame, as every steady solve does: the port walls are
//! at rest, the sleeve and the end plugs move at `U(t) = x'(t) = X w cos(w t)` (`kind = "pipe"`:
//! the pipe is at rest and the inlet's bulk velocity is `U(t)`). The port frame accelerates with
//! the port body; in it every fluid particle feels the uniform body force `-rho a_p`, which an
//! incompressible flow with rigid walls balances by the pressure field `-rho a_p z` alone: the
//! velocity is that of an inertial frame, and the extra force on the port, `rho V a_p` with `V` the
//! fluid volume the port body displaces, is buoyancy that the absorber model carries in the masses
//! of the bodies. It is left out of the solve and of every figure here.
//!
//! **What the port force holds.** The force of the fluid on the port walls is
//! `F_z(t) = m_p U'(t) + (dissipative part) + (higher harmonics)`. Its part in phase with `U'` is
//! the reaction to accelerating the port fluid relative to the port: for a bore of area `A_d` and
//! length `L` between reservoirs of area `A_D` (`q = A_D / A_d`) it is `rho A_d L q (q - 1) U'`,
//! exactly the coupling the absorber's lever already carries as the port fluid's mass
//! (`m_eff = m_B q (q - 1)`, `m_B = rho A_d L`; see [`dynamics::hydraulic`]). So the absorber takes
//! that part as an equivalent length `L_eq = m_p / (rho A_d q (q - 1))` in place of `L`, never as
//! a force, and only the part in phase with `U` as damping: nothing is counted twice. In a pipe
//! the wall force holds no inertia; there `L_eq` comes from the static pressure drop's part in
//! phase with `U'`, `dp = rho L_eq U' + ...`.
//!
//! **Per cycle.** The energy the port takes out of the relative motion, `E = int F_z U dt` over
//! the last cycle, gives `c_eq = E / (pi w X^2)` (for `F = c x'` this is `c`); with the rectangle
//! rule on the cycle's evenly spaced steps it equals the first harmonic's in-phase coefficient
//! over `X w`, the higher harmonics doing no work against a sinusoidal velocity. The quasi-steady
//! prediction is the steady table's energy-equivalent damping at the same velocity amplitude
//! ([`dynamics::DampingMethod::EnergyIntegral`]).

use crate::case::{Case, GeometryKind};
use crate::pipeline::{self, Summary};
use anyhow::Context;
use dynamics::{DampingMethod, DampingTable, PortDamper};
use geometry::{Mesh, PatchKind};
use serde::Serialize;
use solver::fvmesh::FvMesh;
use solver::periodic::{harmonics, DriveState, Harmonics, PeriodicControls, StepRecord};
use solver::{Flow, SimpleSolver};
use std::f64::consts::PI;
use std::time::Instant;

/// What to run: the relative motion and the loop's resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillation {
    /// Frequency `F`, Hz.
    pub frequency_hz: f64,
    /// Relative displacement amplitude `X`, m (the reservoir fluid's stroke).
    pub amplitude_m: f64,
    /// Time steps per cycle.
    pub steps_per_cycle: usize,
    /// Cycles at most.
    pub max_cycles: usize,
    /// Flow states written per cycle (the phase-resolved fields).
    pub phases: usize,
    /// Two axial positions (m) whose static pressure difference each step records.
    pub probe_planes_m: Option<[f64; 2]>,
    /// A step's outer iterations end below this residual ([`OUTER_TOLERANCE`]).
    pub outer_tolerance: f64,
    /// Outer iterations a step may take at most ([`OUTER_CORRECTORS`]).
    pub outer_correctors: usize,
}

/// Relative change of the cycle energy from one cycle to the next below which the cycles
/// repeat (the 0.5 %).
pub const ENERGY_TOLERANCE: f64 = 5e-3;

/// Steps per cycle unless asked otherwise: 128 keeps the second-order time error of the first
/// harmonic near 1e-4 (BDF2's `(w dt)^2 / 3` amplitude error at `w dt = 2 pi / 128`).
pub const STEPS_PER_CYCLE: usize = 128;

/// A step's outer iterations end when every residual is below this, the time loop's tolerance:
/// on the seed port, laminar at 20 Hz, 1e-3 and 1e-5 give c_eq within 0.01 % and L_eq within
/// 1e-5 (the iteration error stays below the time error of [`STEPS_PER_CYCLE`]).
pub const OUTER_TOLERANCE: f64 = 1e-3;

/// Outer iterations a laminar step may take at most. On the seed port at 20 Hz and KC 1 the
/// steps take 15.7 on average; capped at 5, c_eq moves by -1.2 % (docs/oscillation.md).
pub const OUTER_CORRECTORS: usize = 20;

/// Outer iterations a RANS step takes at most. RANS steps never reach [`OUTER_TOLERANCE`] (the
/// seed sudden port with SST: residuals up to 0.08 after 20), so the cap is what every step
/// costs. Against 20, c_eq moves at 40 Hz, KC 5 by +1.38 % with 6, +0.70 % with 8 and +0.39 %
/// with 10, and at 10 Hz, KC 20 by +0.24 % (6) and +0.08 % (10); L_eq by at most 0.1 %
/// (`CORRECTORS=N examples/oscillate_study.rs`, docs/oscillation.md).
pub const RANS_OUTER_CORRECTORS: usize = 10;

/// The corrector cap of `case`'s flow model.
pub fn outer_correctors(case: &Case) -> usize {
    if case.flow.model.turbulence().is_some() {
        RANS_OUTER_CORRECTORS
    } else {
        OUTER_CORRECTORS
    }
}

/// Cycles over which `cycle_energy_spread` is taken: two pairs of an alternating sequence.
pub const SPREAD_CYCLES: usize = 4;

/// The spread of the last [`SPREAD_CYCLES`] cycle energies after the start-up cycle, relative to
/// the last one ([`solver::periodic::settled_spread`]).
fn energy_spread(energies: &[f64]) -> Option<f64> {
    solver::periodic::settled_spread(energies, SPREAD_CYCLES)
}

/// Relaxation of a step's outer iterations before the last, momentum and turbulence alike (the
/// last is unrelaxed, so the converged step is the time scheme's).
pub const OUTER_RELAXATION: f64 = 0.9;

/// Cycles at most unless asked otherwise.
pub const MAX_CYCLES: usize = 40;

/// Phase-resolved fields written per cycle unless asked otherwise (every 30 degrees).
pub const PHASES: usize = 12;

/// Fractions of the velocity amplitude the quasi-steady table is solved at, in each direction.
pub const QUASI_STEADY_FRACTIONS: [f64; 5] = [0.2, 0.4, 0.6, 0.8, 1.0];

/// The figures of one periodic solve, as written to `oscillate.json`.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct OscillationSummary {
    /// Case name.
    pub name: String,
    /// Turbulence model.
    pub model: String,
    /// Drive frequency, Hz.
    pub frequency_hz: f64,
    /// Relative displacement amplitude `X`, m.
    pub amplitude_m: f64,
    /// Velocity amplitude of the relative motion `X w`, m/s.
    pub velocity_amplitude_m_s: f64,
    /// Bulk velocity amplitude in the narrowest bore, `q X w`, m/s.
    pub port_velocity_amplitude_m_s: f64,
    /// Reynolds number of that amplitude on the narrowest bore.
    pub port_reynolds_amplitude: f64,
    /// Womersley number `(d/2) sqrt(w / nu)` on the narrowest bore.
    pub womersley_number: f64,
    /// Keulegan-Carpenter number `2 pi q X / d` on the narrowest bore.
    pub keulegan_carpenter_number: f64,
    /// Stokes-layer thickness `sqrt(2 nu / w)`, m.
    pub stokes_layer_m: f64,
    /// Height of the thinnest wall cell on the port walls (twice its centre's wall distance), m.
    pub wall_cell_m: f64,
    /// Cells.
    pub cells: usize,
    /// Time steps per cycle.
    pub steps_per_cycle: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// Cycles run.
    pub cycles: usize,
    /// True when the cycles repeated to [`ENERGY_TOLERANCE`] (energy and the port force's first
    /// harmonic, twice in a row), every cycle or every second one (`repeat_period_cycles`).
    pub cycles_repeat: bool,
    /// Cycles after which the flow repeats: 1, or 2 for a flow that alternates between two
    /// cycles (each of the last two cycles the same as the one two cycles before, as
    /// `solver::periodic::repeat_period` tests); `None` when the cycles did not repeat.
    pub repeat_period_cycles: Option<usize>,
    /// Whole cycles the figures below are taken over (their mean): the repeat period, or the last
    /// [`SPREAD_CYCLES`] when the cycles did not repeat.
    pub figure_cycles: usize,
    /// Relative change of the dissipated energy over the last cycle.
    pub cycle_energy_change: Option<f64>,
    /// Spread (largest less smallest, over the last cycle's) of the dissipated energy over the
    /// last [`SPREAD_CYCLES`] cycles after the first (the start-up from rest), or as many as ran
    /// after it: how far cycles that do not repeat (the vortices shed at the lips meeting those of
    /// the cycle before) scatter, and so by how much their c_eq is uncertain.
    pub cycle_energy_spread: Option<f64>,
    /// The one verdict: the cycles repeated (`cycles_repeat`) and, for a flow repeating every
    /// cycle, their `cycle_energy_spread` is no more than [`ENERGY_TOLERANCE`] (a period-2 flow's
    /// spread is its alternation); the loop runs until it holds or the cycles run out.
    pub periodic: bool,
    /// Energy the port force takes out of the relative motion per cycle (over `figure_cycles`), J.
    pub dissipated_energy_j: f64,
    /// Equivalent damping `E / (pi w X^2)`, N s/m.
    pub c_eq_n_s_m: f64,
    /// Mean port force (over `figure_cycles`), N.
    pub force_mean_n: f64,
    /// First-harmonic port force in phase with the velocity, over the velocity amplitude, N s/m.
    pub force_velocity_coefficient_n_s_m: f64,
    /// First-harmonic port force in phase with the acceleration, over the acceleration amplitude
    /// (the port's effective mass `m_p`), kg.
    pub force_acceleration_coefficient_kg: f64,
    /// RMS of the port force's higher harmonics over its first harmonic's.
    pub force_higher_harmonics_share: f64,
    /// Equivalent length `L_eq` of the port fluid, m (see `equivalent_length_basis`).
    pub equivalent_length_m: f64,
    /// What `L_eq` is read from: "port force" (`m_p / (rho A_d q (q - 1))`) or "pressure drop"
    /// (pipes: `dp = rho L_eq U'`).
    pub equivalent_length_basis: String,
    /// One-dimensional equivalent length of the port body, `int A_d / A(z) dz` (a pipe: its
    /// length), m: the inertance length without end corrections.
    pub bore_equivalent_length_m: f64,
    /// `L_eq` of inviscid, irrotational flow on the same mesh (the high-frequency, small-stroke
    /// limit, end effects included), m.
    pub potential_flow_equivalent_length_m: f64,
    /// The high-frequency, small-stroke limit from Stokes layers on the potential flow
    /// ([`stokes_layer_limit`]): approached by L_eq; c_eq stays above it where jets form at
    /// sharp lips.
    pub stokes_layer_limit: StokesLayerLimit,
    /// Static pressure drop's first harmonic: in phase with the velocity, Pa s/m.
    pub dp_static_velocity_coefficient_pa_s_m: f64,
    /// Static pressure drop's first harmonic in phase with the acceleration, Pa s^2/m.
    pub dp_static_acceleration_coefficient_pa_s2_m: f64,
    /// The steady table's energy-equivalent damping at the same velocity amplitude, N s/m
    /// (`None` when it was not asked for).
    pub quasi_steady_c_eq_n_s_m: Option<f64>,
    /// `c_eq / quasi_steady_c_eq`.
    pub c_eq_ratio_to_quasi_steady: Option<f64>,
    /// Largest outer-iteration count of a step in the last `figure_cycles`.
    pub max_outer_iterations: usize,
    /// Largest residual a step of the last `figure_cycles` ended with (the outer tolerance is
    /// [`OUTER_TOLERANCE`]; a step that reached the corrector limit ends above it).
    pub max_step_residual: f64,
    /// Wall-clock time of the periodic solve, s.
    pub wall_seconds: f64,
}

/// A periodic solve's figures, its records and the last cycle's phase-resolved flow.
pub struct Oscillated {
    /// The figures.
    pub summary: OscillationSummary,
    /// Every step's record.
    pub records: Vec<StepRecord>,
    /// Energy of each cycle, J.
    pub cycle_energy_j: Vec<f64>,
    /// The last cycle's flow at its phases (degrees).
    pub phase_flows: Vec<(f64, Flow)>,
    /// The solver (mesh and turbulence state) used.
    pub solver: SimpleSolver,
}

/// Area ratio `q = (D / d)^2` of reservoir to narrowest bore.
pub fn area_ratio(case: &Case) -> f64 {
    (case.inlet_diameter_m / case.port_diameter_m).powi(2)
}

/// Womersley number `(d/2) sqrt(w / nu)` on the narrowest bore.
pub fn womersley_number(case: &Case, frequency_hz: f64) -> f64 {
    0.5 * case.port_diameter_m * (2.0 * PI * frequency_hz / case.fluid.nu()).sqrt()
}

/// Keulegan-Carpenter number `2 pi q X / d` on the narrowest bore.
pub fn keulegan_carpenter_number(case: &Case, amplitude_m: f64) -> f64 {
    2.0 * PI * area_ratio(case) * amplitude_m / case.port_diameter_m
}

/// Checks the drive and the case: a positive frequency and amplitude, and a wall treatment that
/// holds in a Stokes layer (laminar, or a RANS model valid down to the viscous sublayer).
pub fn check(case: &Case, o: &Oscillation) -> Result<(), crate::case::CaseError> {
    let bad = |key: &str, value: String, allowed: &str| crate::case::CaseError {
        key: key.to_string(),
        value,
        allowed: allowed.to_string(),
    };
    if !(o.frequency_hz.is_finite() && o.frequency_hz > 0.0 && o.frequency_hz <= 1e4) {
        return Err(bad(
            "--frequency",
            o.frequency_hz.to_string(),
            "must be a frequency in Hz in (0, 10000]",
        ));
    }
    if !(o.amplitude_m.is_finite() && o.amplitude_m > 0.0 && o.amplitude_m <= 1.0) {
        return Err(bad(
            "--amplitude",
            o.amplitude_m.to_string(),
            "must be a relative displacement amplitude in m in (0, 1]",
        ));
    }
    let u = o.amplitude_m * 2.0 * PI * o.frequency_hz;
    crate::case::check_velocity("--amplitude x 2 pi --frequency (velocity amplitude)", u)?;
    if o.steps_per_cycle < 16 {
        return Err(bad(
            "--steps-per-cycle",
            o.steps_per_cycle.to_string(),
            "must be at least 16 (the first harmonic needs them; 128 is the default)",
        ));
    }
    if o.max_cycles < 2 {
        return Err(bad(
            "--cycles",
            o.max_cycles.to_string(),
            "must be at least 2 (two cycles are compared)",
        ));
    }
    if let Some(model) = case.flow.model.turbulence() {
        if !model.wall_yplus.contains(1.0) {
            return Err(bad(
                "flow.model",
                format!("{:?}", model.name),
                "must hold in the Stokes layer of oscillating flow: \"laminar\", \"k-omega-sst\" or \
                 \"k-epsilon-two-layer\" (log-law wall functions assume a steady log layer; \
                 pass --model k-omega-sst to run this case with SST)",
            ));
        }
    }
    Ok(())
}

/// The drive of `case` at time `t` (s): the patches with every moving boundary at
/// `U(t) = X w cos(w t)`.
fn drive(case: &Case, mesh: &Mesh, o: &Oscillation, t: f64) -> DriveState {
    let w = 2.0 * PI * o.frequency_hz;
    let u = o.amplitude_m * w * (w * t).cos();
    DriveState {
        velocity_m_s: u,
        patches: pipeline::patch_conditions(case, mesh, u),
    }
}

/// The periodic solve of `case` under `o`, starting from rest at the phase where `U = 0`;
/// `table` is the steady damping table for the quasi-steady comparison, if any.
pub fn oscillate(
    case: &Case,
    o: &Oscillation,
    table: Option<&DampingTable>,
    observe: impl FnMut(solver::periodic::PeriodicEvent),
) -> anyhow::Result<Oscillated> {
    check(case, o)?;
    let start = Instant::now();
    let w = 2.0 * PI * o.frequency_hz;
    let u_amp = o.amplitude_m * w;
    let mesh = oscillation_mesh(case, u_amp, w)?;
    let mut solver = pipeline::solver_on_mesh(case, mesh.clone(), u_amp)?;
    // While the patches are at the amplitude: the inviscid limit on the same mesh, and the
    // Stokes layers' on it.
    let stokes = stokes_layer_limit(case, &mut solver, u_amp, w, NON_ORTHOGONAL_CORRECTORS)?;
    let l_pot = stokes.potential_flow_equivalent_length_m;
    // Turbulent: start from the potential flow's turbulence at the amplitude, then from rest.
    let mut flow = pipeline::starting_flow(case, &mut solver, u_amp)?;
    let rest = solver.initial_flow(0.0);
    flow.u = rest.u;
    flow.p = rest.p;
    flow.phi = rest.phi;
    let inlet_area = 0.25 * PI * case.inlet_diameter_m.powi(2) / (2.0 * PI);
    solver.set_continuity_scale(case.fluid.density_kg_m3 * u_amp * inlet_area);
    let period = 1.0 / o.frequency_hz;
    let controls = PeriodicControls {
        period_s: period,
        steps_per_cycle: o.steps_per_cycle,
        min_cycles: 3,
        max_cycles: o.max_cycles,
        energy_tolerance: ENERGY_TOLERANCE,
        phases: o.phases,
        start_time_s: 0.25 * period,
        outer_correctors: o.outer_correctors,
        outer_tolerance: o.outer_tolerance,
        relax_u: OUTER_RELAXATION,
        relax_turbulence: OUTER_RELAXATION,
        probe_planes_m: o.probe_planes_m,
        spread_cycles: SPREAD_CYCLES,
    };
    let solution = solver
        .solve_periodic(flow, &controls, |t| drive(case, &mesh, o, t), observe)
        .with_context(|| {
            format!(
                "case {:?} oscillating at {} Hz, amplitude {} m",
                case.name, o.frequency_hz, o.amplitude_m
            )
        })?;
    let n = o.steps_per_cycle;
    // The figures come from the last period of the flow: one cycle, two for a flow that repeats
    // every second one, and the last SPREAD_CYCLES (their mean) when the cycles did not repeat.
    let whole = solution.records.len() / n;
    let window = solution
        .period_cycles
        .unwrap_or(SPREAD_CYCLES)
        .clamp(1, whole.max(1));
    let last = &solution.records[(whole - window) * n..whole * n];
    let dt = controls.dt_s();
    let (hf, hp, energy) = window_figures(last, w, dt, window);
    // U = X w cos(w t), U' = -X w^2 sin(w t): coefficients per unit velocity and acceleration.
    let accel = o.amplitude_m * w * w;
    let (force_c, force_m) = (hf.cos / u_amp, -hf.sin / accel);
    let (dp_c, dp_m) = (hp.cos / u_amp, -hp.sin / accel);
    let (l_eq, basis) = equivalent_length(case, force_m, dp_m);
    let q = area_ratio(case);
    let c_eq = energy / (PI * w * o.amplitude_m.powi(2));
    let quasi = match table {
        Some(t) => Some(quasi_steady_c_eq(t, u_amp)?),
        None => None,
    };
    let nu = case.fluid.nu();
    let wall_cell = thinnest_wall_cell_m(&solver.mesh);
    let summary = OscillationSummary {
        name: case.name.clone(),
        model: case.flow.model.name().to_string(),
        frequency_hz: o.frequency_hz,
        amplitude_m: o.amplitude_m,
        velocity_amplitude_m_s: u_amp,
        port_velocity_amplitude_m_s: q * u_amp,
        port_reynolds_amplitude: q * u_amp * case.port_diameter_m / nu,
        womersley_number: womersley_number(case, o.frequency_hz),
        keulegan_carpenter_number: keulegan_carpenter_number(case, o.amplitude_m),
        stokes_layer_m: (2.0 * nu / w).sqrt(),
        wall_cell_m: wall_cell,
        cells: solver.mesh.n_cells(),
        steps_per_cycle: n,
        dt_s: dt,
        cycles: solution.cycle_energy_j.len(),
        cycles_repeat: solution.repeating,
        repeat_period_cycles: solution.period_cycles,
        figure_cycles: window,
        cycle_energy_change: solution.cycle_energy_change,
        cycle_energy_spread: energy_spread(&solution.cycle_energy_j),
        periodic: solution.repeating
            && (solution.period_cycles == Some(2)
                || energy_spread(&solution.cycle_energy_j).is_none_or(|d| d <= ENERGY_TOLERANCE)),
        dissipated_energy_j: energy,
        c_eq_n_s_m: c_eq,
        force_mean_n: hf.mean,
        force_velocity_coefficient_n_s_m: force_c,
        force_acceleration_coefficient_kg: force_m,
        force_higher_harmonics_share: hf.higher_share,
        equivalent_length_m: l_eq,
        equivalent_length_basis: basis.to_string(),
        bore_equivalent_length_m: case
            .outline
            .bore_equivalent_length()
            .unwrap_or(case.outline.z_max()),
        potential_flow_equivalent_length_m: l_pot,
        stokes_layer_limit: stokes,
        dp_static_velocity_coefficient_pa_s_m: dp_c,
        dp_static_acceleration_coefficient_pa_s2_m: dp_m,
        quasi_steady_c_eq_n_s_m: quasi,
        c_eq_ratio_to_quasi_steady: quasi.map(|qs| c_eq / qs),
        max_outer_iterations: last.iter().map(|r| r.outer_iterations).max().unwrap_or(0),
        max_step_residual: last.iter().map(|r| r.final_residual).fold(0.0, f64::max),
        wall_seconds: start.elapsed().as_secs_f64(),
    };
    let numbers = [c_eq, energy, l_eq, force_c, force_m, hf.higher_share];
    if numbers.iter().any(|x| !x.is_finite()) {
        anyhow::bail!(
            "case {:?} oscillating at {} Hz produced a non-finite figure: {summary:?}",
            case.name,
            o.frequency_hz
        );
    }
    Ok(Oscillated {
        summary,
        records: solution.records,
        cycle_energy_j: solution.cycle_energy_j,
        phase_flows: solution.phase_flows,
        solver,
    })
}

/// `L_eq` (m) and its basis from the first harmonics in phase with the acceleration: the port
/// force's `m_p` (kg) on a port, the static pressure drop's (Pa s^2/m) in a pipe, whose wall force
/// holds no inertia.
fn equivalent_length(case: &Case, force_m_kg: f64, dp_m: f64) -> (f64, &'static str) {
    let rho = case.fluid.density_kg_m3;
    let q = area_ratio(case);
    let a_d = 0.25 * PI * case.port_diameter_m.powi(2);
    match case.kind {
        GeometryKind::Pipe => (dp_m / rho, "pressure drop"),
        GeometryKind::Port | GeometryKind::Profile => {
            (force_m_kg / (rho * a_d * q * (q - 1.0)), "port force")
        }
    }
}

/// The first harmonics of the port force and of the static pressure drop, and the energy per
/// cycle (J), over `records` (whole cycles at angular frequency `w`, step `dt_s`): over several
/// cycles each is the mean of the cycles' own.
fn window_figures(
    records: &[StepRecord],
    w: f64,
    dt_s: f64,
    cycles: usize,
) -> (Harmonics, Harmonics, f64) {
    let t: Vec<f64> = records.iter().map(|r| r.time_s).collect();
    let force: Vec<f64> = records.iter().map(|r| r.force_z_n).collect();
    let dp: Vec<f64> = records.iter().map(|r| r.dp_static_pa).collect();
    let energy = solver::periodic::cycle_energy_j(records, dt_s) / cycles.max(1) as f64;
    (harmonics(&t, &force, w), harmonics(&t, &dp, w), energy)
}

/// Mean `c_eq` (N s/m) and `L_eq` (m) over the last `cycles` whole cycles of `out`, never the
/// first (it starts from rest) unless only one ran: the figures of a flow whose cycles do not
/// repeat, where the last cycle's alone scatter by `cycle_energy_spread`.
pub fn mean_of_last_cycles(
    case: &Case,
    o: &Oscillation,
    out: &Oscillated,
    cycles: usize,
) -> (f64, f64) {
    let n = o.steps_per_cycle;
    let w = 2.0 * PI * o.frequency_hz;
    let whole = out.records.len() / n;
    let first = whole
        .saturating_sub(cycles.max(1))
        .max(usize::from(whole > 1));
    let dt = 1.0 / (o.frequency_hz * n as f64);
    let (hf, hp, energy) = window_figures(&out.records[first * n..whole * n], w, dt, whole - first);
    let accel = o.amplitude_m * w * w;
    let l_eq = equivalent_length(case, -hf.sin / accel, -hp.sin / accel).0;
    (energy / (PI * w * o.amplitude_m.powi(2)), l_eq)
}

/// Largest wall cell per Stokes-layer thickness `sqrt(2 nu / w)`: the first cell centre at a
/// sixth of the layer puts about six cells across it with the mesh's growth of 1.25.
pub const WALL_CELL_PER_STOKES_LAYER: f64 = 1.0 / 3.0;

/// The case's mesh at velocity amplitude `u_amp` (m/s), with its wall cells graded down to
/// [`WALL_CELL_PER_STOKES_LAYER`] of the Stokes layer at `w` (rad/s) where they are thicker: the
/// mesh a periodic solve runs on.
pub fn oscillation_mesh(case: &Case, u_amp: f64, w: f64) -> anyhow::Result<Mesh> {
    let mut controls = case.mesh_controls(u_amp);
    let mesh = Mesh::build(&case.outline, &controls)?;
    let stokes = (2.0 * case.fluid.nu() / w).sqrt();
    let limit = WALL_CELL_PER_STOKES_LAYER * stokes;
    let thinnest = thinnest_wall_cell_m(&FvMesh::new(mesh.clone()));
    let mesh = if thinnest > limit * 1.0001 {
        controls.wall_cell_m = Some(controls.wall_cell_m.map_or(limit, |h| h.min(limit)));
        Mesh::build(&case.outline, &controls)?
    } else {
        mesh
    };
    geometry::quality::check(&mesh, &case.outline)
        .map_err(|e| anyhow::anyhow!("mesh check failed: {e}"))?;
    Ok(mesh)
}

/// Non-orthogonal correctors of the potential-flow reference: on the coned designer ports b16-00
/// (52-59 degree cones) and b16-03 (11-32 degrees) going from 16 to 32 correctors changes the
/// equivalent length by 1e-4 and 1e-5 (`examples/potential_inertance.rs`).
pub const NON_ORTHOGONAL_CORRECTORS: usize = 32;

/// The port fluid's equivalent length in inviscid, irrotational flow on `solver`'s mesh with its
/// patches at the velocity `u_ref` (m/s): the limit of `L_eq` at high frequency and small stroke,
/// end effects (the flow converging into and spreading out of the bore) included.
///
/// With the plugs at `U`, the fluid's kinetic energy is `T = M_tot U^2 / 2` and its axial
/// momentum `P = rho A_D z_max U` (every section carries the same flux). The plugs do work
/// `M_tot U U'` and exert `M_tot U'`; the momentum balance leaves `F_z = (M_tot - P / U) U'` on
/// the port, so `m_p = (2 T - P U) / U^2` and `L_eq = m_p / (rho A_d q (q - 1))`. A pipe has no
/// port walls that carry the inertia; its limit is its own length, returned as such.
pub fn potential_flow_equivalent_length(
    case: &Case,
    solver: &mut SimpleSolver,
    u_ref: f64,
    correctors: usize,
) -> anyhow::Result<f64> {
    if case.kind == GeometryKind::Pipe {
        return Ok(case.outline.z_max());
    }
    let mut flow = solver.initial_flow(u_ref);
    solver.potential_flow_corrected(&mut flow, correctors)?;
    Ok(equivalent_length_of(case, solver, &flow, u_ref))
}

/// The equivalent length of the potential flow `flow` with the patches at `u_ref`.
fn equivalent_length_of(case: &Case, solver: &SimpleSolver, flow: &Flow, u_ref: f64) -> f64 {
    let rho = case.fluid.density_kg_m3;
    let g = &solver.mesh.mesh;
    let (mut two_t, mut p) = (0.0, 0.0);
    for i in 0..g.n_cells() {
        let (uz, ur) = (
            flow.u[geometry::Z].internal[i],
            flow.u[geometry::R].internal[i],
        );
        let v = 2.0 * PI * g.cell_volume[i];
        two_t += rho * (uz * uz + ur * ur) * v;
        p += rho * uz * v;
    }
    let m_p = (two_t - p * u_ref) / (u_ref * u_ref);
    let q = area_ratio(case);
    let a_d = 0.25 * PI * case.port_diameter_m.powi(2);
    m_p / (rho * a_d * q * (q - 1.0))
}

/// The limit of `c_eq` at high Womersley number and small stroke, from Stokes-layer theory on the
/// potential flow of `solver`'s mesh with the patches at `u_ref` (m/s), at angular frequency `w`
/// (rad/s): where the potential flow slips past a wall at the amplitude `u_s` (relative to the
/// wall), a Stokes layer of thickness `delta = sqrt(2 nu / w)` dissipates `rho u_s^2 w delta / 4`
/// per unit area on time average (its shear `mu du/dy` squared over `mu`, integrated across the
/// layer), so a cycle takes `E = (pi rho delta / 2) sum u_s^2 A` out of the drive and
/// `c_eq = E / (pi w X^2) = (rho w delta / 2) sum (u_s / U)^2 A` over the port walls, the sleeve
/// and (closed ends) the plugs. The layer's impedance has equal resistive and reactive parts
/// (Stokes 1851; Landau & Lifshitz, Fluid Mechanics, sec. 24), so it also adds `c_eq / w` to the
/// port fluid's effective mass. Wall velocities are the faces' boundary values, slip velocities
/// the wall cells' tangential potential velocity; a sharp lip's singular slip is integrable.
pub fn stokes_layer_limit(
    case: &Case,
    solver: &mut SimpleSolver,
    u_ref: f64,
    w: f64,
    correctors: usize,
) -> anyhow::Result<StokesLayerLimit> {
    let mut flow = solver.initial_flow(u_ref);
    solver.potential_flow_corrected(&mut flow, correctors)?;
    let l_pot = match case.kind {
        GeometryKind::Pipe => case.outline.z_max(),
        GeometryKind::Port | GeometryKind::Profile => {
            equivalent_length_of(case, solver, &flow, u_ref)
        }
    };
    let closed = case.flow.ends == crate::case::EndsKind::Closed;
    let g = &solver.mesh.mesh;
    let ni = solver.mesh.n_internal();
    let mut sum = 0.0;
    for patch in &g.patches {
        let wall = match patch.kind {
            PatchKind::PortWall | PatchKind::Sleeve => true,
            PatchKind::Inlet | PatchKind::Outlet => closed,
            PatchKind::Axis => false,
        };
        if !wall {
            continue;
        }
        for f in patch.faces() {
            let (b, c) = (f - ni, g.owner[f]);
            let s = g.face_area_vector[f];
            let area = (s[0] * s[0] + s[1] * s[1]).sqrt();
            if area == 0.0 {
                continue;
            }
            let n = [s[0] / area, s[1] / area];
            let rel = [
                flow.u[geometry::Z].internal[c] - flow.u[geometry::Z].boundary[b],
                flow.u[geometry::R].internal[c] - flow.u[geometry::R].boundary[b],
            ];
            let normal = rel[0] * n[0] + rel[1] * n[1];
            let slip2 = rel[0] * rel[0] + rel[1] * rel[1] - normal * normal;
            sum += slip2 / (u_ref * u_ref) * 2.0 * PI * area;
        }
    }
    let rho = case.fluid.density_kg_m3;
    let delta = (2.0 * case.fluid.nu() / w).sqrt();
    let c_eq = 0.5 * rho * w * delta * sum;
    let q = area_ratio(case);
    let a_d = 0.25 * PI * case.port_diameter_m.powi(2);
    let dl = match case.kind {
        GeometryKind::Pipe => c_eq / w / (rho * a_d),
        GeometryKind::Port | GeometryKind::Profile => c_eq / w / (rho * a_d * q * (q - 1.0)),
    };
    Ok(StokesLayerLimit {
        c_eq_n_s_m: c_eq,
        equivalent_length_m: l_pot + dl,
        potential_flow_equivalent_length_m: l_pot,
    })
}

/// The high-frequency, small-stroke limit of [`stokes_layer_limit`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct StokesLayerLimit {
    /// Equivalent damping, N s/m.
    pub c_eq_n_s_m: f64,
    /// Equivalent length: the potential flow's plus the Stokes layers' reactive part, m.
    pub equivalent_length_m: f64,
    /// The potential flow's equivalent length alone, m.
    pub potential_flow_equivalent_length_m: f64,
}

/// Height of the thinnest wall cell on the port walls, m (twice the smallest wall distance).
fn thinnest_wall_cell_m(m: &FvMesh) -> f64 {
    let ni = m.n_internal();
    m.mesh.patch(PatchKind::PortWall).map_or(f64::NAN, |p| {
        p.faces()
            .map(|f| 2.0 * m.wall_distance[f - ni])
            .fold(f64::INFINITY, f64::min)
    })
}

/// The steady table's energy-equivalent damping at velocity amplitude `u_amp` (m/s), N s/m.
pub fn quasi_steady_c_eq(table: &DampingTable, u_amp: f64) -> anyhow::Result<f64> {
    let damper = PortDamper::new(table.clone(), DampingMethod::EnergyIntegral)?;
    Ok(damper.equivalent(u_amp).damping_n_s_m)
}

/// The steady damping table of `case` at `speeds` (m/s) in both directions, solved in parallel;
/// an unconverged point is an error.
pub fn steady_table(case: &Case, speeds: &[f64]) -> anyhow::Result<(DampingTable, Vec<Summary>)> {
    let mut table_case = case.clone();
    table_case.flow.velocities = speeds.iter().flat_map(|&s| [-s, s]).collect();
    let result = crate::commands::sweep::sweep(&table_case, true)?;
    if !result.failed.is_empty() {
        return Err(result.into_error().expect("failures present"));
    }
    let summaries: Vec<Summary> = result.points;
    if let Some(s) = summaries.iter().find(|s| !s.converged) {
        anyhow::bail!(
            "the steady solve of {:?} at {} m/s for the quasi-steady table did not converge",
            case.name,
            s.velocity_m_s
        );
    }
    let rows: Vec<_> = summaries
        .iter()
        .map(crate::output::table::damping_row)
        .collect();
    Ok((DampingTable::new(&rows)?, summaries))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The last four of alternating cycles spread by their range over the last one's, repeating
    /// ones by nothing; fewer than four cycles have no spread.
    #[test]
    fn the_spread_of_alternating_cycles_is_their_range_over_the_last() {
        let last = 1.1 * 1.004;
        let spread = energy_spread(&[0.5, 1.1, 1.0, 1.1, 1.0, last]).unwrap();
        assert!((spread - (last - 1.0) / last).abs() < 1e-15, "{spread}");
        // The start-up cycle is never in it: three cycles give the spread of the last two.
        let two = energy_spread(&[1.0, 1.1, 1.0]).unwrap();
        assert!((two - 0.1).abs() < 1e-15, "{two}");
        assert_eq!(energy_spread(&[0.5, 1.0]), None);
        assert_eq!(energy_spread(&[9.0, 2.0, 2.0, 2.0]), Some(0.0));
    }
}
