//! Files: JSON summaries, VTU fields and collections. Every file is written atomically
//! (a temporary file in the same directory, then a rename), so a reader never sees half a file.

pub mod plots;
pub mod table;
pub mod vtu;

use crate::pipeline::Solved;
use anyhow::Context;
use geometry::{R, Z};
use std::path::Path;

/// Writes `bytes` to `path` through a temporary sibling and a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// Writes `value` as pretty JSON to `path`, atomically.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Writes the cell fields of a solve to `path` (.vtu), in the case's own z direction.
///
/// Fields: `U` (m/s, VTK components (x, y, z) = (u_r, 0, u_z)), `p` (Pa), `p_total` (Pa) and,
/// with k-epsilon, `k` (m^2/s^2), `epsilon` (m^2/s^3), `nu_t` (m^2/s).
pub fn write_fields(path: &Path, solved: &Solved, density_kg_m3: f64) -> anyhow::Result<()> {
    let mesh = &solved.solver.mesh.mesh;
    let flow = &solved.solution.flow;
    let z_max = mesh.points.iter().fold(0.0f64, |m, p| m.max(p[Z]));
    // A mirrored (reverse-flow) solve is mapped back: z -> z_max - z, u_z -> -u_z.
    let (points, sign): (Vec<[f64; 2]>, f64) = if solved.mirrored {
        (
            mesh.points.iter().map(|p| [z_max - p[Z], p[R]]).collect(),
            -1.0,
        )
    } else {
        (mesh.points.clone(), 1.0)
    };
    // Mirroring reverses the orientation of each quad: restore counter-clockwise order.
    let cells: Vec<[usize; 4]> = if solved.mirrored {
        mesh.cells
            .iter()
            .map(|c| [c[1], c[0], c[3], c[2]])
            .collect()
    } else {
        mesh.cells.clone()
    };
    let n = mesh.n_cells();
    let mut u = Vec::with_capacity(3 * n);
    let mut p_total = Vec::with_capacity(n);
    for i in 0..n {
        let (uz, ur) = (flow.u[Z].internal[i], flow.u[R].internal[i]);
        u.extend_from_slice(&[ur, 0.0, sign * uz]);
        p_total.push(flow.p.internal[i] + 0.5 * density_kg_m3 * (uz * uz + ur * ur));
    }
    let fields = [
        vtu::CellField {
            name: "U",
            components: 3,
            values: &u,
        },
        vtu::CellField {
            name: "p",
            components: 1,
            values: &flow.p.internal,
        },
        vtu::CellField {
            name: "p_total",
            components: 1,
            values: &p_total,
        },
    ];
    vtu::write_vtu(path, &points, &cells, &fields)
}
