//! Integrals a user reads off a solution: plane pressures, pressure drops, wall forces, damping.
//!
//! Plane pressures are mean static pressures: in turbulent flow the solved `p` holds the
//! isotropic Reynolds stress `2/3 rho k` as well, which is subtracted. On walls k vanishes, so wall
//! forces use `p` as solved.
//!
//! All totals are over the full circle (a factor `2 pi` on the per-radian sums). Static pressure
//! on a plane is area-averaged; total pressure `p + rho |u|^2 / 2` is weighted by the *signed* face
//! mass flux, `sum phi_f p0_f / sum phi_f`: the mechanical-energy flux through the plane per unit
//! mass flow, so a plane with backflow (the jet leaving a diffuser) counts the returning fluid with
//! its sign, as an energy balance must (and as OpenFOAM's `weightedAverage` with `weightField phi`
//! does). Weighting by `|phi|` would count backflow as outflow. The
//! force on a wall patch is what the fluid exerts on it: pressure `p_f S_f` (S out of the fluid)
//! plus the viscous traction, taken from the wall-normal gradient of the tangential velocity
//! (the normal viscous stress vanishes at a no-slip wall by continuity).

use crate::flow::Flow;
use crate::fvmesh::FvMesh;
use geometry::{PatchKind, R, Z};
use std::f64::consts::PI;

/// `sum w_f q_f / sum w_f` over the faces of `kind`, with `q` and `w` given per face and boundary
/// index (`f`, `f - n_internal`); `None` without the patch.
fn patch_mean(
    mesh: &FvMesh,
    kind: PatchKind,
    q: impl Fn(usize, usize) -> f64,
    w: impl Fn(usize) -> f64,
) -> Option<f64> {
    let patch = mesh.mesh.patch(kind)?;
    let ni = mesh.n_internal();
    let (sum, weight) = patch
        .faces()
        .fold((0.0, 0.0), |(s, t), f| (s + w(f) * q(f, f - ni), t + w(f)));
    Some(sum / weight)
}

/// Area-averaged mean static pressure on the faces of `kind`, Pa (turbulent: `p - 2/3 rho k`).
pub fn area_averaged_pressure(
    mesh: &FvMesh,
    flow: &Flow,
    rho: f64,
    kind: PatchKind,
) -> Option<f64> {
    let q = |_f: usize, b: usize| flow.p.boundary[b] - flow.static_pressure_offset(rho, b);
    patch_mean(mesh, kind, q, |f| mesh.mesh.face_area[f])
}

/// Total pressure `p + rho |u|^2 / 2` on the faces of `kind` weighted by the signed mass flux, Pa.
pub fn flux_weighted_total_pressure(
    mesh: &FvMesh,
    flow: &Flow,
    rho: f64,
    kind: PatchKind,
) -> Option<f64> {
    let q = |_f: usize, b: usize| {
        let (uz, ur) = (flow.u[Z].boundary[b], flow.u[R].boundary[b]);
        flow.p.boundary[b] - flow.static_pressure_offset(rho, b) + 0.5 * rho * (uz * uz + ur * ur)
    };
    patch_mean(mesh, kind, q, |f| flow.phi[f])
}

/// Axial force of the fluid on the faces of `kind` over the full circle, N: (pressure, viscous).
///
/// `mu_face` is the effective viscosity on each face (a wall function's `mu_w` on walls).
pub fn wall_force_z(mesh: &FvMesh, flow: &Flow, mu_face: &[f64], kind: PatchKind) -> (f64, f64) {
    match mesh.mesh.patch(kind) {
        Some(patch) => wall_force_z_of(mesh, flow, mu_face, patch.faces()),
        None => (0.0, 0.0),
    }
}

/// Axial force of the fluid on the wall `faces` (boundary faces of no-slip walls) over the full
/// circle, N: (pressure, viscous), as [`wall_force_z`] sums it over a whole patch.
pub fn wall_force_z_of(
    mesh: &FvMesh,
    flow: &Flow,
    mu_face: &[f64],
    faces: impl IntoIterator<Item = usize>,
) -> (f64, f64) {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    let (mut fp, mut fv) = (0.0, 0.0);
    for f in faces {
        let b = f - ni;
        let o = g.owner[f];
        let s = g.face_area_vector[f];
        let n = g.face_normal[f];
        fp += flow.p.boundary[b] * s[Z];
        let du = [
            flow.u[Z].internal[o] - flow.u[Z].boundary[b],
            flow.u[R].internal[o] - flow.u[R].boundary[b],
        ];
        let dn = du[Z] * n[Z] + du[R] * n[R];
        let tangential_z = du[Z] - dn * n[Z];
        fv += mu_face[f] * mesh.diffusion_factor[f] * tangential_z;
    }
    (2.0 * PI * fp, 2.0 * PI * fv)
}

