//! Shared helpers of the integration tests: load shipped cases, read profiles off a solution.
#![allow(dead_code)]

use geometry::{PatchKind, R, Z};
use portdamp::case::Case;
use portdamp::pipeline::Solved;

/// Reads and validates a shipped case file from `cases/`.
pub fn case(file: &str) -> Case {
    let path = format!("{}/cases/{file}", env!("CARGO_MANIFEST_DIR"));
    Case::from_toml(&std::fs::read_to_string(&path).expect("case file")).expect("valid case")
}

/// (z, r, p, u_z) of the cells next to the axis, ordered by z.
pub fn axis_cells(s: &Solved) -> Vec<(f64, f64, f64, f64)> {
    let m = &s.solver.mesh.mesh;
    let flow = &s.solution.flow;
    let axis = m.patch(PatchKind::Axis).expect("axis patch");
    let mut cells: Vec<_> = axis
        .faces()
        .map(|f| {
            let c = m.owner[f];
            let x = m.cell_centre[c];
            (x[Z], x[R], flow.p.internal[c], flow.u[Z].internal[c])
        })
        .collect();
    cells.sort_by(|a, b| a.0.total_cmp(&b.0));
    cells
}

/// Least-squares slope dp/dz of the axis cells with z in [z0, z1], Pa/m.
pub fn axis_pressure_gradient(s: &Solved, z0: f64, z1: f64) -> f64 {
    let pts: Vec<(f64, f64)> = axis_cells(s)
        .into_iter()
        .filter(|c| c.0 >= z0 && c.0 <= z1)
        .map(|c| (c.0, c.2))
        .collect();
    assert!(pts.len() >= 3, "too few cells in [{z0}, {z1}]");
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mx) * (p.1 - my), a.1 + (p.0 - mx).powi(2))
    });
    sxy / sxx
}

/// Relative difference `(a - b) / b`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}
