//! Domain outlines in the (z, r) meridian plane.
//!
//! An [`Outline`] is the top wall of the domain as a polyline from the inlet plane (z = 0) to the
//! outlet plane (z = z_max), with the patch each segment belongs to. The rest of the boundary is
//! implied: the inlet plane `z = 0`, the outlet plane `z = z_max` and the axis `r = 0`. The polyline
//! must be monotone in z (vertical segments, i.e. port faces and steps, are allowed), lie strictly
//! above the axis and not cross itself; the constructors check this and name the key at fault.

use crate::error::GeometryError;
use crate::mesh::PatchKind;

/// How a port bore ends at one of its faces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PortEnd {
    /// Square-edged: the bore meets the flat port face at a right angle.
    Sudden,
    /// A cone inside the port body from the bore diameter out to `mouth_diameter_m`.
    Cone {
        /// Half angle of the cone to the axis, degrees, in (0, 90).
        half_angle_deg: f64,
        /// Diameter at the port face, m, in (d, D].
        mouth_diameter_m: f64,
    },
}

/// The top wall of an axisymmetric domain and the patch of each of its segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// Vertices (z, r) in m, from (0, r_in) to (z_max, r_out).
    pub top: Vec<[f64; 2]>,
    /// Patch of segment `i` (from `top[i]` to `top[i + 1]`).
    pub top_patch: Vec<PatchKind>,
    /// Axial extent [z_start, z_end] of the port body in m, when there is one.
    pub port_z: Option<[f64; 2]>,
}

/// Lengths of an outline, m: from a micrometre (a shorter gap cannot be meshed against
/// coordinates of metres at f64 resolution) to a kilometre (no absorber comes near).
pub const LENGTH_RANGE_M: [f64; 2] = [1e-6, 1e3];

fn positive(key: &str, value: f64) -> Result<f64, GeometryError> {
    let [lo, hi] = LENGTH_RANGE_M;
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(GeometryError::range(
            key,
            value,
            &format!("must be a length in [{lo:e}, {hi:e}] m"),
        ))
    }
}

impl Outline {
    /// Axial length of the domain, m.
    pub fn z_max(&self) -> f64 {
        self.top.last().map_or(0.0, |p| p[0])
    }

    /// The same domain seen from the other end (z -> z_max - z): flow in the reverse direction.
    pub fn mirrored(&self) -> Outline {
        let z_max = self.z_max();
        let top: Vec<[f64; 2]> = self
            .top
            .iter()
            .rev()
            .map(|p| [z_max - p[0], p[1]])
            .collect();
        let top_patch = self.top_patch.iter().rev().copied().collect();
        let port_z = self.port_z.map(|[a, b]| [z_max - b, z_max - a]);
        Outline {
            top,
            top_patch,
            port_z,
        }
    }

    /// The length of bore (radius `r_min`) with the fluid inertia of the whole port body,
    /// `L_eq = int A_bore / A(z) dz = sum_segments r_min^2 dz / (r_a r_b)` over the wall segments
    /// inside the port body (exact for straight cones; steps add nothing). For a straight bore it
    /// is the port length; cones make it shorter. m; `None` without a port body.
    pub fn bore_equivalent_length(&self) -> Option<f64> {
        let [z0, z1] = self.port_z?;
        let r_min = self.r_min();
        let mut l = 0.0;
        for s in self.top.windows(2) {
            let (a, b) = (s[0], s[1]);
            if a[0] >= z0 && b[0] <= z1 && b[0] > a[0] {
                l += r_min * r_min * (b[0] - a[0]) / (a[1] * b[1]);
            }
        }
        Some(l)
    }

