//! The one-way pipeline of a single solve: case -> outline -> mesh -> boundary conditions ->
//! SIMPLE -> integrals. Reverse flow (negative velocity) is solved on the mirrored domain and its
//! results are mapped back, so every reported quantity keeps the sign of the case's +z axis.

use crate::case::{Case, EndsKind, InletKind};
use anyhow::Context;
use geometry::{quality, Mesh, PatchKind, R, Z};
use serde::Serialize;
use solver::boundary::{
    Axis, EndPlug, InletProfile, PatchCondition, PressureOutlet, VelocityInlet, Wall,
};
use solver::flow::Residuals;
use solver::fvmesh::FvMesh;
use solver::report;
use solver::{Flow, SimpleSolver, Solution};
use std::time::Instant;

/// The figures of one solve, as written to `summary.json`.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct Summary {
    /// Case name.
    pub name: String,
    /// Turbulence model name.
    pub model: String,
    /// The turbulence model's transported fields, the order of `final_residuals.turbulence`
    /// (empty in laminar flow).
    pub turbulence_equations: Vec<String>,
    /// What closes the end planes: "closed" (the reservoirs' end plugs) or "open" (velocity
    /// inlet, pressure outlet).
    pub ends: String,
    /// Number of cells.
    pub cells: usize,
    /// Structured blocks of the mesh.
    pub blocks: usize,
    /// Largest face non-orthogonality, degrees.
    pub max_non_orthogonality_deg: f64,
    /// SIMPLE iterations run.
    pub iterations: usize,
    /// True when the solve converged: by residuals, extrapolated, with the integrals settled on
    /// a plateau, or time-averaged.
    pub converged: bool,
    /// How it converged: "residuals", "integrals" (continuity on a plateau), "extrapolated"
    /// (the integrals' remaining change estimated below the tolerance), "time-averaged" or
    /// "not-converged".
    pub convergence: solver::monitor::Convergence,
    /// The steady loop's contraction per iteration at its last iteration: the slowest of the
    /// residuals' and the integrals' (see docs/method.md, Convergence).
    #[serde(default)]
    pub convergence_rate: Option<f64>,
    /// Estimated change still to come of dp_total and force_z, the larger relative to its
    /// magnitude, extrapolated from that rate; absent when the loop was not converging.
    #[serde(default)]
    pub estimated_remaining_change: Option<f64>,
    /// The velocity (m/s) of the converged neighbour whose state, carried to this velocity,
    /// started the solve; absent for a cold start (potential flow).
    #[serde(default)]
    pub started_from_m_s: Option<f64>,
    /// Relative variation of dp_total and force_z over the last settling window (sampled every
    /// iteration, so no limit cycle passes as settled).
    pub integral_variation: Option<f64>,
    /// The algorithm switches, in order: SIMPLEC to pseudo-transient continuation (when it
    /// diverged, stalled or ran into a limit cycle) and on to the time loop (when no steady answer was found).
    pub fallbacks: Vec<solver::Fallback>,
    /// For a time-averaged answer, half the peak-to-peak range of dp_total over the averaging
    /// periods, Pa.
    pub dp_total_amplitude_pa: Option<f64>,
    /// For a time-averaged answer, half the peak-to-peak range of the port force, N.
    pub force_z_amplitude_n: Option<f64>,
    /// For a time-averaged answer, the dominant frequency of dp_total, Hz.
    pub dominant_frequency_hz: Option<f64>,
    /// The time loop's statistics (steps, dt, periods, mean, min and max of dp_total and the
    /// force), when it ran.
    pub time_average: Option<solver::transient::TimeAverage>,
    /// Relative (reservoir bulk) velocity, m/s; negative is reverse flow.
    pub velocity_m_s: f64,
    /// Bulk velocity in the narrowest section, m/s.
    pub port_velocity_m_s: f64,
    /// Reynolds number in the narrowest section.
    pub reynolds_port: f64,
    /// Area-averaged static pressure, inlet plane (z = 0) minus outlet plane, Pa.
    pub dp_static_pa: f64,
    /// Total pressure weighted by the signed mass flux, inlet plane minus outlet plane, Pa (for
    /// a time-averaged answer its time mean; the other plane and force figures are then those of
    /// the time-mean flow).
    pub dp_total_pa: f64,
    /// Total-pressure loss from the inlet plane to the port's mid-length plane, Pa.
    pub dp_inlet_pa: f64,
    /// Total-pressure loss from the port's mid-length plane to the outlet plane, Pa.
    pub dp_outlet_pa: f64,
    /// Axial position of the plane used as the port's mid-length plane, m.
    pub mid_plane_z_m: f64,
    /// Axial force of the fluid on the port walls (pipe: its wall), full circle, +z, N (for a
    /// time-averaged answer its time mean).
    pub force_z_n: f64,
    /// Pressure part of `force_z_n`, N.
    pub force_pressure_z_n: f64,
    /// Viscous part of `force_z_n`, N.
    pub force_viscous_z_n: f64,
    /// Damping coefficient `force_z_n / velocity_m_s`, N s/m.
    pub damping_n_s_m: f64,
    /// Axial force of the fluid on the sleeve, full circle, N.
    pub sleeve_force_z_n: f64,
    /// Mass flow along +z through the domain, kg/s.
    pub mass_flow_kg_s: f64,
    /// Largest cell mass imbalance after the last correction, relative to the inlet mass flow.
    pub max_mass_imbalance: f64,
    /// Smallest first-cell y+ on the port walls (k-epsilon: y* = C_mu^1/4 k^1/2 y / nu).
    pub yplus_min: f64,
    /// Largest first-cell y+ on the port walls.
    pub yplus_max: f64,
    /// Area-weighted mean first-cell y+ on the port walls.
    pub yplus_mean: f64,
    /// Area-weighted mean first-cell y+ on the bore and cones only (port-wall faces facing
    /// radially, |n_r| > |n_z|): where the wall shear that damps the port acts; the flat port
    /// faces hold stagnation regions of low y+ by nature.
    pub yplus_bore_mean: f64,
    /// Lowest absolute static pressure of the mean flow, Pa: `fluid.mean_pressure` plus the
    /// lowest cell pressure relative to the domain's volume mean.
    pub min_absolute_pressure_pa: f64,
    /// Where it is, `[z, r]` in the case's coordinates, m.
    pub min_pressure_at_m: [f64; 2],
    /// True when it lies below `fluid.vapour_pressure`: the liquid would cavitate there and the
    /// single-phase answer does not hold.
    pub cavitates: bool,
    /// Where dp_total comes from, region by region along the flow, beside the textbook terms of
    /// the same port; absent for a domain without reservoir gaps (a pipe).
    #[serde(default)]
    pub loss_budget: Option<crate::loss_budget::LossBudget>,
    /// Residuals of the last iteration.
    pub final_residuals: Residuals,
    /// Wall-clock time of mesh, set-up and solve, s.
    pub wall_seconds: f64,
}