/// Mass flow rate through the faces of `kind` over the full circle, kg/s (positive out).
pub fn mass_flow(mesh: &FvMesh, flow: &Flow, kind: PatchKind) -> f64 {
    mesh.mesh.patch(kind).map_or(0.0, |p| {
        2.0 * PI * p.faces().map(|f| flow.phi[f]).sum::<f64>()
    })
}

/// Largest cell mass imbalance of the final fluxes, relative to the inlet mass flow.
pub fn max_mass_imbalance(mesh: &FvMesh, flow: &Flow) -> f64 {
    let net = crate::pressure::net_outflow(mesh, &flow.phi);
    let inlet = mass_flow(mesh, flow, PatchKind::Inlet).abs() / (2.0 * PI);
    net.iter().fold(0.0, |m: f64, v| m.max(v.abs())) / inlet.max(1e-300)
}

/// Axial momentum flux `sum_f phi_f u_z,f` out through the faces of `kind`, full circle, N.
pub fn momentum_flux_z(mesh: &FvMesh, flow: &Flow, kind: PatchKind) -> f64 {
    let ni = mesh.n_internal();
    mesh.mesh.patch(kind).map_or(0.0, |p| {
        2.0 * PI
            * p.faces()
                .map(|f| flow.phi[f] * flow.u[Z].boundary[f - ni])
                .sum::<f64>()
    })
}

/// Axial pressure force `sum_f p_f S_f,z` of the faces of `kind` on the fluid inside, full circle, N.
pub fn plane_pressure_force_z(mesh: &FvMesh, flow: &Flow, kind: PatchKind) -> f64 {
    let ni = mesh.n_internal();
    let g = &mesh.mesh;
    g.patch(kind).map_or(0.0, |p| {
        -2.0 * PI
            * p.faces()
                .map(|f| flow.p.boundary[f - ni] * g.face_area_vector[f][Z])
                .sum::<f64>()
    })
}

/// The internal axial faces (|n_z| = 1) of the face plane `z = const` nearest `z_m`, with the
/// plane's z (m); `None` without axial internal faces.
fn plane_faces(mesh: &FvMesh, z_m: f64) -> Option<(f64, Vec<usize>)> {
    let g = &mesh.mesh;
    let axial = |f: usize| (g.face_normal[f][Z].abs() - 1.0).abs() < 1e-12;
    let ni = mesh.n_internal();
    let z_plane = (0..ni)
        .filter(|&f| axial(f))
        .map(|f| g.face_centre[f][Z])
        .min_by(|a, b| (a - z_m).abs().total_cmp(&(b - z_m).abs()))?;
    let faces = (0..ni)
        .filter(|&f| axial(f) && g.face_centre[f][Z] == z_plane)
        .collect();
    Some((z_plane, faces))
}

/// Mean static pressure `p - 2/3 rho k` interpolated to internal face `f`, Pa.
fn face_static_pressure(mesh: &FvMesh, flow: &Flow, rho: f64, f: usize) -> f64 {
    let (o, n) = (mesh.mesh.owner[f], mesh.mesh.neighbour[f]);
    mesh.interpolate(
        f,
        flow.p.internal[o] - flow.static_pressure_offset_cell(rho, o),
        flow.p.internal[n] - flow.static_pressure_offset_cell(rho, n),
    )
}

