//! `portdamp export-openfoam CASE [--velocity V] --out DIR`: the same problem as an OpenFOAM v1912
//! case (wedge polyMesh, 0/, constant/, system/ with matching function objects).

use crate::commands::solve::read_case;
use crate::output::openfoam;
use std::path::Path;

/// The `export-openfoam` subcommand.
pub fn run(
    case_path: &Path,
    velocity: Option<f64>,
    out: &Path,
    iterations: usize,
) -> anyhow::Result<()> {
    let case = read_case(case_path)?;
    let v = crate::commands::solve::case_velocity(&case, velocity)?;
    let poly = openfoam::export(&case, v, out, iterations)?;
    if case.flow.model.name() == solver::turbulence::k_epsilon::ENTRY_TWO_LAYER.name {
        eprintln!(
            "note: OpenFOAM v1912 has no two-layer k-epsilon: the case uses kEpsilon with \
             nutUSpaldingWallFunction and epsilonWallFunction's lowReCorrection, the nearest it has; \
             flow.model = \"k-epsilon\" (log-law wall functions) is the same model in both codes"
        );
    }
    crate::say!(
        "wrote an OpenFOAM case to {}: {} cells, {} points, {} faces ({} internal), wedge {} deg; run: \
         (cd {} && checkMesh && simpleFoam)",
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