/// A solve's summary together with the solver state needed to write fields.
pub struct Solved {
    /// The figures.
    pub summary: Summary,
    /// The solver (mesh, boundary set) used.
    pub solver: SimpleSolver,
    /// The converged (or last) state.
    pub solution: Solution,
    /// True when the domain was mirrored for reverse flow.
    pub mirrored: bool,
}

/// Patch conditions of `case` at a positive bulk velocity `u` (m/s), in mesh patch order.
pub fn patch_conditions(case: &Case, mesh: &Mesh, u: f64) -> Vec<Box<dyn PatchCondition>> {
    let inlet_radius = case.inlet_diameter_m / 2.0;
    let turbulence = inlet_turbulence_of(case, u);
    mesh.patches
        .iter()
        .map(|p| -> Box<dyn PatchCondition> {
            match (p.kind, case.flow.ends) {
                (PatchKind::Inlet | PatchKind::Outlet, EndsKind::Closed) => {
                    Box::new(EndPlug { velocity_m_s: u })
                }
                (PatchKind::Inlet, EndsKind::Open) => Box::new(VelocityInlet {
                    mean_m_s: u,
                    profile: match case.flow.inlet {
                        InletKind::Uniform => InletProfile::Uniform,
                        InletKind::Parabolic => InletProfile::Parabolic {
                            radius_m: inlet_radius,
                        },
                    },
                    turbulence: turbulence.clone(),
                }),
                (PatchKind::Outlet, EndsKind::Open) => Box::new(PressureOutlet {
                    pressure_pa: 0.0,
                    backflow_turbulence: turbulence.clone(),
                }),
                (PatchKind::Sleeve, _) => Box::new(Wall {
                    velocity_m_s: [if case.flow.sleeve_moving { u } else { 0.0 }, 0.0],
                }),
                (PatchKind::PortWall, _) => Box::new(Wall {
                    velocity_m_s: [0.0, 0.0],
                }),
                (PatchKind::Axis, _) => Box::new(Axis),
            }
        })
        .collect()
}

