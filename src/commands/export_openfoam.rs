//! `portdamp export-openfoam CASE [--velocity V] --out DIR`: the same problem as an OpenFOAM v1912
//! case (wedge polyMesh, 0/, constant/, system/ with matching function objects); with
//! `--frequency F --amplitude X` the oscillating flow of `portdamp oscillate` as a pimpleFoam case
//! on the oscillation's own mesh.

use crate::oscillation::{self, Oscillation};
use crate::output::openfoam::{self, PeriodicDrive};
use std::f64::consts::PI;
use std::path::Path;

/// The oscillating export's drive, as given on the command line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodic {
    /// Drive frequency, Hz.
    pub frequency_hz: f64,
    /// Relative displacement amplitude, m.
    pub amplitude_m: f64,
    /// Cycles run.
    pub cycles: usize,
    /// Time steps per cycle.
    pub steps_per_cycle: usize,
}

/// The `export-openfoam` subcommand.
pub fn run(
    case_path: &Path,
    velocity: Option<f64>,
    out: &Path,
    iterations: usize,
    periodic: Option<Periodic>,
    model: Option<&str>,
) -> anyhow::Result<()> {
    let case = crate::commands::oscillate::read_case(case_path, model)?;
    let (poly, solver) = match periodic {
        None => {
            let v = crate::commands::solve::case_velocity(&case, velocity)?;
            (openfoam::export(&case, v, out, iterations)?, "simpleFoam")
        }
        Some(p) => {
            let o = Oscillation {
                frequency_hz: p.frequency_hz,
                amplitude_m: p.amplitude_m,
                steps_per_cycle: p.steps_per_cycle,
                max_cycles: p.cycles,
                phases: 0,
                probe_planes_m: None,
                outer_tolerance: oscillation::OUTER_TOLERANCE,
                outer_correctors: oscillation::outer_correctors(&case),
            };
            oscillation::check(&case, &o)?;
            let w = 2.0 * PI * o.frequency_hz;
            let mesh = oscillation::oscillation_mesh(&case, o.amplitude_m * w, w)?;
            let drive = PeriodicDrive {
                frequency_hz: o.frequency_hz,
                amplitude_m: o.amplitude_m,
                steps_per_cycle: o.steps_per_cycle,
                cycles: p.cycles,
                outer_correctors: o.outer_correctors,
                outer_tolerance: o.outer_tolerance,
                relax: oscillation::OUTER_RELAXATION,
            };
            (
                openfoam::export_periodic(&case, &mesh, &drive, out)?,
                "pimpleFoam",
            )
        }
    };
    if case.flow.model.name() == solver::turbulence::k_epsilon::ENTRY_TWO_LAYER.name {
        eprintln!(
            "note: OpenFOAM v1912 has no two-layer k-epsilon: the case uses kEpsilon with \
             nutUSpaldingWallFunction and epsilonWallFunction's lowReCorrection, the nearest it has; \
             flow.model = \"k-epsilon\" (log-law wall functions) is the same model in both codes"
        );
    }
    crate::say!(
        "wrote an OpenFOAM case to {}: {} cells, {} points, {} faces ({} internal), wedge {} deg; run: \
         (cd {} && checkMesh && {solver})",
        out.display(),
        poly.cells,
        poly.points.len(),
        poly.faces.len(),
        poly.neighbour.len(),
        openfoam::WEDGE_DEG,
        out.display()
    );
    Ok(())
}
