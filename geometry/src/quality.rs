//! Mesh invariants and quality figures.
//!
//! The invariants are what the finite-volume discretisation relies on: each cell is closed (its
//! face area vectors, with the wedge side faces' `(0, -A)`, sum to zero), all volumes are
//! positive, and the boundary patches cover the domain outline exactly (their lengths add up to
//! the outline's, patch by patch). [`check`] returns the first violation as a message.

use crate::mesh::{Mesh, PatchKind, R, Z};
use crate::shape::Outline;

/// Quality figures of a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// Largest relative closure error `|sum S_f - (0, A)| / sum |S_f|` over cells.
    pub max_closure_error: f64,
    /// Smallest cell volume per radian, m^3/rad.
    pub min_volume: f64,
    /// Largest angle between a face normal and the owner-neighbour line, degrees.
    pub max_non_orthogonality_deg: f64,
    /// Largest cell aspect ratio (longest over shortest face).
    pub max_aspect_ratio: f64,
}

/// Computes the quality figures of `mesh`.
pub fn quality(mesh: &Mesh) -> Quality {
    let n = mesh.n_cells();
    let mut sum = vec![[0.0f64; 2]; n];
    let mut mag = vec![0.0f64; n];
    for f in 0..mesh.n_faces() {
        let s = mesh.face_area_vector[f];
        let o = mesh.owner[f];
        sum[o][Z] += s[Z];
        sum[o][R] += s[R];
        mag[o] += mesh.face_area[f];
        if f < mesh.n_internal() {
            let nb = mesh.neighbour[f];
            sum[nb][Z] -= s[Z];
            sum[nb][R] -= s[R];
            mag[nb] += mesh.face_area[f];
        }
    }
    let max_closure_error = (0..n)
        .map(|c| sum[c][Z].hypot(sum[c][R] - mesh.cell_area[c]) / (mag[c] + mesh.cell_area[c]))
        .fold(0.0, f64::max);
    let min_volume = mesh
        .cell_volume
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let max_non_orthogonality_deg = (0..mesh.n_internal())
        .map(|f| {
            let (p, q) = (
                mesh.cell_centre[mesh.owner[f]],
                mesh.cell_centre[mesh.neighbour[f]],
            );
            let d = [q[Z] - p[Z], q[R] - p[R]];
            let nrm = mesh.face_normal[f];
            let cos = (d[Z] * nrm[Z] + d[R] * nrm[R]) / d[Z].hypot(d[R]);
            cos.clamp(-1.0, 1.0).acos().to_degrees()
        })
        .fold(0.0, f64::max);
    let max_aspect_ratio = mesh
        .cells
        .iter()
        .map(|c| {
            let l: Vec<f64> = (0..4)
                .map(|e| {
                    let (a, b) = (mesh.points[c[e]], mesh.points[c[(e + 1) % 4]]);
                    (b[Z] - a[Z]).hypot(b[R] - a[R])
                })
                .collect();
            l.iter().copied().fold(0.0, f64::max) / l.iter().copied().fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    Quality {
        max_closure_error,
        min_volume,
        max_non_orthogonality_deg,
        max_aspect_ratio,
    }
}

/// Length of the outline part that each patch must cover, m.
fn outline_length(outline: &Outline, kind: PatchKind) -> f64 {
    let top = &outline.top;
    match kind {
        PatchKind::Inlet => top[0][R],
        PatchKind::Outlet => top[top.len() - 1][R],
        PatchKind::Axis => outline.z_max(),
        _ => top
            .windows(2)
            .zip(&outline.top_patch)
            .filter(|(_, k)| **k == kind)
            .map(|(s, _)| (s[1][Z] - s[0][Z]).hypot(s[1][R] - s[0][R]))
            .sum(),
    }
}

/// Checks the invariants of `mesh` built from `outline`; returns the first violation.
pub fn check(mesh: &Mesh, outline: &Outline) -> Result<Quality, String> {
    let q = quality(mesh);
    if q.max_closure_error > 1e-12 {
        return Err(format!(
            "a cell is not closed: relative closure error {:e}",
            q.max_closure_error
        ));
    }
    if q.min_volume.is_nan() || q.min_volume <= 0.0 {
        return Err(format!(
            "a cell has non-positive volume {:e} m^3/rad",
            q.min_volume
        ));
    }
    for f in mesh.n_internal()..mesh.n_faces() {
        if !mesh.patches.iter().any(|p| p.faces().contains(&f)) {
            return Err(format!("boundary face {f} belongs to no patch"));
        }
    }
    let scale = outline.z_max();
    for kind in [
        PatchKind::Inlet,
        PatchKind::Outlet,
        PatchKind::Axis,
        PatchKind::Sleeve,
        PatchKind::PortWall,
    ] {
        let want = outline_length(outline, kind);
        let have: f64 = mesh
            .patch(kind)
            .map_or(0.0, |p| p.faces().map(|f| mesh.face_length[f]).sum());
        if (want - have).abs() > 1e-12 * scale {
            return Err(format!(
                "patch {} covers {have} m of the outline's {want} m",
                kind.name()
            ));
        }
    }
    Ok(q)
}