/// The turbulence model's inlet values of `case` at bulk velocity `u` (m/s), from its intensity
/// and length scale (k-epsilon: `[k, epsilon]`); none in laminar flow.
pub fn inlet_turbulence_of(case: &Case, u: f64) -> Vec<f64> {
    case.flow.model.turbulence().map_or(Vec::new(), |m| {
        (m.inlet)(
            u,
            case.flow.turbulence_intensity,
            case.flow.turbulence_length_scale_m,
        )
    })
}

/// Builds the solver for `case` at velocity `v` (m/s); the bool is true when mirrored.
pub fn build_solver(case: &Case, v: f64) -> anyhow::Result<(SimpleSolver, bool)> {
    let mirrored = v < 0.0;
    let outline = if mirrored {
        case.outline.mirrored()
    } else {
        case.outline.clone()
    };
    let mesh = case.build_mesh(&outline, &case.mesh_controls(v), mirrored)?;
    quality::check(&mesh, &outline).map_err(|e| anyhow::anyhow!("mesh check failed: {e}"))?;
    Ok((solver_on_mesh(case, mesh, v.abs())?, mirrored))
}

/// The solver of `case` on a checked `mesh` with its patches at the positive bulk velocity `u`
/// (m/s) and, in turbulent flow, the model switched on with the inlet values of `u`.
pub fn solver_on_mesh(case: &Case, mesh: Mesh, u: f64) -> anyhow::Result<SimpleSolver> {
    let patches = patch_conditions(case, &mesh, u);
    let mut solver = SimpleSolver::new(FvMesh::new(mesh), case.fluid, case.solver, patches)?;
    if let Some(model) = case.flow.model.turbulence() {
        solver.enable_turbulence(model, &inlet_turbulence_of(case, u));
    }
    Ok(solver)
}

/// Length scale of the starting epsilon per narrowest-bore diameter: a quarter of the mixing length
/// `0.07 d`, about the median over cells of the converged `C_mu^3/4 k^3/2 / eps` on both seed ports
/// (0.24-0.39 of `0.07 d` at 0.01-0.1 m/s). The converged answer does not depend on it; the
/// iterations until the inlet pressure settles do: 0.07 d took 109-128 (sudden, 0.01-0.1 m/s) and
/// 76-95 (conical), this start 56-60 and 72-78, with every seed point still converging.
const START_LENGTH_PER_BORE_DIAMETER: f64 = 0.25 * 0.07;

/// The state SIMPLE starts from: potential flow with the case's boundary fluxes (OpenFOAM's
/// `potentialFoam`) and, in turbulent flow, k and epsilon of the inlet's intensity at the local
/// potential-flow speed, epsilon with the length scale `START_LENGTH_PER_BORE_DIAMETER` of the
/// narrowest bore (where most of the turbulence is made). On the seed sudden port at 0.05 m/s the
/// potential-flow start took the solve from 530 to 438 iterations.
pub fn starting_flow(case: &Case, solver: &mut SimpleSolver, v: f64) -> anyhow::Result<Flow> {
    let mut flow = solver.initial_flow(v);
    solver
        .potential_flow(&mut flow)
        .context("potential-flow start")?;
    let start_length_m = START_LENGTH_PER_BORE_DIAMETER * 2.0 * case.outline.r_min();
    solver.start_turbulence_from(&flow, case.flow.turbulence_intensity, start_length_m);
    Ok(flow)
}