    /// Smallest wall radius, m (the port bore for a port).
    pub fn r_min(&self) -> f64 {
        self.top.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min)
    }

    /// A straight pipe of `diameter` and `length` (m); its wall is the `PortWall` patch.
    pub fn pipe(diameter_m: f64, length_m: f64) -> Result<Self, GeometryError> {
        let d = positive("geometry.diameter", diameter_m)?;
        let l = positive("geometry.length", length_m)?;
        Self::from_polyline(
            vec![[0.0, d / 2.0], [l, d / 2.0]],
            vec![PatchKind::PortWall],
            Some([0.0, l]),
            "geometry",
        )
    }

    /// A duct whose wall is the polyline `top` of (z, r) points from z = 0 to its end (all one
    /// `PortWall` patch): pipes with steps, expansions, contractions and cones for validation.
    pub fn duct(top: Vec<[f64; 2]>) -> Result<Self, GeometryError> {
        if top.len() < 2 || top[0][0] != 0.0 {
            return Err(GeometryError::range(
                "geometry.wall",
                format!("{top:?}"),
                "needs >= 2 points, the first at z = 0",
            ));
        }
        for (i, p) in top.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite() && p[1] > 0.0) {
                return Err(GeometryError::range(
                    &format!("geometry.wall[{i}]"),
                    format!("{p:?}"),
                    "r must be > 0",
                ));
            }
        }
        let top = drop_repeats(top);
        let z_max = top[top.len() - 1][0];
        positive("geometry.wall (duct length, last z)", z_max)?;
        let patches = vec![PatchKind::PortWall; top.len() - 1];
        Self::from_polyline(top, patches, Some([0.0, z_max]), "geometry.wall")
    }

    /// A port of bore `port_diameter` and body length `port_length` between two reservoir gaps of a
    /// sleeve of bore `reservoir_diameter` (all m); each end is sudden or conical.
    pub fn port(
        reservoir_diameter_m: f64,
        port_diameter_m: f64,
        port_length_m: f64,
        upstream_length_m: f64,
        downstream_length_m: f64,
        inlet: PortEnd,
        outlet: PortEnd,
    ) -> Result<Self, GeometryError> {
        let big_d = positive("geometry.reservoir_diameter", reservoir_diameter_m)?;
        let d = positive("geometry.port_diameter", port_diameter_m)?;
        let l = positive("geometry.port_length", port_length_m)?;
        let up = positive("geometry.upstream_length", upstream_length_m)?;
        let down = positive("geometry.downstream_length", downstream_length_m)?;
        if d >= big_d {
            return Err(GeometryError::range(
                "geometry.port_diameter",
                d,
                &format!("must be < geometry.reservoir_diameter = {big_d} m"),
            ));
        }
        let (r_in, l_in) = cone_extent("geometry.inlet", inlet, d, big_d)?;
        let (r_out, l_out) = cone_extent("geometry.outlet", outlet, d, big_d)?;
        if l_in + l_out > l * (1.0 + 1e-12) {
            return Err(GeometryError::range(
                "geometry.port_length",
                l,
                &format!(
                    "must be >= the cone lengths inlet {l_in:.6} m + outlet {l_out:.6} m = {:.6} m \
                     (the cones lie inside the port body)",
                    l_in + l_out
                ),
            ));
        }
        let big_r = big_d / 2.0;
        let (z0, z1) = (up, up + l);
        let wall = vec![
            [z0, r_in],
            [z0 + l_in, d / 2.0],
            [z1 - l_out, d / 2.0],
            [z1, r_out],
        ];
        Self::with_reservoirs(big_r, up, down, wall, "geometry")
    }

    /// A user-drawn port wall `wall` of (z, r) points in m, z measured from the upstream port face,
    /// between reservoir gaps of a sleeve of bore `reservoir_diameter`.
    pub fn profile(
        reservoir_diameter_m: f64,
        upstream_length_m: f64,
        downstream_length_m: f64,
        wall: &[[f64; 2]],
    ) -> Result<Self, GeometryError> {
        let big_d = positive("geometry.reservoir_diameter", reservoir_diameter_m)?;
        let up = positive("geometry.upstream_length", upstream_length_m)?;
        let down = positive("geometry.downstream_length", downstream_length_m)?;
        if wall.len() < 2 {
            return Err(GeometryError::range(
                "geometry.wall",
                format!("{} points", wall.len()),
                "needs at least 2 (z, r) points",
            ));
        }
        for (i, p) in wall.iter().enumerate() {
            let reject = |allowed: &str| {
                GeometryError::range(
                    &format!("geometry.wall[{i}]"),
                    format!("[{}, {}]", p[0], p[1]),
                    allowed,
                )
            };
            if !p[0].is_finite() {
                return Err(reject("z must be a finite axial position in m"));
            }
            if !p[1].is_finite() || p[1] <= 0.0 || p[1] > big_d / 2.0 {
                return Err(reject(&format!(
                    "r must lie in (0, reservoir_diameter/2 = {}] m",
                    big_d / 2.0
                )));
            }
        }
        if wall[0][0] != 0.0 {
            return Err(GeometryError::range(
                "geometry.wall[0]",
                format!("[{}, {}]", wall[0][0], wall[0][1]),
                "the first point must have z = 0 (the upstream port face)",
            ));
        }
        let port_len = wall[wall.len() - 1][0];
        positive("geometry.wall (port length, last z)", port_len)?;
        // Checked in the user's coordinates first, so that a message quotes the points and the
        // segment numbers (segment i runs from wall[i] to wall[i + 1]; a repeated point is dropped
        // first, as in the closed outline) as the case file has them; the closed outline is
        // checked again below.
        check_polyline(&drop_repeats(wall.to_vec()), "geometry.wall")?;
        let shifted: Vec<[f64; 2]> = wall.iter().map(|p| [p[0] + up, p[1]]).collect();
        Self::with_reservoirs(big_d / 2.0, up, down, shifted, "geometry.wall")
    }

    /// Closes a port wall (already shifted to domain z) with the two reservoir gaps and port faces.
    fn with_reservoirs(
        big_r: f64,
        up: f64,
        down: f64,
        wall: Vec<[f64; 2]>,
        key: &str,
    ) -> Result<Self, GeometryError> {
        let z1 = wall[wall.len() - 1][0];
        let z_port = [wall[0][0], z1];
        let mut top = vec![[0.0, big_r], [up, big_r]];
        top.extend(wall);
        top.push([z1, big_r]);
        top.push([z1 + down, big_r]);
        let top = drop_repeats(top);
        let top_patch = top
            .windows(2)
            .map(|s| {
                let on_sleeve = s[0][1] == big_r && s[1][1] == big_r;
                let in_gap = s[1][0] <= z_port[0] || s[0][0] >= z_port[1];
                if on_sleeve && in_gap {
                    PatchKind::Sleeve
                } else {
                    PatchKind::PortWall
                }
            })
            .collect();
        Self::from_polyline(top, top_patch, Some(z_port), key)
    }

    fn from_polyline(
        top: Vec<[f64; 2]>,
        top_patch: Vec<PatchKind>,
        port_z: Option<[f64; 2]>,
        key: &str,
    ) -> Result<Self, GeometryError> {
        check_polyline(&top, key)?;
        Ok(Outline {
            top,
            top_patch,
            port_z,
        })
    }
}

