//! Mesh invariants on every outline kind: closed cells, positive volumes, exact outline cover,
//! conforming blocks (every interior edge shared by exactly two cells) and exact r-weighted metrics.

use geometry::quality::check;
use geometry::{Mesh, MeshControls, Outline, PatchKind, PortEnd, R, Z};
use proptest::prelude::*;

fn cone(angle: f64, mouth: f64) -> PortEnd {
    PortEnd::Cone {
        half_angle_deg: angle,
        mouth_diameter_m: mouth,
    }
}

fn outlines() -> Vec<(&'static str, Outline)> {
    vec![
        ("pipe", Outline::pipe(0.01, 0.1).unwrap()),
        (
            "sudden",
            Outline::port(
                0.16,
                0.022,
                0.205,
                0.0027,
                0.0027,
                PortEnd::Sudden,
                PortEnd::Sudden,
            )
            .unwrap(),
        ),
        (
            "conical",
            Outline::port(
                0.16,
                0.022,
                0.205,
                0.0027,
                0.0027,
                cone(30.0, 0.066),
                cone(30.0, 0.066),
            )
            .unwrap(),
        ),
        (
            "cone to sleeve bore",
            Outline::port(
                0.06,
                0.02,
                0.2,
                0.005,
                0.005,
                cone(45.0, 0.06),
                PortEnd::Sudden,
            )
            .unwrap(),
        ),
        (
            "stepped profile",
            Outline::profile(
                0.1,
                0.004,
                0.004,
                &[
                    [0.0, 0.02],
                    [0.01, 0.02],
                    [0.01, 0.012],
                    [0.05, 0.01],
                    [0.08, 0.01],
                    [0.1, 0.025],
                ],
            )
            .unwrap(),
        ),
    ]
}

#[test]
fn every_outline_meshes_with_all_invariants() {
    for (name, outline) in outlines() {
        let mesh = Mesh::build(&outline, &MeshControls::default()).unwrap();
        let q = check(&mesh, &outline).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(q.max_non_orthogonality_deg < 60.0, "{name}: {q:?}");
    }
}

#[test]
fn interior_edges_are_shared_by_two_cells() {
    for (name, outline) in outlines() {
        let mesh = Mesh::build(&outline, &MeshControls::default()).unwrap();
        // Euler's formula for a planar quad mesh that is a topological disc: V - E + F = 1.
        let v = mesh.points.len() as i64;
        let e = mesh.n_faces() as i64;
        let f = mesh.n_cells() as i64;
        assert_eq!(v - e + f, 1, "{name}: mesh is not a conforming disc");
        // Each quad has four faces; internal faces count twice.
        assert_eq!(
            4 * f,
            2 * mesh.n_internal() as i64 + (mesh.n_faces() - mesh.n_internal()) as i64
        );
    }
}

#[test]
fn volumes_add_up_to_the_revolved_domain() {
    // Sudden port: two reservoir gaps of radius R plus the bore of radius r: volume/rad = int r dr dz.
    let (big_r, r, l, g) = (0.08, 0.011, 0.205, 0.0027);
    let outline = Outline::port(
        2.0 * big_r,
        2.0 * r,
        l,
        g,
        g,
        PortEnd::Sudden,
        PortEnd::Sudden,
    )
    .unwrap();
    let mesh = Mesh::build(&outline, &MeshControls::default()).unwrap();
    let exact = 2.0 * g * big_r * big_r / 2.0 + l * r * r / 2.0;
    let total: f64 = mesh.cell_volume.iter().sum();
    assert!((total - exact).abs() < 1e-12 * exact, "{total} vs {exact}");
    // Sleeve area per radian = 2 g R; port wall = bore l r + two annular faces (R^2 - r^2)/2.
    let area = |k| {
        mesh.patch(k)
            .unwrap()
            .faces()
            .map(|f| mesh.face_area[f])
            .sum::<f64>()
    };
    assert!((area(PatchKind::Sleeve) - 2.0 * g * big_r).abs() < 1e-14);
    let wall = l * r + (big_r * big_r - r * r);
    assert!((area(PatchKind::PortWall) - wall).abs() < 1e-12 * wall);
    assert_eq!(area(PatchKind::Axis), 0.0);
}

/// A port in the seed body (D 160 mm, d 22 mm, L 205 mm, 2.7 mm gaps) with the given ends.
fn seed_body(inlet: PortEnd, outlet: PortEnd) -> Outline {
    Outline::port(0.16, 0.022, 0.205, 0.0027, 0.0027, inlet, outlet).unwrap()
}