/// Total pressure on the internal face plane `z = const` nearest `z_m` weighted by the signed
/// axial mass flux, Pa, with that plane's z (m). Only planes of axial faces qualify (|n_z| = 1).
pub fn plane_total_pressure(mesh: &FvMesh, flow: &Flow, rho: f64, z_m: f64) -> Option<(f64, f64)> {
    let g = &mesh.mesh;
    let (z_plane, faces) = plane_faces(mesh, z_m)?;
    let (mut pm, mut m) = (0.0, 0.0);
    for f in faces {
        let (o, n) = (g.owner[f], g.neighbour[f]);
        let uz = mesh.interpolate(f, flow.u[Z].internal[o], flow.u[Z].internal[n]);
        let ur = mesh.interpolate(f, flow.u[R].internal[o], flow.u[R].internal[n]);
        let p = face_static_pressure(mesh, flow, rho, f);
        let w = flow.phi[f] * g.face_normal[f][Z].signum();
        pm += (p + 0.5 * rho * (uz * uz + ur * ur)) * w;
        m += w;
    }
    (m > 0.0).then(|| (z_plane, pm / m))
}

/// Area-averaged mean static pressure on the internal face plane `z = const` nearest `z_m`, Pa,
/// with that plane's z (m). Only planes of axial faces qualify (|n_z| = 1).
pub fn plane_static_pressure(mesh: &FvMesh, flow: &Flow, rho: f64, z_m: f64) -> Option<(f64, f64)> {
    let (z_plane, faces) = plane_faces(mesh, z_m)?;
    let (mut pa, mut a) = (0.0, 0.0);
    for f in faces {
        pa += face_static_pressure(mesh, flow, rho, f) * mesh.mesh.face_area[f];
        a += mesh.mesh.face_area[f];
    }
    (a > 0.0).then(|| (z_plane, pa / a))
}

/// Area-weighted statistics of a wall-face quantity over the faces of `kind`: (min, max, mean).
pub fn wall_statistics(
    mesh: &FvMesh,
    faces: &[usize],
    values: &[f64],
    kind: PatchKind,
) -> Option<[f64; 3]> {
    let patch = mesh.mesh.patch(kind)?;
    let (mut lo, mut hi, mut sum, mut area) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0);
    for (&f, &v) in faces.iter().zip(values) {
        if patch.faces().contains(&f) {
            let a = mesh.mesh.face_area[f];
            lo = lo.min(v);
            hi = hi.max(v);
            sum += v * a;
            area += a;
        }
    }
    (area > 0.0).then(|| [lo, hi, sum / area])
}

/// Axial positions (m) of the planes of axial internal faces, sorted and distinct.
pub fn axial_face_planes(mesh: &FvMesh) -> Vec<f64> {
    let g = &mesh.mesh;
    let mut z: Vec<f64> = (0..mesh.n_internal())
        .filter(|&f| (g.face_normal[f][Z].abs() - 1.0).abs() < 1e-12)
        .map(|f| g.face_centre[f][Z])
        .collect();
    z.sort_by(f64::total_cmp);
    z.dedup();
    z
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boundary::Condition;
    use crate::field::Field;
    use geometry::{Mesh, MeshControls, Outline};

    /// An outlet plane where the outer annulus leaves with total pressure `A` and the core comes
    /// back in with `B`: the plane's total pressure must be the energy flux over the net mass flux,
    /// `(m_out A - m_back B) / (m_out - m_back)` (weighting by |phi| would give a different number).
    #[test]
    fn total_pressure_of_a_plane_with_backflow_is_its_energy_flux_per_net_mass_flux() {
        let o = Outline::pipe(0.02, 0.05).unwrap();
        let mesh = FvMesh::new(Mesh::build(&o, &MeshControls::default()).unwrap());
        let g = &mesh.mesh;
        let ni = mesh.n_internal();
        let nb = g.n_faces() - ni;
        let rho = 1000.0;
        let field = |v: f64| Field::new(&mesh, v, vec![Condition::ZeroGradient; nb]);
        let mut flow = Flow {
            u: [field(0.0), field(0.0)],
            p: field(0.0),
            phi: vec![0.0; g.n_faces()],
            k: None,
        };
        let (p0_out, p0_back) = (5000.0, 1000.0);
        let (mut m_out, mut m_back) = (0.0, 0.0);
        let outlet = g.patch(PatchKind::Outlet).unwrap();
        for f in outlet.faces() {
            let b = f - ni;
            let backflow = g.face_centre[f][R] < 0.005;
            let (uz, p0) = if backflow {
                (-0.5, p0_back)
            } else {
                (2.0, p0_out)
            };
            flow.u[Z].boundary[b] = uz;
            flow.p.boundary[b] = p0 - 0.5 * rho * uz * uz;
            flow.phi[f] = rho * uz * g.face_area_vector[f][Z];
            if backflow {
                m_back -= flow.phi[f];
            } else {
                m_out += flow.phi[f];
            }
        }
        assert!(m_back > 0.05 * m_out, "the test plane needs real backflow");
        let expected = (m_out * p0_out - m_back * p0_back) / (m_out - m_back);
        let got = flux_weighted_total_pressure(&mesh, &flow, rho, PatchKind::Outlet).unwrap();
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{got} vs {expected}"
        );
    }
}