/// Mouth radius and axial length of one port end (m); a sudden end has zero cone length.
fn cone_extent(key: &str, end: PortEnd, d: f64, big_d: f64) -> Result<(f64, f64), GeometryError> {
    match end {
        PortEnd::Sudden => Ok((d / 2.0, 0.0)),
        PortEnd::Cone {
            half_angle_deg,
            mouth_diameter_m,
        } => {
            if !(half_angle_deg.is_finite() && half_angle_deg > 0.0 && half_angle_deg < 90.0) {
                return Err(GeometryError::range(
                    &format!("{key}.cone_half_angle_deg"),
                    half_angle_deg,
                    "must lie in (0, 90) degrees",
                ));
            }
            if !(mouth_diameter_m.is_finite() && mouth_diameter_m > d && mouth_diameter_m <= big_d)
            {
                return Err(GeometryError::range(
                    &format!("{key}.mouth_diameter"),
                    mouth_diameter_m,
                    &format!("must lie in (port_diameter = {d}, reservoir_diameter = {big_d}] m"),
                ));
            }
            let rise = (mouth_diameter_m - d) / 2.0;
            Ok((
                mouth_diameter_m / 2.0,
                rise / half_angle_deg.to_radians().tan(),
            ))
        }
    }
}

/// Removes consecutive duplicate vertices (zero-length segments).
fn drop_repeats(points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for p in points {
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    out
}

/// Checks that the top polyline lies above the axis, never crosses itself and runs forward in z.
fn check_polyline(top: &[[f64; 2]], key: &str) -> Result<(), GeometryError> {
    let n = top.len() - 1;
    for i in 0..n {
        for j in i + 2..n {
            if segments_intersect(top[i], top[i + 1], top[j], top[j + 1]) {
                return Err(GeometryError::BadProfile {
                    key: key.to_string(),
                    reason: format!(
                        "self-intersecting: segment {i} ({:?} -> {:?}) crosses segment {j} ({:?} -> {:?})",
                        top[i], top[i + 1], top[j], top[j + 1]
                    ),
                });
            }
        }
        if i + 1 < n && collinear_overlap(top[i], top[i + 1], top[i + 2]) {
            return Err(GeometryError::BadProfile {
                key: key.to_string(),
                reason: format!(
                    "self-intersecting: segments {i} and {} fold back over each other at {:?}",
                    i + 1,
                    top[i + 1]
                ),
            });
        }
    }
    for (i, s) in top.windows(2).enumerate() {
        if s[1][0] < s[0][0] {
            return Err(GeometryError::BadProfile {
                key: key.to_string(),
                reason: format!(
                    "runs backwards in z at segment {i} ({:?} -> {:?}); the wall must be monotone in z \
                     (vertical steps are allowed)",
                    s[0], s[1]
                ),
            });
        }
    }
    Ok(())
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Proper or touching intersection of segments p1-p2 and q1-q2.
fn segments_intersect(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let d1 = cross(q1, q2, p1);
    let d2 = cross(q1, q2, p2);
    let d3 = cross(p1, p2, q1);
    let d4 = cross(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: [f64; 2], b: [f64; 2], p: [f64; 2]| {
        cross(a, b, p) == 0.0
            && p[0] >= a[0].min(b[0])
            && p[0] <= a[0].max(b[0])
            && p[1] >= a[1].min(b[1])
            && p[1] <= a[1].max(b[1])
    };
    on(q1, q2, p1) || on(q1, q2, p2) || on(p1, p2, q1) || on(p1, p2, q2)
}

/// Consecutive segments a-b and b-c that are collinear and point back over each other.
fn collinear_overlap(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let u = [b[0] - a[0], b[1] - a[1]];
    let v = [c[0] - b[0], c[1] - b[1]];
    cross(a, b, c).abs() <= 1e-14 * (u[0].hypot(u[1]) * v[0].hypot(v[1]))
        && u[0] * v[0] + u[1] * v[1] < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The seed sudden port (cases/seed-sudden.toml).
    fn seed_sudden() -> Outline {
        Outline::port(
            0.16,
            0.022,
            0.205,
            0.0027,
            0.0027,
            PortEnd::Sudden,
            PortEnd::Sudden,
        )
        .unwrap()
    }

    fn seed_cone() -> PortEnd {
        PortEnd::Cone {
            half_angle_deg: 30.0,
            mouth_diameter_m: 0.066,
        }
    }

    #[test]
    fn sudden_port_outline_has_faces_and_sleeves() {
        let o = seed_sudden();
        assert_eq!(o.top.len(), 6);
        use PatchKind::*;
        assert_eq!(
            o.top_patch,
            vec![Sleeve, PortWall, PortWall, PortWall, Sleeve]
        );
        assert!((o.z_max() - (0.205 + 0.0054)).abs() < 1e-15);
    }

    #[test]
    fn equivalent_bore_length_of_cones_follows_from_the_area_integral() {
        let sudden = seed_sudden();
        assert!((sudden.bore_equivalent_length().unwrap() - 0.205).abs() < 1e-15);
        // A cone from r_b to r_m over L_c: int r_b^2 / r(z)^2 dz = L_c r_b / r_m (here 11/33).
        let o =
            Outline::port(0.16, 0.022, 0.205, 0.0027, 0.0027, seed_cone(), seed_cone()).unwrap();
        let lc = 0.022 / 30f64.to_radians().tan();
        let expected = (0.205 - 2.0 * lc) + 2.0 * lc * 11.0 / 33.0;
        assert!((o.bore_equivalent_length().unwrap() - expected).abs() < 1e-12);
    }

    #[test]
    fn cone_length_follows_from_angle_and_mouth() {
        let o =
            Outline::port(0.16, 0.022, 0.205, 0.0027, 0.0027, seed_cone(), seed_cone()).unwrap();
        // rise (66 - 22)/2 = 22 mm over tan(30 deg): 38.105 mm.
        let lc = o.top[3][0] - o.top[2][0];
        assert!((lc - 0.022 / 30f64.to_radians().tan()).abs() < 1e-12);
    }

    #[test]
    fn cones_longer_than_the_body_are_rejected() {
        let e =
            Outline::port(0.16, 0.022, 0.05, 0.0027, 0.0027, seed_cone(), seed_cone()).unwrap_err();
        assert!(e.to_string().contains("geometry.port_length"), "{e}");
    }

    #[test]
    fn self_intersecting_profile_is_rejected() {
        let wall = [
            [0.0, 0.02],
            [0.06, 0.01],
            [0.04, 0.005],
            [0.05, 0.03],
            [0.1, 0.01],
        ];
        let e = Outline::profile(0.16, 0.003, 0.003, &wall).unwrap_err();
        // Segment 0 (wall[0] -> wall[1]) passes r = 0.0133 m at z = 0.04 m and 0.0117 m at
        // z = 0.05 m; segment 2 runs from r = 0.005 to 0.03 m between them, so they cross. The
        // points are quoted in the case file's coordinates (not shifted by the upstream gap).
        assert!(
            e.to_string().contains(
                "self-intersecting: segment 0 ([0.0, 0.02] -> [0.06, 0.01]) crosses segment 2 \
                 ([0.04, 0.005] -> [0.05, 0.03])"
            ),
            "{e}"
        );
    }

    #[test]
    fn a_repeated_profile_point_is_dropped_not_refused() {
        let wall = [[0.0, 0.02], [0.05, 0.01], [0.05, 0.01], [0.1, 0.02]];
        let o = Outline::profile(0.16, 0.003, 0.003, &wall).unwrap();
        let once = Outline::profile(0.16, 0.003, 0.003, &[wall[0], wall[1], wall[3]]).unwrap();
        assert_eq!(o.top, once.top);
    }

    #[test]
    fn profile_errors_quote_the_case_files_points() {
        let backwards = [[0.0, 0.02], [0.06, 0.01], [0.05, 0.01]];
        let e = Outline::profile(0.16, 0.003, 0.003, &backwards).unwrap_err();
        assert!(
            e.to_string()
                .contains("runs backwards in z at segment 1 ([0.06, 0.01] -> [0.05, 0.01])"),
            "{e}"
        );
        let nan_z = [[0.0, 0.02], [f64::NAN, 0.01], [0.1, 0.02]];
        let e = Outline::profile(0.16, 0.003, 0.003, &nan_z).unwrap_err();
        assert!(
            e.to_string().contains("geometry.wall[1] = [NaN, 0.01]")
                && e.to_string().contains("z must be a finite"),
            "{e}"
        );
    }

    #[test]
    fn mirroring_twice_is_identity_and_swaps_the_ends() {
        let o = Outline::port(
            0.16,
            0.022,
            0.205,
            0.002,
            0.004,
            seed_cone(),
            PortEnd::Sudden,
        )
        .unwrap();
        let m = o.mirrored();
        assert_eq!(m.top[0], [0.0, 0.08]);
        assert!(
            (m.top[1][0] - 0.004).abs() < 1e-15,
            "downstream gap now upstream"
        );
        let back = m.mirrored();
        for (a, b) in back.top.iter().zip(&o.top) {
            assert!((a[0] - b[0]).abs() < 1e-15 && a[1] == b[1]);
        }
        assert_eq!(back.top_patch, o.top_patch);
    }

    #[test]
    fn port_diameter_must_be_below_reservoir() {
        let e = Outline::port(
            0.02,
            0.022,
            0.2,
            0.003,
            0.003,
            PortEnd::Sudden,
            PortEnd::Sudden,
        )
        .unwrap_err();
        assert!(
            e.to_string().starts_with("geometry.port_diameter = 0.022"),
            "{e}"
        );
    }
}
