//! `portdamp mesh CASE [--out DIR]`: mesh a case, check its invariants, print its quality and
//! write `mesh.vtu` (cell field: volume per radian) for inspection.

use crate::case::Case;
use crate::commands::solve::read_case_text;
use crate::output::run_set::{Existing, RunSet};
use crate::output::vtu::{write_vtu, CellField};
use anyhow::Context;
use geometry::quality;
use std::path::Path;

fn velocity_of(case: &crate::case::Case) -> Option<f64> {
    case.flow.velocity.or(case.flow.velocities.first().copied())
}

/// The `mesh` subcommand.
pub fn run(case_path: &Path, out: &Path, existing: Existing) -> anyhow::Result<()> {
    let text = read_case_text(case_path)?;
    crate::output::run_set::refuse_input_inside(out, "CASE", case_path)?;
    let case = Case::from_toml(&text).with_context(|| format!("in {}", case_path.display()))?;
    // A mesh graded by y+ depends on the velocity: the case's own, or its sweep's first.
    let controls = match (case.first_cell_yplus, velocity_of(&case)) {
        (None, _) => case.mesh,
        (Some(_), Some(v)) => case.mesh_controls(v),
        (Some(y), None) => {
            return Err(crate::case::CaseError {
                key: "mesh.first_cell_yplus".to_string(),
                value: y.to_string(),
                allowed: "needs flow.velocity or flow.velocities to estimate the wall shear"
                    .to_string(),
            }
            .into())
        }
    };
    let mesh = case.build_mesh(&case.outline, &controls, false)?;
    let q = quality::check(&mesh, &case.outline)
        .map_err(|e| anyhow::anyhow!("mesh check failed: {e}"))?;
    crate::say!(
        "{}: {} cells in {} blocks, {} faces; max non-orthogonality {:.1} deg, max aspect ratio {:.1}, \
         closure error {:.1e}, min volume {:.3e} m^3/rad",
        case.name,
        mesh.n_cells(),
        mesh.blocks,
        mesh.n_faces(),
        q.max_non_orthogonality_deg,
        q.max_aspect_ratio,
        q.max_closure_error,
        q.min_volume
    );
    for p in &mesh.patches {
        crate::say!("  patch {:<10} {:>6} faces", p.kind.name(), p.end - p.start);
    }
    let set = RunSet::open(out, "mesh", &case.name, text.as_bytes(), existing)?;
    let path = set.dir().join("mesh.vtu");
    write_vtu(
        &path,
        &mesh.points,
        &mesh.cells,
        &[CellField {
            name: "volume_m3_per_rad",
            components: 1,
            values: &mesh.cell_volume,
        }],
    )?;
    set.finish()?;
    crate::say!("wrote {}", path.display());
    Ok(())
}
