//! `portdamp verify` as a user meets it: on developed laminar pipe flow, whose pressure drop is
//! Hagen-Poiseuille's `32 mu U L / d^2` on any mesh in the limit, the command finds second-order
//! convergence, an extrapolation closer to the exact value than the finest mesh, and a GCI that
//! bounds the finest mesh's true error; bad input exits 2 naming the key.

mod common;

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

fn scratch(tag: &str) -> PathBuf {
    common::scratch("verify", tag)
}

const D: f64 = 0.01;
const L: f64 = 0.06;
const MU: f64 = 1.0e-3;
const U: f64 = 0.01;

fn pipe(mesh: &str) -> String {
    format!(
        "name = \"developed-pipe\"\n[fluid]\ndensity = 1000.0\nviscosity = {MU}\n\
         [geometry]\nkind = \"pipe\"\ndiameter = {D}\nlength = {L}\n\
         [flow]\nmodel = \"laminar\"\nvelocity = {U}\ninlet_profile = \"parabolic\"\nends = \"open\"\n\
         [mesh]\n{mesh}\n[solver]\ntolerance = 1e-9\nmax_iterations = 5000\n"
    )
}

fn verify(tag: &str, text: &str, extra: &[&str]) -> (i32, String, PathBuf) {
    let dir = scratch(tag);
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args([
            "verify",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        out,
    )
}

#[test]
fn verify_finds_second_order_convergence_to_hagen_poiseuille() {
    let (code, err, out) = verify(
        "poiseuille",
        &pipe("radial_cells = 16\naspect_ratio = 8.0\nwall_grading = 2.0"),
        &[],
    );
    assert_eq!(code, 0, "{err}");
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(manifest.contains("\"verify.json\"") && manifest.contains("\"complete\": true"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verify.json")).unwrap()).unwrap();
    let meshes = json["meshes"].as_array().unwrap();
    assert_eq!(meshes.len(), 3);
    let cells: Vec<f64> = meshes
        .iter()
        .map(|m| m["cells"].as_f64().unwrap())
        .collect();
    assert!(cells[0] < cells[1] && cells[1] < cells[2], "{cells:?}");
    assert_eq!(meshes[2]["radial_cells"], 16);
    let exact = 32.0 * MU * U * L / (D * D);
    let q = &json["quantities"]["dp_total_pa"];
    assert_eq!(q["convergence"], "monotone", "{q}");
    let p = q["observed_order"].as_f64().unwrap();
    assert!((1.6..2.4).contains(&p), "observed order {p}");
    let fine = q["values"][2].as_f64().unwrap();
    let extrapolated = q["extrapolated"].as_f64().unwrap();
    let gci = q["gci_fine"].as_f64().unwrap();
    let error = ((fine - exact) / fine).abs();
    assert!(
        (extrapolated - exact).abs() < (fine - exact).abs(),
        "extrapolated {extrapolated} no closer to {exact} than the fine mesh's {fine}"
    );
    assert!(error <= gci, "true error {error} outside the GCI {gci}");
    for name in ["dp_inlet_pa", "dp_outlet_pa", "force_z_n", "damping_n_s_m"] {
        assert!(
            json["quantities"][name]["values"].is_array(),
            "{name} missing"
        );
    }
}

#[test]
fn bad_ratio_and_too_coarse_a_mesh_exit_2_naming_the_key() {
    let text = pipe("radial_cells = 16");
    let (code, err, out) = verify("ratio", &text, &["--ratio", "1.1"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--ratio = 1.1") && err.contains("[1.3, 2]"),
        "{err}"
    );
    assert!(!out.join("verify.json").exists());
    let (code, err, _) = verify("coarse", &pipe("radial_cells = 3"), &[]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("mesh.radial_cells = 3"), "{err}");
}

#[test]
fn sweep_verify_carries_the_gci_of_c_that_bounds_its_true_error() {
    // Developed laminar pipe: the wall force is dp pi R^2 = 8 pi mu L U, so c = 8 pi mu L at any
    // velocity; each row's GCI of c must cover the fine mesh's true error.
    let text = pipe("radial_cells = 16\naspect_ratio = 8.0\nwall_grading = 2.0")
        .replace(&format!("velocity = {U}\n"), "velocities = [0.005, 0.01]\n");
    let dir = scratch("sweep");
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["sweep", case.to_str().unwrap(), "--quiet", "--verify"])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("damping.json")).unwrap()).unwrap();
    let exact = 8.0 * std::f64::consts::PI * MU * L;
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    for row in rows {
        let v = &row["damping_verification"];
        let c = row["damping_n_s_m"].as_f64().unwrap();
        // The fine mesh is the sweep's own, solved again to the study's iteration tolerance:
        // the row's c lies within the sweep's own (solver.integral_tolerance, 1e-3) of it.
        let fine = v["values"][2].as_f64().unwrap();
        assert!(
            ((fine - c) / fine).abs() < 1e-3,
            "fine mesh {fine} against the row's {c}"
        );
        assert_eq!(v["convergence"], "monotone", "{v}");
        let gci = v["gci_fine"].as_f64().unwrap();
        assert!(
            ((c - exact) / c).abs() <= gci,
            "c {c} vs {exact}: GCI {gci}"
        );
    }
}

/// The D 60 / d 20 mm sudden port at 0.2 m/s (port 1.8 m/s, Re 36 000) with `model` and the
/// walls meshed for `y_plus`.
fn d60_sudden(model: &str, y_plus: f64) -> String {
    format!(
        "name = \"d60\"\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n\
         [geometry]\nkind = \"port\"\nreservoir_diameter = 0.060\nport_diameter = 0.020\n\
         port_length = 0.100\nupstream_length = 0.030\ndownstream_length = 0.060\n\
         inlet = \"sudden\"\noutlet = \"sudden\"\n\
         [flow]\nmodel = \"{model}\"\nvelocity = 0.2\nends = \"closed\"\n\
         [mesh]\nradial_cells = 32\nfirst_cell_yplus = {y_plus}\n"
    )
}

/// Smallest distance from a bore wall face (r = 10 mm) to its cell centre on the case's mesh
/// (m), and the mesh's cell count.
fn bore_wall_distance(case: &portdamp::case::Case) -> (f64, usize) {
    let (s, _) = portdamp::pipeline::build_solver(case, 0.2).unwrap();
    let g = &s.mesh.mesh;
    let ni = g.n_internal();
    let y = g
        .patch(geometry::PatchKind::PortWall)
        .unwrap()
        .faces()
        .filter(|&f| (g.face_centre[f][geometry::R] - 0.010).abs() < 1e-9)
        .map(|f| s.mesh.wall_distance[f - ni])
        .fold(f64::INFINITY, f64::min);
    (y, s.mesh.n_cells())
}

#[test]
fn a_wall_function_keeps_its_log_layer_cell_on_every_mesh_of_a_study() {
    // The log-law wall cell is part of the model (the ERCOFTAC guidelines keep it in the log
    // layer under refinement), a resolved wall's part of the discretisation: on the three meshes
    // of a ratio-2 study the k-epsilon bore cell stays at y+ 50, y = 50 nu / u_tau with u_tau
    // from Colebrook's smooth-pipe friction at the port's Re 36 000, while SST's wall cell
    // coarsens with the core (y+ 2, 1, 0.5).
    let nu = 1.0e-6;
    let (u, d) = (1.8, 0.020);
    let re = u * d / nu;
    let mut x = 7.0f64; // 1 / sqrt(f), fixed-point iteration of Colebrook's equation
    for _ in 0..50 {
        x = -2.0 * (2.51 * x / re).log10();
    }
    let u_tau = u / (8.0f64).sqrt() / x;
    for (model, y_plus, factors) in [
        ("k-epsilon", 50.0, [1.0, 1.0, 1.0]),
        ("k-omega-sst", 0.5, [4.0, 2.0, 1.0]),
    ] {
        let case = portdamp::case::Case::from_toml(&d60_sudden(model, y_plus)).unwrap();
        let family = portdamp::commands::verify::mesh_family(&case, 2.0).unwrap();
        let mut cells = Vec::new();
        for (c, factor) in family.iter().zip(factors) {
            let (y, n_cells) = bore_wall_distance(c);
            let expected = factor * y_plus * nu / u_tau;
            assert!(
                (y / expected - 1.0).abs() < 0.01,
                "{model}, radial_cells {}: bore wall cell centre at {y:.4e} m, y+ {y_plus} x {factor} puts it at {expected:.4e} m",
                c.mesh.radial_cells
            );
            cells.push(n_cells);
        }
        // The core coarsens by the ratio 2 in both directions: cell counts fall about fourfold,
        // less where the held log-layer rows keep their cells (at least by the ratio).
        for w in cells.windows(2) {
            let r = w[1] as f64 / w[0] as f64;
            assert!((2.0..6.0).contains(&r), "{model}: cells {cells:?}");
        }
    }
}