/// Solves `case` at velocity `v` (m/s); `observe` sees the residuals of every iteration.
pub fn solve(case: &Case, v: f64, observe: impl FnMut(&Residuals)) -> anyhow::Result<Solved> {
    solve_from(case, v, None, observe)
}

/// Solves `case` at velocity `v` (m/s) from the converged state of `neighbour` (the same case
/// at another velocity of the same sign) carried to `v`: as it is when both have the same mesh
/// ([`SimpleSolver::warm_start`]), mapped onto this mesh when the neighbour's is another of the
/// same outline ([`SimpleSolver::mapped_start`]; `sweep` does not chain such points, BENCHMARKS.md
/// section 5); from the cold start (potential flow, [`starting_flow`]) without one.
/// `summary.started_from_m_s` says which.
pub fn solve_from(
    case: &Case,
    v: f64,
    neighbour: Option<&Solved>,
    observe: impl FnMut(&Residuals),
) -> anyhow::Result<Solved> {
    let start = Instant::now();
    let (mut solver, mirrored) = build_solver(case, v)?;
    let warm = neighbour.filter(|n| {
        mirrored == n.mirrored && n.summary.converged && n.summary.velocity_m_s * v > 0.0
    });
    let flow = if let Some(neighbour) = warm {
        let v0 = neighbour.summary.velocity_m_s;
        let state = neighbour.solver.turbulence.as_ref().map(|m| m.state());
        // The turbulence relaxation's ramp damps the first iterations of a cold start, far from
        // the answer; a start from a converged neighbour is near it.
        solver.settings.relax_ramp_iterations = 0;
        let (old, new) = (&neighbour.solver.mesh, &solver.mesh.mesh);
        if old.mesh.points == new.points && old.mesh.cells == new.cells {
            solver.warm_start(&neighbour.solution.flow, state.as_ref(), v / v0)
        } else {
            // A mesh of its own (graded for this velocity's y+): the neighbour's state mapped.
            solver
                .mapped_start(old, &neighbour.solution.flow, state.as_ref(), v / v0)
                .context("mapped start")?
        }
    } else {
        starting_flow(case, &mut solver, v.abs())?
    };
    let solution = solver
        .solve(flow, observe)
        .with_context(|| format!("case {:?} at velocity {v} m/s", case.name))?;
    let mut summary = summarise(case, v, &solver, &solution, start.elapsed().as_secs_f64())?;
    summary.started_from_m_s = warm.map(|n| n.summary.velocity_m_s);
    Ok(Solved {
        summary,
        solver,
        solution,
        mirrored,
    })
}

/// First-cell y+ of every wall face: (faces, y+). With k-epsilon it is the wall function's
/// `y* = C_mu^(1/4) k^(1/2) y / nu`; in laminar flow `y u_tau / nu` with `u_tau = sqrt(|tau_w| / rho)`.
pub fn wall_yplus(s: &SimpleSolver, sol: &Solution) -> (Vec<usize>, Vec<f64>) {
    if let Some(model) = &s.turbulence {
        return model.wall_yplus();
    }
    let m = &s.mesh;
    let g = &m.mesh;
    let ni = m.n_internal();
    let flow = &sol.flow;
    let nu = s.fluid.nu();
    let mut faces = Vec::new();
    let mut yplus = Vec::new();
    for (patch, cond) in g.patches.iter().zip(&s.boundaries.patches) {
        if cond.wall_velocity().is_none() {
            continue;
        }
        for f in patch.faces() {
            let (o, b, n) = (g.owner[f], f - ni, g.face_normal[f]);
            let du = [
                flow.u[Z].internal[o] - flow.u[Z].boundary[b],
                flow.u[R].internal[o] - flow.u[R].boundary[b],
            ];
            let dn = du[Z] * n[Z] + du[R] * n[R];
            let du_t = (du[Z] - dn * n[Z]).hypot(du[R] - dn * n[R]);
            let y = m.wall_distance[b];
            let u_tau = (nu * du_t / y).sqrt();
            faces.push(f);
            yplus.push(y * u_tau / nu);
        }
    }
    (faces, yplus)
}

