//! Files: JSON summaries, VTU fields and collections. Every file is written atomically
//! (a temporary file in the same directory, then a rename), so a reader never sees half a file.

pub mod frf;
pub mod history;
pub mod openfoam;
pub mod plots;
pub mod png;
pub mod run_set;
pub mod table;
pub mod vtu;

use crate::pipeline::Solved;
use anyhow::Context;
use geometry::{R, Z};
use std::path::Path;

/// Writes `bytes` to `path` through a hidden temporary sibling, synced, and a rename, so a
/// reader (ParaView watching a folder) never sees half a file; the temporary is removed on
/// every failure, and the file is recorded in the open output sets that hold it.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    use std::io::Write;
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let name = path
        .file_name()
        .with_context(|| format!("output path {} has no file name", path.display()))?
        .to_string_lossy();
    run_set::record_intent(path);
    let tmp = dir.join(format!(
        ".{name}.tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        f.write_all(bytes)?;
        // A full disk may report itself only here, on delayed allocation.
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("writing {}", path.display()))?;
    run_set::record(path);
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
/// Fields: `U` (m/s, VTK components (x, y, z) = (u_r, 0, u_z)), `p` (mean static pressure, Pa),
/// `p_total` (Pa) and,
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
    let arrays = flow_fields(flow, density_kg_m3, sign);
    let mut fields = flow_cell_fields(&arrays);
    let field = |name, components, values| vtu::CellField {
        name,
        components,
        values,
    };
    let nu_t: Vec<f64>;
    if let Some(model) = &solved.solver.turbulence {
        nu_t = model.mu_t().iter().map(|m| m / density_kg_m3).collect();
        for (name, f) in model.equations().iter().zip(model.fields()) {
            fields.push(field(name, 1, &f.internal));
        }
        fields.push(field("nu_t", 1, &nu_t));
    }
    vtu::write_vtu(path, &points, &cells, &fields)?;
    write_walls(&path.with_file_name(wall_file_name(path)), solved, &points)
}

/// `U` (VTK order (u_r, 0, sign u_z)), mean static `p` and `p_total` per cell of `flow`.
fn flow_fields(flow: &solver::Flow, density_kg_m3: f64, sign: f64) -> [Vec<f64>; 3] {
    let n = flow.p.internal.len();
    let mut u = Vec::with_capacity(3 * n);
    let mut p_total = Vec::with_capacity(n);
    let mut static_p = Vec::with_capacity(n);
    for i in 0..n {
        let (uz, ur) = (flow.u[Z].internal[i], flow.u[R].internal[i]);
        u.extend_from_slice(&[ur, 0.0, sign * uz]);
        static_p.push(flow.p.internal[i] - flow.static_pressure_offset_cell(density_kg_m3, i));
        p_total.push(static_p[i] + 0.5 * density_kg_m3 * (uz * uz + ur * ur));
    }
    [u, static_p, p_total]
}

/// `U`, `p` and `p_total` of [`flow_fields`]'s arrays as VTU cell fields.
fn flow_cell_fields(arrays: &[Vec<f64>; 3]) -> Vec<vtu::CellField<'_>> {
    ["U", "p", "p_total"]
        .into_iter()
        .zip(arrays)
        .zip([3, 1, 1])
        .map(|((name, values), components)| vtu::CellField {
            name,
            components,
            values,
        })
        .collect()
}

/// Writes the cell fields of one phase of a periodic solve to `path` (.vtu): `U`, `p`, `p_total`
/// as in [`write_fields`] and, in turbulent flow, `k`.
pub fn write_phase_fields(
    path: &Path,
    mesh: &geometry::Mesh,
    flow: &solver::Flow,
    density_kg_m3: f64,
) -> anyhow::Result<()> {
    let arrays = flow_fields(flow, density_kg_m3, 1.0);
    let mut fields = flow_cell_fields(&arrays);
    if let Some(k) = &flow.k {
        fields.push(vtu::CellField {
            name: "k",
            components: 1,
            values: &k.internal,
        });
    }
    vtu::write_vtu(path, &mesh.points, &mesh.cells, &fields)
}

/// `fields.vtu` -> `walls.vtu`, `fields-03.vtu` -> `walls-03.vtu`.
pub fn wall_file_name(fields_path: &Path) -> String {
    let stem = fields_path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("fields");
    format!("{}.vtu", stem.replacen("fields", "walls", 1))
}

/// Writes the wall faces as lines with their first-cell `yplus` and `port_wall` (1 port wall,
/// 0 sleeve or end plug), in the same (possibly mirrored-back) coordinates as the cell fields.
fn write_walls(path: &Path, solved: &Solved, points: &[[f64; 2]]) -> anyhow::Result<()> {
    let mesh = &solved.solver.mesh.mesh;
    let (faces, yplus) = crate::pipeline::wall_yplus(&solved.solver, &solved.solution);
    let lines: Vec<[usize; 2]> = faces.iter().map(|&f| mesh.face_points[f]).collect();
    let port = mesh.patch(geometry::PatchKind::PortWall);
    let on_port: Vec<f64> = faces
        .iter()
        .map(|f| {
            if port.is_some_and(|p| p.faces().contains(f)) {
                1.0
            } else {
                0.0
            }
        })
        .collect();
    let fields = [
        vtu::CellField {
            name: "yplus",
            components: 1,
            values: &yplus,
        },
        vtu::CellField {
            name: "port_wall",
            components: 1,
            values: &on_port,
        },
    ];
    vtu::write_boundary_vtu(path, points, &lines, &fields)
}

/// Header of the axial profile CSV.
pub const PROFILE_HEADER: &str = "z_m,area_m2,p_static_pa,p_total_pa,u_bulk_m_s";

/// Writes the axial profile of a solve: on every face plane across the whole flow, its z (m,
/// the case's axis), flow area, area-averaged static pressure, flux-weighted total pressure and
/// bulk velocity (signed along the case's +z), so friction slopes and loss coefficients can be
/// read without VTK.
pub fn write_profile(path: &Path, solved: &Solved, density_kg_m3: f64) -> anyhow::Result<()> {
    let mesh = &solved.solver.mesh;
    let z_max = mesh.mesh.points.iter().fold(0.0f64, |m, p| m.max(p[Z]));
    let mut planes = solver::report::axial_profile(mesh, &solved.solution.flow, density_kg_m3);
    // A mirrored (reverse-flow) solve is mapped back: z -> z_max - z, u_z -> -u_z.
    if solved.mirrored {
        for p in &mut planes {
            p.z_m = z_max - p.z_m;
            p.u_bulk_m_s = -p.u_bulk_m_s;
        }
        planes.reverse();
    }
    let mut text = format!("{PROFILE_HEADER}\n");
    for p in &planes {
        let row = [p.z_m, p.area_m2, p.p_static_pa, p.p_total_pa, p.u_bulk_m_s];
        anyhow::ensure!(
            row.iter().all(|v| v.is_finite()),
            "non-finite value in the axial profile at z = {} m",
            p.z_m
        );
        let cols: Vec<String> = row.iter().map(|v| format!("{v:.10e}")).collect();
        text.push_str(&cols.join(","));
        text.push('\n');
    }
    write_atomic(path, text.as_bytes())
}