#[test]
fn cone_walls_are_followed_not_stair_stepped() {
    let outline = seed_body(cone(30.0, 0.066), cone(30.0, 0.066));
    let mesh = Mesh::build(&outline, &MeshControls::default()).unwrap();
    let wall = mesh.patch(PatchKind::PortWall).unwrap();
    let slope = 30f64.to_radians().tan();
    let mut on_cone = 0;
    for f in wall.faces() {
        let n = mesh.face_normal[f];
        // A face on the inlet cone has its outward normal at 30 degrees from the radial direction.
        if (n[Z] / n[R] - slope).abs() < 1e-9 {
            on_cone += 1;
        }
    }
    assert!(
        on_cone >= MeshControls::default().min_block_cells,
        "cone faces: {on_cone}"
    );
}

#[test]
fn zero_cells_is_rejected_with_key() {
    let outline = Outline::pipe(0.01, 0.1).unwrap();
    let c = MeshControls {
        radial_cells: 0,
        ..Default::default()
    };
    let e = Mesh::build(&outline, &c).unwrap_err();
    assert!(e.to_string().starts_with("mesh.radial_cells = 0"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_ports_keep_invariants(
        d in 0.005f64..0.05, ratio in 1.5f64..8.0, l_over_d in 2.0f64..20.0,
        gap in 0.001f64..0.02, angle in 10.0f64..80.0, mouth_frac in 0.1f64..1.0,
        conical in proptest::bool::ANY, cells in 2usize..12, grading in 1.0f64..6.0,
    ) {
        let big_d = d * ratio;
        let l = d * l_over_d;
        let mouth = d + (big_d - d) * mouth_frac;
        let end = if conical { cone(angle, mouth) } else { PortEnd::Sudden };
        let Ok(outline) = Outline::port(big_d, d, l, gap, gap, end, PortEnd::Sudden) else {
            return Ok(()); // cone longer than the body: rejected upstream, tested elsewhere
        };
        let c = MeshControls { radial_cells: cells, wall_grading: grading, min_block_cells: 2, ..Default::default() };
        let mesh = Mesh::build(&outline, &c).unwrap();
        prop_assert!(check(&mesh, &outline).is_ok(), "{:?}", check(&mesh, &outline));
    }
}

/// Radial heights of the cells of the pipe mesh's first column, from the axis out.
fn first_column_heights(mesh: &Mesh) -> Vec<f64> {
    let z_min = |c: &[usize; 4]| {
        c.iter()
            .map(|&p| mesh.points[p][Z])
            .fold(f64::MAX, f64::min)
    };
    let mut cells: Vec<&[usize; 4]> = mesh.cells.iter().filter(|c| z_min(c) == 0.0).collect();
    let r_range = |c: &[usize; 4]| {
        let r = c.iter().map(|&p| mesh.points[p][R]);
        (
            r.clone().fold(f64::MAX, f64::min),
            r.fold(f64::MIN, f64::max),
        )
    };
    cells.sort_by(|a, b| r_range(a).0.total_cmp(&r_range(b).0));
    cells
        .iter()
        .map(|c| {
            let (lo, hi) = r_range(c);
            hi - lo
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn wall_cells_have_the_height_asked_for_and_grow_no_faster_than_allowed(
        log_h in -5.5f64..-1.5, growth in 1.08f64..1.4,
    ) {
        // Up to 32 mm: a hundred times the 0.31 mm core cell and more than the 5 mm radius, a
        // log-layer wall cell on a fine core at a low Reynolds number.
        let h = 10f64.powf(log_h);
        let controls = MeshControls { wall_cell_m: Some(h), max_growth: growth, ..Default::default() };
        let pipe = Outline::pipe(0.01, 0.1).unwrap();
        let mesh = Mesh::build(&pipe, &controls).unwrap();
        check(&mesh, &pipe).unwrap();
        let heights = first_column_heights(&mesh);
        let wall = *heights.last().unwrap();
        let steepest = heights
            .windows(2)
            .map(|w| w[0].max(w[1]) / w[0].min(w[1]))
            .fold(1.0, f64::max);
        prop_assert!(steepest <= growth * (1.0 + 1e-9), "growth {steepest} > {growth}");
        // The wall cell is h; coarser than the core, at most h and no cell of the row finer than
        // the core (fewer cells, graded to it), so the row holds no sliver.
        let uniform = 0.005 / controls.radial_cells as f64;
        if h <= uniform {
            prop_assert!((wall / h - 1.0).abs() < 1e-6, "wall cell {wall} vs {h}");
        } else {
            prop_assert!(wall <= h * (1.0 + 1e-6) && wall >= uniform * (1.0 - 1e-9), "wall cell {wall} vs {h} (core {uniform})");
            prop_assert!(heights.iter().all(|&d| d >= uniform * (1.0 - 1e-6)), "{heights:?} finer than {uniform}");
        }
        // Axially too: the cells on the inlet plane are h long, or as long as the growth allows.
        let inlet = mesh.patch(PatchKind::Inlet).unwrap();
        let h_z = controls.aspect_ratio * uniform;
        for f in inlet.faces() {
            let c = mesh.cells[mesh.owner[f]];
            let z = c.iter().map(|&p| mesh.points[p][Z]).fold(f64::MIN, f64::max);
            prop_assert!(
                (z / h - 1.0).abs() < 1e-6 || (h > h_z && z <= h * (1.0 + 1e-6) && z >= h_z * (1.0 - 1e-9)),
                "inlet cell {z} long vs {h}"
            );
        }
    }
}

#[test]
fn every_outline_meshes_with_all_invariants_when_graded_to_a_wall_cell() {
    for (name, outline) in outlines() {
        for h in [2e-5, 2e-4] {
            let controls = MeshControls {
                wall_cell_m: Some(h),
                ..Default::default()
            };
            let mesh = Mesh::build(&outline, &controls).unwrap();
            check(&mesh, &outline).unwrap_or_else(|e| panic!("{name}, h {h}: {e}"));
            // The bore (the thinnest radius, where the rows are graded) has wall cells h high.
            let bore = outline.r_min();
            let wall = mesh
                .patch(PatchKind::PortWall)
                .or(mesh.patch(PatchKind::Sleeve));
            let mut seen = 0;
            for f in wall.unwrap().faces() {
                let n = mesh.face_normal[f];
                if n[R].abs() < 0.999 || (mesh.face_centre[f][R] - bore).abs() > 1e-12 {
                    continue;
                }
                let c = mesh.cells[mesh.owner[f]];
                let r_lo = c
                    .iter()
                    .map(|&p| mesh.points[p][R])
                    .fold(f64::MAX, f64::min);
                assert!(
                    ((bore - r_lo) / h - 1.0).abs() < 1e-6,
                    "{name}, h {h}: wall cell {}",
                    bore - r_lo
                );
                seen += 1;
            }
            assert!(seen > 0, "{name}: no bore wall face");
        }
    }
}

/// Wall cell of the grading tests, m.
const WALL_CELL: f64 = 2e-5;

/// A seed-body port (faces 2.7 mm from the ends, 66 mm cone mouth, 22 mm bore) with an inlet cone
/// of `half_angle_deg`, meshed for the wall cell `WALL_CELL` with its invariants checked: the axial
/// lengths of the cells after the port face and of those before the cone-to-bore junction, m.
fn cells_at_face_and_junction(outline: &Outline, half_angle_deg: f64) -> (Vec<f64>, Vec<f64>) {
    let controls = MeshControls {
        wall_cell_m: Some(WALL_CELL),
        ..Default::default()
    };
    let mesh = Mesh::build(outline, &controls).unwrap();
    check(&mesh, outline).unwrap();
    let face = 0.0027;
    let junction = face + (0.033 - 0.011) / half_angle_deg.to_radians().tan();
    let (mut after, mut before) = (Vec::new(), Vec::new());
    for c in &mesh.cells {
        let z = c.iter().map(|&p| mesh.points[p][Z]);
        let lo = z.clone().fold(f64::MAX, f64::min);
        let hi = z.fold(f64::MIN, f64::max);
        if (lo - face).abs() < 1e-12 {
            after.push(hi - lo);
        }
        if (hi - junction).abs() < 1e-9 {
            before.push(hi - lo);
        }
    }
    assert!(!after.is_empty() && !before.is_empty());
    (after, before)
}

#[test]
fn columns_are_graded_to_the_wall_cell_at_port_faces_and_cone_junctions() {
    // Conical seed: the port face (a step from the sleeve to the cone mouth) and the cone-to-bore
    // junction 38.1 mm further, where the boundary layer turns, both end in cells of the wall
    // cell's length.
    let (name, outline) = outlines().swap_remove(2);
    assert_eq!(name, "conical");
    let (at_face, at_junction) = cells_at_face_and_junction(&outline, 30.0);
    for l in at_face.iter().chain(&at_junction) {
        assert!(
            (l / WALL_CELL - 1.0).abs() < 1e-6,
            "cell at the face or junction {l}"
        );
    }
}

#[test]
fn junctions_steeper_than_45_degrees_keep_their_axial_cells() {
    // A 60-degree cone: its junction with the bore is not graded to the wall cell (cells that
    // thin on the steep slope would be skewed); the port face before the cone still is.
    let outline = seed_body(cone(60.0, 0.066), PortEnd::Sudden);
    let (at_face, at_junction) = cells_at_face_and_junction(&outline, 60.0);
    for l in &at_face {
        assert!((l / WALL_CELL - 1.0).abs() < 1e-6, "after the face {l}");
    }
    for l in &at_junction {
        assert!(*l > 10.0 * WALL_CELL, "cell before the junction {l}");
    }
}
