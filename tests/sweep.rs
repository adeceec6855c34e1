//! `portdamp sweep`: the damping table's exact header and row order, signed reverse-flow rows,
//! unconverged points kept and flagged (never dropped), the ParaView collection, the plots,
//! atomic writes (no temporary files left), and the bad sweep inputs.

mod common;

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

fn scratch(tag: &str) -> std::path::PathBuf {
    common::scratch("sweep", tag)
}

fn seed() -> String {
    std::fs::read_to_string(format!(
        "{}/cases/seed-sudden.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn run(tag: &str, text: &str) -> (i32, String, String, std::path::PathBuf) {
    let dir = scratch(tag);
    std::fs::write(dir.join("case.toml"), text).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args([
            "sweep",
            dir.join("case.toml").to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let so = String::from_utf8_lossy(&o.stdout).into_owned();
    let se = String::from_utf8_lossy(&o.stderr).into_owned();
    (o.status.code().unwrap_or(-1), so, se, out)
}

#[test]
fn sweep_writes_a_signed_table_and_keeps_unconverged_points() {
    // Coarse mesh; the smallest velocity gets too few iterations to converge.
    let text = seed().replace(
        "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
        "velocities = [-0.05, 0.02, 0.05]",
    ) + "\n[mesh]\nradial_cells = 8\n[solver]\nmax_iterations = 250\n";
    let (code, stdout, stderr, out) = run("table", &text);
    assert_eq!(code, 0, "{stderr}");
    let csv = std::fs::read_to_string(out.join("damping.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "velocity_m_s,dp_inlet_pa,dp_outlet_pa,dp_total_pa,force_z_n,damping_n_s_m,converged"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{csv}");
    let v: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(v, vec![-0.05, 0.02, 0.05]);
    let num = |r: &Vec<String>, i: usize| r[i].parse::<f64>().unwrap();
    // Reverse flow keeps the sign of v in dp and F; c = F / v stays positive.
    assert!(num(&rows[0], 3) < 0.0 && num(&rows[0], 4) < 0.0 && num(&rows[0], 5) > 0.0);
    for r in &rows {
        assert!(
            (num(r, 1) + num(r, 2) - num(r, 3)).abs() <= 1e-9 * num(r, 3).abs(),
            "dp_inlet + dp_outlet != dp_total: {r:?}"
        );
        assert!((num(r, 5) - num(r, 4) / num(r, 0)).abs() <= 1e-9 * num(r, 5).abs());
    }
    // The seed port is symmetric: reverse flow at -0.05 mirrors +0.05.
    assert!(
        (num(&rows[0], 4) + num(&rows[2], 4)).abs() < 1e-6 * num(&rows[2], 4),
        "{csv}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("damping.json")).unwrap()).unwrap();
    for key in ["c_lin_n_s_m", "c_quad_n_s2_m2", "r_squared"] {
        assert!(json[key].is_number(), "damping.json lacks {key}");
    }
    assert_eq!(json["rows"].as_array().unwrap().len(), 3);
    assert!(json["rows"][0]["loss_coefficient_k"].as_f64().unwrap() > 0.0);
    let unconverged: Vec<&Vec<String>> = rows.iter().filter(|r| r[6] == "false").collect();
    if !unconverged.is_empty() {
        assert!(
            stderr.contains("did not converge"),
            "unconverged points must be reported: {stderr}"
        );
    }
    assert!(stdout.contains("force law"));
    let pvd = std::fs::read_to_string(out.join("sweep.pvd")).unwrap();
    for i in 0..3 {
        assert!(
            pvd.contains(&format!("fields-{i:02}.vtu"))
                && out.join(format!("fields-{i:02}.vtu")).exists()
        );
    }
    for svg in ["pressure-drop.svg", "force.svg", "damping.svg"] {
        assert!(
            std::fs::read_to_string(out.join(svg))
                .unwrap()
                .contains("<svg"),
            "{svg}"
        );
    }
    // compare: the sweep against itself has ratio 1 at every velocity.
    let cmp = out.join("cmp");
    let o = Command::new(BIN)
        .args([
            "compare",
            out.to_str().unwrap(),
            out.to_str().unwrap(),
            "--out",
            cmp.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert_eq!(text.matches("1.0000").count(), 6, "{text}");
    assert!(std::fs::read_to_string(cmp.join("compare-damping.svg"))
        .unwrap()
        .contains("<svg"));
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn a_sweep_without_any_answer_is_written_marked_and_exits_3() {
    // 20 iterations a steady algorithm and 40 time steps answer no point.
    let text = seed().replace(
        "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
        "velocities = [0.01, 0.02]",
    ) + "\n[mesh]\nradial_cells = 8\n[solver]\nmax_iterations = 20\n";
    let (code, _stdout, stderr, out) = run("unconverged", &text);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("no converged answer"), "{stderr}");
    let csv = std::fs::read_to_string(out.join("damping.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "no row dropped: {csv}");
    assert!(csv.lines().skip(1).all(|l| l.ends_with(",false")), "{csv}");
    assert!(
        stderr.contains("did not converge") && stderr.contains("0.01"),
        "{stderr}"
    );
    let svg = std::fs::read_to_string(out.join("damping.svg")).unwrap();
    assert!(svg.contains("NOT converged"), "the plot marks the points");
}

#[test]
fn bad_sweep_input_exits_2() {
    let s = seed();
    let cases = [
        (
            "empty",
            s.replace(
                "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
                "velocities = []",
            ),
            "flow.velocities = []",
        ),
        (
            "order",
            s.replace(
                "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
                "velocities = [0.02, 0.01]",
            ),
            "flow.velocities[1] = 0.01: must be greater",
        ),
        (
            "zero",
            s.replace(
                "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
                "velocities = [0.0, 0.01]",
            ),
            "flow.velocities[0] = 0: must be a velocity in m/s with 1e-9 <= |v| <= 100",
        ),
        (
            "intensity",
            s.replace(
                "turbulence_intensity = 0.05",
                "turbulence_intensity = -0.05",
            ),
            "flow.turbulence_intensity = -0.05: must lie in [0.001, 1]",
        ),
        (
            "model",
            s.replace("model = \"k-omega-sst\"", "model = \"k-omega\""),
            "flow.model = \"k-omega\": must be one of \"laminar\", \"k-epsilon\", \"k-epsilon-two-layer\", \"k-omega-sst\"",
        ),
    ];
    for (tag, text, needle) in &cases {
        let (code, _o, err, out) = run(tag, text);
        assert_eq!(code, 2, "{tag}: {err}");
        assert!(err.contains(needle), "{tag}: {err:?} lacks {needle:?}");
        assert!(!out.join("damping.csv").exists());
    }
}

#[test]
fn a_point_without_an_answer_is_marked_and_the_others_are_still_written() {
    // Steady laminar flow at Re_port 5.8e5 has no converged state, and 300 iterations a steady
    // algorithm and 600 time steps do not settle its time mean: that point is written, marked
    // unconverged in the table, the plots and damping.json, and the sweep still succeeds.
    let text = seed()
        .replace(
            "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
            "velocities = [0.0002, 0.5]",
        )
        .replace("model = \"k-omega-sst\"", "model = \"laminar\"")
        .replace("ends = \"closed\"", "ends = \"open\"")
        + "\n[mesh]\nradial_cells = 8\n[solver]\nmax_iterations = 300\n";
    let (code, _stdout, stderr, out) = run("unanswered", &text);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("[0.5] m/s"), "{stderr}");
    let csv = std::fs::read_to_string(out.join("damping.csv")).expect("the table");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(
        rows[0].ends_with(",true") && rows[1].ends_with(",false"),
        "{csv}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("damping.json")).unwrap()).unwrap();
    assert_eq!(json["unconverged_velocities_m_s"], serde_json::json!([0.5]));
    assert_eq!(json["rows"][1]["convergence"], "not-converged");
    let svg = std::fs::read_to_string(out.join("damping.svg")).unwrap();
    assert!(svg.contains("NOT converged"));
}

#[test]
fn a_spread_model_that_cannot_spread_is_refused_naming_the_flag_before_any_file() {
    // --spread takes a RANS model other than the case's; a laminar case has none to compare.
    let laminar = seed().replace("model = \"k-omega-sst\"", "model = \"laminar\"");
    assert_ne!(laminar, seed(), "the seed's model line");
    for (tag, text, model, needle) in [
        (
            "spread-unknown",
            seed(),
            "k-omega",
            "--spread = \"k-omega\": must be one of \"k-epsilon\", \"k-epsilon-two-layer\", \"k-omega-sst\"",
        ),
        (
            "spread-same",
            seed(),
            "k-omega-sst",
            "--spread = \"k-omega-sst\": must differ from the case's flow.model",
        ),
        (
            "spread-laminar",
            laminar,
            "k-epsilon",
            "--spread = \"k-epsilon\": needs a turbulent case",
        ),
    ] {
        let dir = scratch(tag);
        std::fs::write(dir.join("case.toml"), &text).unwrap();
        let out = dir.join("out");
        let o = Command::new(BIN)
            .args(["sweep", dir.join("case.toml").to_str().unwrap(), "--quiet"])
            .args(["--spread", model, "--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{tag}: {err}");
        assert!(err.contains(needle), "{tag}: {err:?} lacks {needle:?}");
        assert!(!out.exists(), "{tag}: output written for bad input");
    }
}