/// The lowest mean static pressure of any cell relative to the volume mean of the domain, Pa,
/// and the cell's centre `[z, r]`: with the fluid's mean (charge) pressure it is the lowest
/// absolute pressure of the mean flow. In turbulent flow the static pressure is `p - 2/3 rho k`.
pub fn lowest_pressure_below_mean(mesh: &FvMesh, flow: &Flow, rho: f64) -> (f64, [f64; 2]) {
    let g = &mesh.mesh;
    let p_static = |c: usize| {
        flow.p.internal[c]
            - flow
                .k
                .as_ref()
                .map_or(0.0, |k| 2.0 / 3.0 * rho * k.internal[c])
    };
    let (mut pv, mut v) = (0.0, 0.0);
    let mut lowest = (f64::INFINITY, 0);
    for c in 0..g.n_cells() {
        let p = p_static(c);
        pv += p * g.cell_volume[c];
        v += g.cell_volume[c];
        if p < lowest.0 {
            lowest = (p, c);
        }
    }
    (lowest.0 - pv / v, g.cell_centre[lowest.1])
}

/// One axial face plane of [`axial_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePlane {
    /// Axial position, m.
    pub z_m: f64,
    /// Flow area of the plane (full circle), m^2.
    pub area_m2: f64,
    /// Area-averaged mean static pressure, Pa.
    pub p_static_pa: f64,
    /// Total pressure weighted by the signed axial mass flux, Pa.
    pub p_total_pa: f64,
    /// Bulk axial velocity `m_dot / (rho A)`, m/s.
    pub u_bulk_m_s: f64,
}

/// The cross-section averages on every internal face plane `z = const` that carries the whole
/// mass flow (planes that cross the flow only in part are left out), in ascending z.
pub fn axial_profile(mesh: &FvMesh, flow: &Flow, rho: f64) -> Vec<ProfilePlane> {
    let g = &mesh.mesh;
    let ni = mesh.n_internal();
    let mut planes: std::collections::BTreeMap<i64, Vec<usize>> = Default::default();
    for f in (0..ni).filter(|&f| (g.face_normal[f][Z].abs() - 1.0).abs() < 1e-12) {
        // Faces of one plane share their z to rounding; 1 nm bins keep planes apart.
        planes
            .entry((g.face_centre[f][Z] * 1e9).round() as i64)
            .or_default()
            .push(f);
    }
    let total = mass_flow(mesh, flow, PatchKind::Inlet).abs() / (2.0 * PI);
    planes
        .values()
        .filter_map(|faces| {
            let (mut a, mut pa, mut m, mut pm) = (0.0, 0.0, 0.0, 0.0);
            for &f in faces {
                let (o, n) = (g.owner[f], g.neighbour[f]);
                let uz = mesh.interpolate(f, flow.u[Z].internal[o], flow.u[Z].internal[n]);
                let ur = mesh.interpolate(f, flow.u[R].internal[o], flow.u[R].internal[n]);
                let p = face_static_pressure(mesh, flow, rho, f);
                let w = flow.phi[f] * g.face_normal[f][Z].signum();
                a += g.face_area[f];
                pa += p * g.face_area[f];
                m += w;
                pm += (p + 0.5 * rho * (uz * uz + ur * ur)) * w;
            }
            // A plane that misses part of the cross-section carries less than the whole flow.
            let whole = total == 0.0 || (m.abs() / total - 1.0).abs() < 1e-6;
            (whole && a > 0.0 && m != 0.0).then(|| ProfilePlane {
                z_m: g.face_centre[faces[0]][Z],
                area_m2: 2.0 * PI * a,
                p_static_pa: pa / a,
                p_total_pa: pm / m,
                u_bulk_m_s: m / (rho * a),
            })
        })
        .collect()
}