fn summarise(
    case: &Case,
    v: f64,
    s: &SimpleSolver,
    sol: &Solution,
    seconds: f64,
) -> anyhow::Result<Summary> {
    let mesh = &s.mesh;
    let flow = &sol.flow;
    let rho = case.fluid.density_kg_m3;
    let plane = |k| report::area_averaged_pressure(mesh, flow, rho, k);
    let total = |k| report::flux_weighted_total_pressure(mesh, flow, rho, k);
    let missing = || anyhow::anyhow!("the mesh lacks an inlet or outlet patch");
    let dp_static = plane(PatchKind::Inlet).ok_or_else(missing)?
        - plane(PatchKind::Outlet).ok_or_else(missing)?;
    let dp_total = total(PatchKind::Inlet).ok_or_else(missing)?
        - total(PatchKind::Outlet).ok_or_else(missing)?;
    let (fp, fv) = report::wall_force_z(mesh, flow, s.mu_face(), PatchKind::PortWall);
    let (sp, sv) = report::wall_force_z(mesh, flow, s.mu_face(), PatchKind::Sleeve);
    // Mirrored solves ran in z' = z_max - z: pressure drops along the flow and forces along +z' flip.
    let sign = v.signum();
    let last = sol
        .history
        .last()
        .cloned()
        .ok_or_else(|| anyhow::anyhow!("no iterations were run"))?;
    let q = quality::quality(&mesh.mesh);
    let port_z = mesh
        .mesh
        .port_z
        .ok_or_else(|| anyhow::anyhow!("the outline has no port body"))?;
    let (z_mid, p0_mid) =
        report::plane_total_pressure(mesh, flow, rho, 0.5 * (port_z[0] + port_z[1]))
            .ok_or_else(|| anyhow::anyhow!("no axial face plane crosses the port body"))?;
    let p0_in = total(PatchKind::Inlet).ok_or_else(missing)?;
    let p0_out = total(PatchKind::Outlet).ok_or_else(missing)?;
    // Reverse flow: the case's inlet-side loss is the mirrored solve's outlet-side loss.
    let (dp_in, dp_out) = if v < 0.0 {
        (p0_mid - p0_out, p0_in - p0_mid)
    } else {
        (p0_in - p0_mid, p0_mid - p0_out)
    };
    let (faces, yplus) = wall_yplus(s, sol);
    let [yplus_min, yplus_max, yplus_mean] =
        report::wall_statistics(mesh, &faces, &yplus, PatchKind::PortWall).unwrap_or([0.0; 3]);
    let radial: Vec<(usize, f64)> = faces
        .iter()
        .zip(&yplus)
        .filter(|(f, _)| mesh.mesh.face_normal[**f][R].abs() > mesh.mesh.face_normal[**f][Z].abs())
        .map(|(f, y)| (*f, *y))
        .collect();
    let (bore_faces, bore_yplus): (Vec<usize>, Vec<f64>) = radial.into_iter().unzip();
    let yplus_bore_mean =
        report::wall_statistics(mesh, &bore_faces, &bore_yplus, PatchKind::PortWall)
            .map_or(yplus_mean, |s| s[2]);
    let z_max = case.outline.z_max();
    let (below_mean, [z_low, r_low]) = report::lowest_pressure_below_mean(mesh, flow, rho);
    let min_absolute_pressure_pa = case.pressure_level.mean_pressure_pa + below_mean;
    // A time-averaged answer reports the time means of what a user reads (dp_total is not linear
    // in the flow, so that of the mean flow differs); the other figures are of the mean flow.
    let (dp_total, force_z) = match &sol.time_average {
        Some(t) if sol.convergence == solver::monitor::Convergence::TimeAveraged => {
            (t.dp_total_pa.mean, t.force_z_n.mean)
        }
        _ => (dp_total, fp + fv),
    };
    let summary = Summary {
        name: case.name.clone(),
        model: case.flow.model.name().to_string(),
        turbulence_equations: case
            .flow
            .model
            .equations()
            .iter()
            .map(|e| e.to_string())
            .collect(),
        ends: case.flow.ends.name().to_string(),
        cells: mesh.n_cells(),
        blocks: mesh.mesh.blocks,
        max_non_orthogonality_deg: q.max_non_orthogonality_deg,
        iterations: sol.history.len(),
        converged: sol.converged,
        convergence: sol.convergence,
        convergence_rate: sol.approach.map(|a| a.rate),
        estimated_remaining_change: sol.approach.and_then(|a| a.remaining),
        started_from_m_s: None,
        integral_variation: sol.integral_variation,
        fallbacks: sol.fallbacks.clone(),
        dp_total_amplitude_pa: sol.time_average.as_ref().map(|t| t.dp_total_pa.amplitude()),
        force_z_amplitude_n: sol.time_average.as_ref().map(|t| t.force_z_n.amplitude()),
        dominant_frequency_hz: sol
            .time_average
            .as_ref()
            .and_then(|t| t.dominant_frequency_hz),
        time_average: sol
            .time_average
            .clone()
            .map(|t| solver::transient::TimeAverage {
                dp_total_pa: t.dp_total_pa.signed(sign),
                force_z_n: t.force_z_n.signed(sign),
                dp_total_interval: t.dp_total_interval.map(|i| i.signed(sign)),
                force_z_interval: t.force_z_interval.map(|i| i.signed(sign)),
                dp_total_drift: t.dp_total_drift.map(|d| d.signed(sign)),
                force_z_drift: t.force_z_drift.map(|d| d.signed(sign)),
                ..t
            }),
        velocity_m_s: v,
        port_velocity_m_s: case.port_velocity(v),
        reynolds_port: case.port_reynolds(v),
        dp_static_pa: sign * dp_static,
        dp_total_pa: sign * dp_total,
        dp_inlet_pa: sign * dp_in,
        dp_outlet_pa: sign * dp_out,
        mid_plane_z_m: if v < 0.0 { z_max - z_mid } else { z_mid },
        force_z_n: sign * force_z,
        force_pressure_z_n: sign * fp,
        force_viscous_z_n: sign * fv,
        damping_n_s_m: force_z / v.abs(),
        sleeve_force_z_n: sign * (sp + sv),
        mass_flow_kg_s: -sign * report::mass_flow(mesh, flow, PatchKind::Inlet),
        max_mass_imbalance: report::max_mass_imbalance(mesh, flow),
        yplus_min,
        yplus_max,
        yplus_mean,
        yplus_bore_mean,
        min_absolute_pressure_pa,
        min_pressure_at_m: [if v < 0.0 { z_max - z_low } else { z_low }, r_low],
        cavitates: min_absolute_pressure_pa < case.pressure_level.vapour_pressure_pa,
        loss_budget: crate::loss_budget::budget(
            case,
            v,
            &crate::loss_budget::SolvedFlow {
                mesh,
                flow,
                mu_face: s.mu_face(),
                time_mean: sol.convergence == solver::monitor::Convergence::TimeAveraged,
            },
        ),
        final_residuals: last,
        wall_seconds: seconds,
    };
    let numbers = [
        summary.dp_inlet_pa,
        summary.dp_outlet_pa,
        summary.yplus_mean,
        summary.dp_static_pa,
        summary.dp_total_pa,
        summary.force_z_n,
        summary.damping_n_s_m,
        summary.sleeve_force_z_n,
        summary.mass_flow_kg_s,
    ];
    if numbers.iter().any(|x| !x.is_finite()) {
        anyhow::bail!(
            "case {:?} at {v} m/s produced a non-finite integral: {summary:?}",
            case.name
        );
    }
    Ok(summary)
}
