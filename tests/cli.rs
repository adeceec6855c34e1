//! The command line as a user meets it: bad input exits with code 2 and one message naming the key,
//! the value and what is allowed; a diverging solve exits non-zero naming iteration and equation
//! and writes no file; a good solve writes summary.json and fields.vtu.

mod common;

use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

fn seed(file: &str) -> String {
    std::fs::read_to_string(format!("{}/cases/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn scratch(tag: &str) -> PathBuf {
    common::scratch("cli", tag)
}

/// Runs `portdamp solve` on `text`; returns (exit code, stderr, output dir).
fn solve(tag: &str, text: &str) -> (i32, String, PathBuf) {
    let dir = scratch(tag);
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args([
            "solve",
            case.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        out,
    )
}

fn expect_bad_input(tag: &str, text: &str, needle: &str) {
    let (code, err, out) = solve(tag, text);
    assert_eq!(code, 2, "{tag}: exit {code}, stderr: {err}");
    assert!(err.contains(needle), "{tag}: {err:?} lacks {needle:?}");
    assert_eq!(
        err.lines().filter(|l| l.starts_with("error")).count(),
        1,
        "{tag}: {err}"
    );
    assert!(!err.contains("panicked"), "{tag}: {err}");
    assert!(!out.exists(), "{tag}: output written for bad input");
}

#[test]
fn bad_geometry_and_mesh_input_exits_2_naming_the_key() {
    let sudden = seed("seed-sudden.toml");
    let conical = seed("seed-conical.toml");
    let cases = [
        (
            "missing",
            sudden.replace("port_diameter = 0.022", ""),
            "geometry.port_diameter = (missing)",
        ),
        (
            "negative",
            sudden.replace("port_length = 0.205", "port_length = -0.205"),
            "geometry.port_length = -0.205: must be",
        ),
        (
            "zero",
            sudden.replace("upstream_length = 0.0027", "upstream_length = 0.0"),
            "geometry.upstream_length = 0: must be",
        ),
        (
            "port>=reservoir",
            sudden.replace("port_diameter = 0.022", "port_diameter = 0.16"),
            "geometry.port_diameter = 0.16: must be < geometry.reservoir_diameter",
        ),
        (
            "angle",
            conical.replacen(
                "cone_half_angle_deg = 30.0",
                "cone_half_angle_deg = 90.0",
                1,
            ),
            "geometry.inlet.cone_half_angle_deg = 90: must lie in (0, 90)",
        ),
        (
            "angle0",
            conical.replacen("cone_half_angle_deg = 30.0", "cone_half_angle_deg = 0.0", 1),
            "geometry.inlet.cone_half_angle_deg = 0: must lie in (0, 90)",
        ),
        (
            "cones",
            conical.replace("port_length = 0.205", "port_length = 0.05"),
            "geometry.port_length = 0.05: must be >= the cone lengths",
        ),
        (
            "zero-cells",
            format!("{sudden}\n[mesh]\nradial_cells = 0\n"),
            "mesh.radial_cells = 0: must be >= 2",
        ),
        (
            "yplus",
            format!("{sudden}\n[mesh]\nfirst_cell_yplus = 0.0\n"),
            "mesh.first_cell_yplus = 0: must lie in [0.1, 300]",
        ),
        (
            "mesh-key",
            format!("{sudden}\n[mesh]\nfirst_cell_y = 1.0\n"),
            "mesh.first_cell_y = 1.0: unknown field `first_cell_y`: did you mean `first_cell_yplus`?",
        ),
        (
            "unknown-key",
            sudden.replace("[flow]", "[flow]\nvelocty = 1.0"),
            "flow.velocty = 1.0: unknown field `velocty`: did you mean `velocity`? (line",
        ),
        (
            // A key of another table is no typo of this one: the table's own keys are listed.
            "other-table-key",
            sudden.replace("[flow]", "[flow]\nradial_cells = 8"),
            "flow.radial_cells = 8: unknown field `radial_cells`, expected one of `model`, `velocity`",
        ),
        (
            "wrong-type",
            sudden.replace("port_length = 0.205", "port_length = \"long\""),
            "geometry.port_length = \"long\": invalid type: string \"long\", expected f64 (line 14, column 15)",
        ),
        (
            "not-toml",
            sudden.replace("[geometry]", "[geometry"),
            "case file = line 10: [geometry: invalid table header",
        ),
        (
            "zero-velocity",
            sudden.replace("velocity = 0.05 ", "velocity = 0.0 "),
            "flow.velocity = 0: must be a velocity in m/s with 1e-9 <= |v| <= 100",
        ),
        (
            "model",
            sudden.replace("model = \"k-omega-sst\"", "model = \"spalart\""),
            "flow.model = \"spalart\"",
        ),
        (
            "ends",
            sudden.replace("ends = \"closed\"", "ends = \"shut\""),
            "flow.ends = \"shut\": must be \"closed\"",
        ),
        (
            "outlet-boundary",
            sudden.replace("ends = \"closed\"", "outlet_boundary = \"piston\""),
            "flow.outlet_boundary = \"piston\": is no longer a key: use flow.ends",
        ),
        (
            "parabolic-plugs",
            seed("pipe-laminar.toml")
                .replace("inlet_profile = \"uniform\"", "inlet_profile = \"parabolic\"")
                .replace("ends = \"open\"", "ends = \"closed\""),
            "flow.inlet_profile = \"parabolic\": needs flow.ends = \"open\"",
        ),
        (
            "relax",
            format!("{sudden}\n[solver]\nrelax_u = 1.5\n"),
            "solver.relax_u = 1.5: must lie in (0, 1]",
        ),
        (
            "relax-start",
            format!("{sudden}\n[solver]\nrelax_turbulence_start = 0.0\n"),
            "solver.relax_turbulence_start = 0: must lie in (0, 1]",
        ),
        (
            "pressure-tolerance",
            format!("{sudden}\n[solver]\npressure_tolerance = 1.0\n"),
            "solver.pressure_tolerance = 1: must lie in [1e-10, 1)",
        ),
        (
            "anderson-depth",
            format!("{sudden}\n[solver]\nanderson_depth = 21\n"),
            "solver.anderson_depth = 21: must be an integer in [0, 20]",
        ),
        (
            "pressure-solver",
            format!("{sudden}\n[solver]\npressure_solver = \"gamg\"\n"),
            "unknown variant `gamg`",
        ),
        (
            "steady-start",
            format!("{sudden}\n[solver]\nsteady_start = \"newton\"\n"),
            "unknown variant `newton`, expected `pseudo-transient` or `relaxed`",
        ),
        (
            "anderson-without-the-relaxed-start",
            format!("{sudden}\n[solver]\nanderson_depth = 5\n"),
            "solver.anderson_depth = 5: must be 0 unless solver.steady_start = \"relaxed\"",
        ),
    ];
    for (tag, text, needle) in &cases {
        expect_bad_input(tag, text, needle);
    }
}

#[test]
fn bad_profile_walls_exit_2() {
    let profile = seed("profile-example.toml");
    let start = profile.find("wall = [").unwrap();
    let end = start + profile[start..].find("\n]\n").unwrap() + 3;
    let cases = [
        (
            "self-intersecting",
            "[[0.0, 0.02], [0.06, 0.01], [0.04, 0.005], [0.05, 0.03], [0.1, 0.01]]",
            "geometry.wall: self-intersecting",
        ),
        (
            "three-coordinates",
            "[[0.0, 0.02], [0.05, 0.01, 5.0], [0.1, 0.02]]",
            "geometry.wall[1] = [0.05, 0.01, 5.0]: must be one [z, r] pair in m (two numbers)",
        ),
        (
            "one-coordinate",
            "[[0.0, 0.02], [0.05], [0.1, 0.02]]",
            "geometry.wall[1] = [0.05]: must be one [z, r] pair",
        ),
    ];
    for (tag, wall, needle) in cases {
        let text = format!("{}wall = {wall}{}", &profile[..start], &profile[end..]);
        expect_bad_input(tag, &text, needle);
    }
}

#[test]
fn unreadable_case_file_exits_2() {
    let o = Command::new(BIN)
        .args(["solve", "/nonexistent/case.toml", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("CASE = /nonexistent/case.toml"));
}

#[test]
fn export_openfoam_refuses_zero_iterations() {
    // endTime 0 would give an OpenFOAM case that runs no iteration at all.
    let out = scratch("export0").join("out");
    let o = Command::new(BIN)
        .args([
            "export-openfoam",
            "cases/seed-sudden.toml",
            "--iterations",
            "0",
            "--out",
        ])
        .arg(&out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--iterations") && err.contains("0"), "{err}");
    assert!(!out.exists(), "output written for bad input");
}

#[test]
fn a_diverging_simplec_is_named_and_the_answer_is_not_called_converged() {
    // Full SIMPLE steps with no relaxation (the relaxed start) and central differencing at
    // Re_port ~ 58 000, laminar: SIMPLEC diverges at once; pseudo-transient continuation and the
    // time loop (50 iterations and 100 steps here) find no steady or settled answer. The solve
    // says where SIMPLEC diverged and in which equation, writes its last state and marks it not
    // converged.
    let text = seed("seed-sudden.toml").replace("model = \"k-omega-sst\"", "model = \"laminar\"")
        + "\n[solver]\nsteady_start = \"relaxed\"\ncoupling = \"SIMPLE\"\nrelax_u = 1.0\nrelax_p = 1.0\n\
           convection = \"central\"\nmax_iterations = 50\n";
    let (code, err, out) = solve("diverge", &text);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("SIMPLEC gave no answer")
            && err.contains("diverged at iteration")
            && err.contains("equation"),
        "{err}"
    );
    assert!(err.contains("gave no answer of any kind"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["converged"], false);
    assert_eq!(summary["convergence"], "not-converged");
    assert_eq!(summary["fallbacks"][0]["from"], "SIMPLEC");
    assert!(out.join("time-history.csv").exists());
}

#[test]
fn laminar_port_solve_writes_summary_and_fields() {
    let (code, err, out) = solve("good", &seed("port-laminar.toml"));
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "name",
        "cells",
        "iterations",
        "converged",
        "velocity_m_s",
        "dp_static_pa",
        "dp_total_pa",
        "force_z_n",
        "damping_n_s_m",
        "wall_seconds",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["converged"], true);
    let c = summary["damping_n_s_m"].as_f64().unwrap();
    let f = summary["force_z_n"].as_f64().unwrap();
    let v = summary["velocity_m_s"].as_f64().unwrap();
    assert!((c - f / v).abs() <= 1e-12 * c.abs());
    let vtu = std::fs::read_to_string(out.join("fields.vtu")).unwrap();
    assert!(vtu.contains("Name=\"U\"") && vtu.contains("Name=\"p\""));
    // history.csv: one row per iteration; its last row is the state summary.json reports.
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let mut lines = history.lines();
    // Laminar: no turbulence columns.
    assert_eq!(
        lines.next(),
        Some("iteration,seconds,u_z,u_r,continuity,inlet_pressure_pa,dp_total_pa,force_z_n")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len() as u64, summary["iterations"].as_u64().unwrap());
    let last = rows.last().unwrap();
    let dp = summary["dp_total_pa"].as_f64().unwrap();
    assert!(
        (last[6] - dp).abs() <= 1e-8 * dp.abs(),
        "{} vs {dp}",
        last[6]
    );
    assert!((last[7] - f).abs() <= 1e-8 * f.abs(), "{} vs {f}", last[7]);
    assert!(rows
        .windows(2)
        .all(|w| w[1][0] == w[0][0] + 1.0 && w[1][1] >= w[0][1]));
}

#[test]
fn a_battery_of_no_ports_is_refused() {
    // An empty battery would pass with nothing checked.
    let out = scratch("battery0").join("out");
    let o = Command::new(BIN)
        .args([
            "validate",
            "--battery",
            "--ports",
            "0",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--ports") && err.contains("'0'"), "{err}");
    assert!(!out.join("battery.json").exists());
}

#[test]
fn a_battery_of_an_unknown_model_or_a_bad_y_plus_is_refused_naming_the_flag() {
    for (args, expected) in [
        (
            ["--model", "spalart"],
            "--model = \"spalart\": must be one of",
        ),
        (
            ["--first-cell-yplus", "0"],
            "--first-cell-yplus = 0: must lie in [0.1, 300]",
        ),
    ] {
        let out = scratch("battery-flags").join("out");
        let o = Command::new(BIN)
            .args(["validate", "--battery", "--ports", "1"])
            .args(args)
            .args(["--out", out.to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(expected), "{err}");
        assert!(!out.join("battery.json").exists());
    }
}

#[test]
fn a_case_in_millimetres_is_refused_as_a_unit_slip_unless_accepted() {
    use portdamp::validate::battery::{self, Point};
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    // Ordinary ports: every point of the designer battery passes.
    for p in battery::points(&ports) {
        let text = ports[p.port].case_toml(&p);
        if let Err(e) = portdamp::case::Case::from_toml(&text) {
            panic!("{}: {e:#}", ports[p.port].name);
        }
    }
    let run = |tag: &str, text: &str, extra: &[&str]| {
        let dir = scratch(tag);
        let case = dir.join("case.toml");
        std::fs::write(&case, text).unwrap();
        let o = Command::new(BIN)
            .args(["mesh", case.to_str().unwrap(), "--out"])
            .arg(dir.join("out"))
            .args(extra)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let scaled = |text: &str, keys: &[&str], by: f64| {
        let mut t = toml::Value::Table(text.parse().unwrap());
        for path in keys {
            let mut v = &mut t;
            for part in path.split('.') {
                v = v.get_mut(part).unwrap();
            }
            *v = toml::Value::Float(v.as_float().unwrap() * by);
        }
        toml::to_string(&t).unwrap()
    };
    let lengths = [
        "geometry.reservoir_diameter",
        "geometry.port_diameter",
        "geometry.port_length",
        "geometry.upstream_length",
        "geometry.downstream_length",
    ];
    for (i, port) in ports.iter().enumerate().take(4) {
        let text = port.case_toml(&Point::laminar_closed(i));
        let mut lengths = lengths.to_vec();
        for end in ["inlet", "outlet"] {
            if text.contains(&format!("{end} = {{ cone_half_angle_deg")) {
                lengths.push(if end == "inlet" {
                    "geometry.inlet.mouth_diameter"
                } else {
                    "geometry.outlet.mouth_diameter"
                });
            }
        }
        let lengths = &lengths[..];
        // Every length in millimetres: the sleeve, the first key checked, is named.
        let (code, err) = run(&format!("mm-{i}"), &scaled(&text, lengths, 1e3), &[]);
        assert_eq!(code, Some(2), "{err}");
        for needle in [
            "geometry.reservoir_diameter",
            "millimetres",
            "--accept-dimensions",
        ] {
            assert!(err.contains(needle), "{needle}: {err}");
        }
        // One length in millimetres: that key.
        let (code, err) = run(
            &format!("mm-l-{i}"),
            &scaled(&text, &["geometry.port_length"], 1e3),
            &[],
        );
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("geometry.port_length"), "{err}");
        // Accepted: meshed as given.
        let (code, err) = run(
            &format!("mm-ok-{i}"),
            &scaled(&text, lengths, 1e3),
            &["--accept-dimensions"],
        );
        assert_eq!(code, Some(0), "{err}");
    }
    // A velocity in mm/s on a turbulent port (one slow enough that 1000 times it is still
    // within flow.velocity's own range): Re_port 1000 times its own, named by its key.
    let turbulent = |i: usize| {
        battery::points(&ports)
            .into_iter()
            .find(|p| p.port == i && p.model == battery::BatteryModel::Rans)
            .unwrap()
    };
    let (port, point) = ports
        .iter()
        .enumerate()
        .map(|(i, p)| (p, turbulent(i)))
        .find(|(p, pt)| p.reynolds_turbulent > 2e4 && p.velocity(pt).abs() < 0.1)
        .expect("premise: a designer port above Re_port 2e4 below 0.1 m/s");
    let text = scaled(&port.case_toml(&point), &["flow.velocity"], 1e3);
    let (code, err) = run("mm-s", &text, &[]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("flow.velocity") && err.contains("Reynolds"),
        "{err}"
    );
}

#[test]
fn a_model_outside_its_flow_regime_is_warned_of() {
    use portdamp::validate::battery::{self, Point};
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let (i, port) = (1, &ports[1]);
    let point = Point::laminar_closed(i);
    let re = port.reynolds_laminar;
    assert!(re < 2000.0, "premise: a laminar point ({re})");
    let case = |model: &str, re_port: f64| {
        let mut t: toml::Table = port.case_toml(&point).parse().unwrap();
        let flow = t["flow"].as_table_mut().unwrap();
        let v = flow["velocity"].as_float().unwrap() * re_port / re;
        flow.insert("velocity".into(), toml::Value::Float(v));
        flow.insert("model".into(), toml::Value::String(model.into()));
        toml::to_string(&t).unwrap() + "[mesh]\nradial_cells = 6\n"
    };
    // Reynolds: pipe flow is laminar below about 2000 and not above about 2300.
    for (tag, model, re_port, warned) in [
        ("lam-own", "laminar", re, None),
        ("lam-3000", "laminar", 3000.0, Some("not laminar above")),
        ("ke-low", "k-epsilon", re, Some("laminar below")),
    ] {
        let (code, err, _) = solve(tag, &case(model, re_port));
        assert_eq!(code, 0, "{tag}: {err}");
        match warned {
            Some(needle) => assert!(
                err.contains(needle) && err.contains(&format!("Re_port {re_port:.0}")),
                "{tag}: {err}"
            ),
            None => assert!(!err.contains("Re_port"), "{tag}: {err}"),
        }
    }
}

#[test]
fn messages_name_the_key_at_fault_and_quote_long_values_short() {
    let base = seed("seed-sudden.toml").replace("model = \"k-omega-sst\"", "model = \"k-epsilon\"");
    // An inlet without turbulence (k = 0 in floating point) is refused by its key, not left to
    // end in a NaN.
    for (tag, from, to, needle) in [
        (
            "intensity",
            "turbulence_intensity = 0.05",
            "turbulence_intensity = 5e-324",
            "flow.turbulence_intensity",
        ),
        (
            "length-scale",
            "turbulence_intensity = 0.05",
            "turbulence_intensity = 0.05\nturbulence_length_scale = 5e-324",
            "flow.turbulence_length_scale",
        ),
        (
            "far-gap",
            "upstream_length = 0.0027",
            "upstream_length = 1000.0",
            "geometry.upstream_length = 1000",
        ),
    ] {
        assert!(base.contains(from), "premise: {from}");
        expect_bad_input(tag, &base.replacen(from, to, 1), needle);
    }
    // A 100 000-character key is quoted by its start and its length.
    let long = format!("{base}\n[mesh]\nfoo{} = 1\n", "o".repeat(100_000));
    let (code, err, _) = solve("long-key", &long);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.len() < 1000 && err.contains("characters)"),
        "{} bytes",
        err.len()
    );
    // `sweep --verify R` names its own flag.
    let dir = scratch("verify-flag");
    let case = dir.join("case.toml");
    std::fs::write(&case, &base).unwrap();
    let o = Command::new(BIN)
        .args(["sweep", case.to_str().unwrap(), "--verify", "1.2", "--out"])
        .arg(dir.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--verify = 1.2") && !err.contains("--ratio"),
        "{err}"
    );
}

#[test]
fn a_mesh_too_large_to_be_meant_names_the_length_that_makes_it() {
    // Accepted as dimensions, a 1000 m gap still makes a mesh of some 1e8 cells: the message
    // names the gap, in either direction of flow, not only the mesh controls.
    let sudden = seed("seed-sudden.toml");
    for (key, text) in [
        (
            "geometry.upstream_length",
            sudden.replace("upstream_length = 0.0027", "upstream_length = 1000.0"),
        ),
        (
            "geometry.downstream_length",
            sudden.replace("downstream_length = 0.0027", "downstream_length = 1000.0"),
        ),
    ] {
        for velocity in ["0.05", "-0.05"] {
            let dir = scratch("too-many-cells");
            let case = dir.join("case.toml");
            std::fs::write(&case, &text).unwrap();
            let o = Command::new(BIN)
                .args(["--accept-dimensions", "solve", case.to_str().unwrap()])
                .args(["--velocity", velocity, "--quiet", "--out"])
                .arg(dir.join("out"))
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{err}");
            assert!(
                err.contains(&format!("{key} = 1000 m: the mesh would hold")),
                "{velocity}: {err}"
            );
        }
    }
}
