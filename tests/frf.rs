//! `portdamp frf` and the default job: the seed figure models reproduce their closed-form notch
//! and natural frequencies, a CFD table from `portdamp sweep` drives the absorber self-consistently
//! at every frequency with a notch that fills in as F0 grows, bad model input exits 2, and
//! `portdamp run` writes both ports' FRFs and report.md.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

fn scratch(tag: &str) -> PathBuf {
    common::scratch("frf", tag)
}

fn case_text(file: &str) -> String {
    std::fs::read_to_string(format!("{}/cases/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn frf(dir: &Path, model: &str, damping: Option<&Path>) -> (i32, String, serde_json::Value) {
    let path = dir.join("model.toml");
    std::fs::write(&path, model).unwrap();
    let out = dir.join("out");
    let mut cmd = Command::new(BIN);
    cmd.args([
        "frf",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    if let Some(d) = damping {
        cmd.args(["--damping", d.to_str().unwrap()]);
    }
    let o = cmd.output().unwrap();
    let summary = std::fs::read_to_string(out.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(serde_json::Value::Null);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
        summary,
    )
}

#[test]
fn figure_b3_notch_lies_at_one_radian_per_second() {
    let dir = scratch("b3");
    let (code, err, s) = frf(&dir, &case_text("fig-b3.toml"), None);
    assert_eq!(code, 0, "{err}");
    // B.24: omega_a^2 = k2 / (-mu), mu = m_B (1 - R/r) R/r = -1 -> omega_a = 1 rad/s.
    let fa = s["isolation_frequency_hz"].as_f64().unwrap();
    assert!((fa * 2.0 * std::f64::consts::PI - 1.0).abs() < 1e-9, "{fa}");
    let notch = s["notch"]["frequency_hz"].as_f64().unwrap();
    let step = (0.5 - 0.01) / 1999.0;
    assert!((notch - fa).abs() <= step, "notch {notch} vs f_a {fa}");
    let csv = std::fs::read_to_string(dir.join("out/frf.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "frequency_hz,alpha11_mag,alpha11_phase_deg,alpha21_mag,alpha21_phase_deg,force_transmissibility_mag,force_transmissibility_phase_deg,absorber_damping_n_s_m,damper_velocity_amplitude_m_s,port_mass_kg"
    );
    assert_eq!(csv.lines().count(), 2001);
    for svg in ["alpha11.svg", "alpha21.svg", "force-transmissibility.svg"] {
        assert!(dir.join("out").join(svg).exists(), "{svg}");
    }
}

#[test]
fn figure_c3_writes_the_displacement_transmissibilities_and_mode_shapes() {
    let dir = scratch("c3");
    let (code, err, s) = frf(&dir, &case_text("fig-c3.toml"), None);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(dir.join("out/frf.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| {
        head.iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (a11, a21, a31, t31, t32) = (
        col("alpha11_mag"),
        col("alpha21_mag"),
        col("alpha31_mag"),
        col("T31_mag"),
        col("T32_mag"),
    );
    for line in csv.lines().skip(1).step_by(97) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(
            (v[t31] - v[a31] / v[a11]).abs() <= 1e-9 * v[t31],
            "C.22 T31 = |X3/X1|"
        );
        assert!(
            (v[t32] - v[a31] / v[a21]).abs() <= 1e-9 * v[t32],
            "C.22 T32 = |X3/X2|"
        );
    }
    assert_eq!(s["mode_shapes"].as_array().unwrap().len(), 3);
    assert!(dir.join("out/T31.svg").exists() && dir.join("out/T32.svg").exists());
}

#[test]
fn figure_a3_frequencies_match_their_closed_forms() {
    let dir = scratch("a3");
    let (code, err, s) = frf(&dir, &case_text("fig-a3.toml"), None);
    assert_eq!(code, 0, "{err}");
    let two_pi = 2.0 * std::f64::consts::PI;
    // omega_n = sqrt(k1 / (m1 + m_B (1 - q)^2)) = 0.5 and omega_a = 1 rad/s (figure A.3's caption).
    let fn_ = s["natural_frequencies_hz"][0].as_f64().unwrap();
    assert!((fn_ * two_pi - 0.5).abs() < 1e-9, "{fn_}");
    assert!((s["isolation_frequency_hz"].as_f64().unwrap() * two_pi - 1.0).abs() < 1e-9);
}

#[test]
fn bad_model_input_exits_2() {
    let b3 = case_text("fig-b3.toml");
    let dir = scratch("bad");
    let spring = dir.join("spring.csv");
    std::fs::write(
        &spring,
        "frequency_hz,stiffness_n_m,loss_factor\n10,3.4e6,0.4\n5,3.0e6,0.3\n",
    )
    .unwrap();
    let cases = [
        (
            "mass",
            b3.replace("masses_kg = [1.0, 1.0]", "masses_kg = [1.0, -1.0]"),
            "model.masses_kg[1] = -1",
        ),
        (
            "unsorted spring",
            format!("{b3}\n[spring]\ntable = \"{}\"\n", spring.display()),
            "spring",
        ),
        (
            "unknown table",
            format!("{b3}\n[sprung]\ntable = 1\n"),
            "sprung = (given): is not a table of a model file",
        ),
        (
            // A model without its port and with a misspelt key: the key is named, not hidden
            // behind the port's absence.
            "no port and a typo",
            {
                let screen = case_text("screen-absorber.toml");
                let (a, b) = (
                    screen.find("\n[model.absorber]").unwrap(),
                    screen.find("\n[spring]").unwrap(),
                );
                format!("{}{}", &screen[..a], &screen[b..])
                    .replace("dof = 3", "dof = 3\nmases_kg = [1.0]")
            },
            "unknown field `mases_kg`",
        ),
    ];
    for (tag, text, needle) in &cases {
        let (code, err, _) = frf(&dir, text, None);
        assert_eq!(code, 2, "{tag}: {err}");
        assert!(err.contains(needle), "{tag}: {err:?} lacks {needle:?}");
    }
    let (code, err, _) = frf(&dir, &b3, Some(Path::new("/nonexistent/damping.csv")));
    assert_eq!(code, 2, "{err}");
}

#[test]
fn cfd_table_drives_the_absorber_and_the_notch_fills_in_with_force() {
    let dir = scratch("cfd");
    // A coarse sweep of the seed sudden port covering the model's velocity range.
    let sweep_case = case_text("seed-sudden.toml").replace(
        "velocities = [0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1]",
        "velocities = [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2]",
    ) + "\n[mesh]\nradial_cells = 8\n";
    std::fs::write(dir.join("sweep.toml"), sweep_case).unwrap();
    let sweep_out = dir.join("sweep");
    let o = Command::new(BIN)
        .args([
            "sweep",
            dir.join("sweep.toml").to_str().unwrap(),
            "--quiet",
            "--out",
            sweep_out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = sweep_out.join("damping.csv");
    let mut depth = Vec::new();
    for f0 in [300.0, 1000.0, 3000.0] {
        let model = case_text("screen-absorber.toml").replace(
            "force_amplitude_n = 3000.0",
            &format!("force_amplitude_n = {f0}"),
        );
        let run = scratch(&format!("cfd-{f0}"));
        let (code, err, s) = frf(&run, &model, Some(&table));
        assert_eq!(code, 0, "{err}");
        assert_eq!(
            s["failures"].as_array().unwrap().len(),
            0,
            "the iteration must converge everywhere: {s}"
        );
        depth.push(s["notch_depth"].as_f64().unwrap());
    }
    assert!(
        depth[0] < depth[1] && depth[1] < depth[2],
        "quadratic damping fills the notch as F0 grows: {depth:?}"
    );
}

#[test]
fn default_job_writes_both_ports_and_the_report() {
    let out = scratch("run");
    let o = Command::new(BIN)
        .args(["run", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert_readme_lists_the_files_of(&out);
    // One source for the terminal and the report: every FRF warning the terminal gave is in
    // report.md (the sweeps' own warnings name keys and stay on the terminal).
    let stderr = String::from_utf8_lossy(&o.stderr);
    let frf_warnings: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("warning: "))
        .filter(|w| w.contains(" port: ") || w.contains(" map: "))
        .collect();
    assert!(
        !frf_warnings.is_empty(),
        "the default job warns of its maps' extrapolation"
    );
    for w in frf_warnings {
        assert!(report.contains(&format!("- {w}")), "report.md lacks {w:?}");
    }
    for needle in [
        "| sudden |",
        "| conical |",
        "isolation frequency",
        "notch floor set by",
        "force-transmissibility.svg",
        "| oscillating (`cases/maps/seed-sudden-sst.json`) |",
        "| quasi-steady (`cases/maps/seed-conical-sst.json`) |",
    ] {
        assert!(
            report.contains(needle),
            "report.md lacks {needle:?}:\n{report}"
        );
    }
    // Where the loss comes from: each port's budget with its textbook terms, and every region
    // the sweeps' printout named to redesign.
    for needle in [
        "## Where the loss comes from",
        "| entry lip |",
        "Rennels sharp-edged contraction",
        "| exit gap |",
        "Borda-Carnot exit",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle:?}");
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    let named: Vec<&str> = stdout
        .lines()
        .filter(|l| l.contains(" is what moves it"))
        .filter_map(|l| l.split_once(" m/s ").map(|(_, a)| a))
        .collect();
    assert!(!named.is_empty(), "the seed ports' thin gaps are named");
    for a in named {
        assert!(report.contains(a), "report.md lacks {a:?}");
    }
    // The caveats: y+ range, convergence kinds, and why the notch is not at f_a, with the notch
    // of the same model without the port's damper.
    for needle in [
        "## What these numbers rest on",
        "sweep points (",
        "wall treatment's range",
        "notch with the spring's loss alone",
        "## Model spread",
        "| sudden | 0.05 |",
        "| conical | 0.05 |",
        "its inlet is a sharp-edged contraction",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle:?}");
    }
    // Rounded numbers: no figure in the text carries more than six decimals.
    let long = report
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter(|w| w.split_once('.').is_some_and(|(_, f)| f.len() > 6))
        .collect::<Vec<_>>();
    assert!(long.is_empty(), "unrounded figures in report.md: {long:?}");
    // The README's quick-start figures are this run's, rounded as printed there.
    let json = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(f)).unwrap()).unwrap()
    };
    let readme =
        std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let (sudden, conical) = (
        json("frf-sudden/summary.json"),
        json("frf-conical/summary.json"),
    );
    let notch = |s: &serde_json::Value| {
        (
            s["notch"]["force_transmissibility"].as_f64().unwrap(),
            s["notch"]["frequency_hz"].as_f64().unwrap(),
            s["isolation_frequency_hz"].as_f64().unwrap(),
        )
    };
    let ((ds, fs, fas), (dc, fc, fac)) = (notch(&sudden), notch(&conical));
    // Every row carries the log-law k-epsilon's answer beside SST's, on its own log-layer mesh.
    for port in ["sudden", "conical"] {
        let table = json(&format!("{port}/damping.json"));
        assert_eq!(table["model"], "k-omega-sst", "{port}");
        for row in table["rows"].as_array().unwrap() {
            let spread = &row["model_spread"];
            assert_eq!(spread["model"], "k-epsilon", "{port}: {row}");
            assert!(
                spread["damping_n_s_m"].as_f64().unwrap() > 0.0,
                "{port}: {row}"
            );
        }
    }
    let l_eq = json("conical/damping.json")["port"]["hydraulic"]["port_length_m"]
        .as_f64()
        .unwrap();
    for figure in [
        format!("|F_o/F_0| = {ds:.3} sudden at {fs:.1} Hz"),
        format!("{dc:.3} conical at {fc:.1} Hz"),
        format!("({l_eq:.3} m against 0.205 m)"),
        format!("(f_a {fac:.1} Hz against {fas:.1} Hz)"),
    ] {
        assert!(
            readme.contains(&figure),
            "README lacks the run's {figure:?}"
        );
    }
    let shift = |way: &str| {
        let f = |tag: &str| {
            json(&format!("frf-{way}-{tag}/summary.json"))["notch"]["frequency_hz"]
                .as_f64()
                .unwrap()
        };
        100.0 * (1.0 - f("oscillating") / f("quasi-steady"))
    };
    let (ss, sc) = (shift("sudden"), shift("conical"));
    assert!(
        readme.contains(&format!("{ss:.0} % (sudden) and {sc:.1} % (conical) lower")),
        "README's oscillating-flow notch shifts are not {ss:.1} % and {sc:.1} %"
    );
    // Each sub-folder is a set of its own, and the run's manifest lists every file below it.
    let (complete, names) = common::manifest_names(&out);
    assert!(complete);
    for f in [
        "sudden/manifest.json",
        "frf-conical/manifest.json",
        "report.md",
    ] {
        assert!(names.iter().any(|n| n == f), "manifest.json lacks {f}");
    }
    for f in [
        "sudden/damping.csv",
        "conical/damping.csv",
        "frf-sudden/frf.csv",
        "frf-conical/summary.json",
        "frf-sudden-oscillating/frf.csv",
        "frf-conical-quasi-steady/summary.json",
        "force-transmissibility.svg",
        "alpha31.svg",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
}

#[test]
fn shipped_spring_table_is_the_built_in_appendix_g_data() {
    let model = case_text("screen-absorber.toml");
    let csv = format!("{}/cases/spring-55-shore-a.csv", env!("CARGO_MANIFEST_DIR"));
    let from_file = model.replace("table = \"appendix-g\"", &format!("table = \"{csv}\""));
    let (code_a, err_a, a) = frf(&scratch("spring-a"), &model, None);
    let (code_b, err_b, b) = frf(&scratch("spring-b"), &from_file, None);
    assert!(code_a == 0 && code_b == 0, "{err_a} {err_b}");
    assert_eq!(a["isolation_frequency_hz"], b["isolation_frequency_hz"]);
    assert_eq!(a["notch"], b["notch"]);
}

/// A hand-made table of F = c_q v|v| at `velocities`, written alone in its own folder (no
/// manifest: read as a hand-made table), with `converged` per row.
fn hand_table(dir: &Path, velocities: &[f64], converged: &[bool], sign: f64) -> PathBuf {
    let folder = dir.join("table");
    std::fs::create_dir_all(&folder).unwrap();
    let mut csv = String::from(
        "velocity_m_s,dp_inlet_pa,dp_outlet_pa,dp_total_pa,force_z_n,damping_n_s_m,converged\n",
    );
    for (v, ok) in velocities.iter().zip(converged) {
        let f = sign * 2.0e5 * v * v.abs();
        let dp = f / 3.8e-4;
        csv.push_str(&format!(
            "{v},{},{},{dp},{f},{},{ok}\n",
            0.4 * dp,
            0.6 * dp,
            f / v
        ));
    }
    let path = folder.join("damping.csv");
    std::fs::write(&path, csv).unwrap();
    path
}

#[test]
fn frf_refuses_tables_no_port_gives_and_warns_of_a_notch_out_of_range() {
    let model = case_text("screen-absorber.toml");
    let v = [0.005, 0.01, 0.02, 0.05, 0.1];
    // One unconverged row: refused, naming the flag that leaves it out.
    let dir = scratch("refuse-unconverged");
    let table = hand_table(&dir, &v, &[true, true, false, true, true], 1.0);
    let (code, err, _) = frf(&dir, &model, Some(&table));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--skip-unconverged") && err.contains("0.02"),
        "{err}"
    );
    // With the flag the row is left out with a warning and the FRF is written.
    let path = dir.join("model.toml");
    let o = Command::new(BIN)
        .args([
            "frf",
            path.to_str().unwrap(),
            "--damping",
            table.to_str().unwrap(),
        ])
        .args([
            "--skip-unconverged",
            "--out",
            dir.join("skipped").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("0.02 m/s did not converge"), "{err}");
    // Every row unconverged: said so, not "0 rows with distinct non-zero |velocity|".
    let dir = scratch("refuse-all-unconverged");
    let table = hand_table(&dir, &v, &[false; 5], 1.0);
    let (code, err, _) = frf(&dir, &model, Some(&table));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("all 5 rows have converged = false"), "{err}");
    // A force against the flow: a sign error, refused.
    let dir = scratch("refuse-flipped");
    let table = hand_table(&dir, &v, &[true; 5], -1.0);
    let (code, err, _) = frf(&dir, &model, Some(&table));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("negative damping"), "{err}");
    // A sweep that stops below the isolation frequency (21.2 Hz) warns that it has no notch.
    let dir = scratch("notch-out-of-range");
    let low = model.replace("stop_hz = 40.0", "stop_hz = 15.0");
    let (code, err, s) = frf(&dir, &low, None);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("lies outside the swept"), "{err}");
    assert!(s["isolation_frequency_hz"].as_f64().unwrap() > 15.0);
    // A misspelled [hydraulic] key is refused, naming the section.
    let dir = scratch("hydraulic-typo");
    let typo = model.replace("port_length_m = 0.205", "port_lenght_m = 0.205");
    let (code, err, _) = frf(&dir, &typo, None);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("[hydraulic]") && err.contains("port_lenght_m"),
        "{err}"
    );
}

/// A three-velocity laminar sweep of designer port `i` of the battery generator (not a seed
/// port) into `dir/sweep`; its damping.csv.
fn designer_sweep(dir: &Path, i: usize) -> PathBuf {
    designer_sweep_at(dir, i, &[0.5, 1.0, 1.5]).0
}

/// [`designer_sweep`] at `factors` of the port's laminar velocity (negative: reverse flow):
/// (its damping.csv, the sweep's stderr).
fn designer_sweep_at(dir: &Path, i: usize, factors: &[f64]) -> (PathBuf, String) {
    use portdamp::validate::battery::{self, Point};
    let port = &battery::designer_ports(battery::SEED, battery::PORTS)[i];
    let point = Point::laminar_closed(i);
    let v = port.velocity(&point);
    let list: Vec<String> = factors.iter().map(|f| format!("{:.8}", f * v)).collect();
    let case = port.case_toml(&point).replace(
        "[flow]\n",
        &format!("[flow]\nvelocities = [{}]\n", list.join(", ")),
    ) + "[mesh]\nradial_cells = 8\n";
    std::fs::write(dir.join("sweep.toml"), case).unwrap();
    let out = dir.join("sweep");
    let o = Command::new(BIN)
        .args(["sweep", dir.join("sweep.toml").to_str().unwrap(), "--quiet"])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    (out.join("damping.csv"), err)
}

/// The model file `model` with its `[hydraulic]` table replaced by `port` (damping.json's
/// `port.hydraulic` record).
fn with_hydraulic(model: &str, port: &serde_json::Value) -> String {
    let start = model.find("\n[hydraulic]").unwrap() + 1;
    let end = start + model[start..].find("\n[spring]").unwrap() + 1;
    let f = |k: &str| port[k].as_f64().unwrap();
    format!(
        "{}[hydraulic]\nreservoir_diameter_m = {:?}\nport_diameter_m = {:?}\nport_length_m = {:?}\ndensity_kg_m3 = {:?}\n{}",
        &model[..start],
        f("reservoir_diameter_m"),
        f("port_diameter_m"),
        f("port_length_m"),
        f("density_kg_m3"),
        &model[end..]
    )
}

#[test]
fn a_table_of_another_port_is_refused_unless_the_user_says_which_port_wins() {
    let dir = scratch("port-from");
    let table = designer_sweep(&dir, 3);
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(table.with_file_name("damping.json")).unwrap(),
    )
    .unwrap();
    let port = &json["port"]["hydraulic"];
    let f = |k: &str| port[k].as_f64().unwrap();
    // m_B = rho pi d^2 / 4 L_eq and R/r = (D/d)^2 of the recorded port, against the screen
    // model's [hydraulic] (the seed port: 1000 kg/m^3, d 0.022 m, L 0.205 m, D 0.160 m).
    let table_mass = f("density_kg_m3") * std::f64::consts::PI / 4.0
        * f("port_diameter_m").powi(2)
        * f("port_length_m");
    let model_mass = 1000.0 * std::f64::consts::PI / 4.0 * 0.022f64.powi(2) * 0.205;
    assert!(
        common::rel(table_mass, model_mass).abs() > 0.01,
        "premise: the designer port is not the seed's ({table_mass} kg)"
    );
    let model = case_text("screen-absorber.toml");
    let run = |tag: &str, model: &str, extra: &[&str]| {
        let sub = dir.join(tag);
        std::fs::create_dir_all(&sub).unwrap();
        let path = sub.join("model.toml");
        std::fs::write(&path, model).unwrap();
        let mut cmd = Command::new(BIN);
        cmd.args(["frf", path.to_str().unwrap(), "--damping"])
            .arg(&table)
            .args(["--out", sub.join("out").to_str().unwrap()])
            .args(extra);
        let o = cmd.output().unwrap();
        let summary: serde_json::Value = std::fs::read_to_string(sub.join("out/summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or(serde_json::Value::Null);
        let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
        (o.status.code(), text(&o.stdout), text(&o.stderr), summary)
    };
    // Unsaid: refused, naming both ports' masses and the flag.
    let (code, _, err, _) = run("refused", &model, &[]);
    assert_eq!(code, Some(2), "{err}");
    for needle in [
        format!("{table_mass:.5} kg"),
        format!("{model_mass:.5} kg"),
        "--port-from".to_string(),
    ] {
        assert!(err.contains(&needle), "{needle} in: {err}");
    }
    // The isolation frequency a model file of either port gives, without any table.
    let own_fa = |tag: &str, text: &str| {
        let (code, err, s) = frf(&dir.join(tag), text, None);
        assert_eq!(code, 0, "{err}");
        s["isolation_frequency_hz"].as_f64().unwrap()
    };
    std::fs::create_dir_all(dir.join("model-port")).unwrap();
    std::fs::create_dir_all(dir.join("table-port")).unwrap();
    let model_fa = own_fa("model-port", &model);
    let table_fa = own_fa("table-port", &with_hydraulic(&model, port));
    assert!(
        common::rel(model_fa, table_fa).abs() > 1e-3,
        "premise: {model_fa} {table_fa}"
    );
    for (flag, fa, said) in [
        ("table", table_fa, "rests on the port of"),
        ("model", model_fa, "rests on the model file's port"),
    ] {
        let (code, out, err, s) = run(flag, &model, &["--port-from", flag]);
        assert_eq!(code, Some(0), "{err}");
        assert!(out.contains(said), "{out}");
        let got = s["isolation_frequency_hz"].as_f64().unwrap();
        assert!(
            common::rel(got, fa).abs() < 1e-9,
            "--port-from {flag}: {got} vs {fa}"
        );
    }
    // A model file stating the recorded port needs no flag.
    let (code, out, err, _) = run("same", &with_hydraulic(&model, port), &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("the one"), "{out}");
}

/// The x-axis tick labels of an SVG plot: (pixel x, value), from the middle-anchored numbers.
fn x_ticks(svg: &str) -> Vec<(f64, f64)> {
    svg.split("<text")
        .skip(1)
        .filter(|t| t.contains("text-anchor=\"middle\"") && !t.contains("rotate("))
        .filter_map(|t| {
            let x: f64 = t.split("x=\"").nth(1)?.split('"').next()?.parse().ok()?;
            let body = t.split_once('>')?.1.split("</text>").next()?.trim();
            Some((x, body.parse::<f64>().ok()?))
        })
        .collect()
}

#[test]
fn a_notch_on_extrapolated_spring_data_is_flagged_and_its_band_shaded() {
    let dir = scratch("spring-extrapolated");
    // The screen model with a short port (tuning near 50 Hz, above the measured spring's 5-40 Hz)
    // swept to 60 Hz, and as shipped (its notch inside the table).
    let model = case_text("screen-absorber.toml");
    let (a, b) = (
        model.find("\n[model.absorber]").unwrap(),
        model.find("\n[hydraulic]").unwrap(),
    );
    let short = format!("{}{}", &model[..a], &model[b..])
        .replace("port_length_m = 0.205", "port_length_m = 0.05")
        .replace("stop_hz = 40.0", "stop_hz = 60.0");
    let (code, err, s) = frf(&dir, &short, None);
    assert_eq!(code, 0, "{err}");
    let fa = s["isolation_frequency_hz"].as_f64().unwrap();
    let notch = s["notch"]["frequency_hz"].as_f64().unwrap();
    assert!(
        fa > 40.0 && notch > 40.0,
        "premise: tuned above the table ({fa}, {notch})"
    );
    assert_eq!(s["isolation_on_extrapolated_spring"], true);
    assert_eq!(s["notch_on_extrapolated_spring"], true);
    assert_eq!(s["spring_table_range_hz"], serde_json::json!([5.0, 40.0]));
    assert!(err.contains("rests on extrapolated spring data"), "{err}");
    // The band from the table's end to the plot's: its rectangle spans 40-60 Hz on the axis.
    let svg = std::fs::read_to_string(dir.join("out/force-transmissibility.svg")).unwrap();
    assert!(svg.contains("spring extrapolated (table 5-40 Hz)"));
    let ticks = x_ticks(&svg);
    let ((xa, fa_tick), (xb, fb_tick)) = (ticks[0], ticks[ticks.len() - 1]);
    let pixel = |f: f64| xa + (f - fa_tick) * (xb - xa) / (fb_tick - fa_tick);
    let band = svg
        .split("<rect")
        .skip(1)
        .find(|r| r.contains("opacity=\"0.18\"") && !r.contains("width=\"20\""))
        .expect("a shaded band");
    let attr = |k: &str| -> f64 {
        band.split(&format!(" {k}=\""))
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(
        (attr("x") - pixel(40.0)).abs() <= 1.5,
        "{band} vs {}",
        pixel(40.0)
    );
    assert!(
        (attr("x") + attr("width") - pixel(60.0)).abs() <= 1.5,
        "{band}"
    );
    // As shipped: inside the table, nothing flagged.
    let (code, err, s) = frf(&scratch("spring-inside"), &model, None);
    assert_eq!(code, 0, "{err}");
    assert_eq!(s["isolation_on_extrapolated_spring"], false);
    assert_eq!(s["notch_on_extrapolated_spring"], false);
    assert!(!err.contains("extrapolated spring"), "{err}");
}

/// A laminar sweep of designer port `i` at +-0.5, 1 and 1.5 times its laminar velocity into
/// `dir/sweep`: (its damping.csv, the sweep's stderr).
fn two_way_sweep(dir: &Path, i: usize) -> (PathBuf, String) {
    designer_sweep_at(dir, i, &[-1.5, -1.0, -0.5, 0.5, 1.0, 1.5])
}

/// `(c_lin, c_quad)` of the least-squares `F = c_lin v + c_quad v|v|` through `rows` (v, F),
/// by the 2 x 2 normal equations.
fn least_squares_law(rows: &[(f64, f64)]) -> (f64, f64) {
    let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(v, f) in rows {
        let (x1, x2) = (v, v * v.abs());
        a11 += x1 * x1;
        a12 += x1 * x2;
        a22 += x2 * x2;
        b1 += x1 * f;
        b2 += x2 * f;
    }
    let det = a11 * a22 - a12 * a12;
    ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det)
}

#[test]
fn an_asymmetric_table_with_one_reverse_speed_is_warned_of_its_odd_law() {
    // Designer port 2 (a 58-degree entry cone, a sudden exit) swept once in reverse: no law of
    // its own for that direction, so the warning says the odd law is used and what to sweep.
    let dir = scratch("asymmetric-one-reverse");
    let (table, err) = designer_sweep_at(&dir, 2, &[-1.0, 0.5, 1.0]);
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(table.with_file_name("damping.json")).unwrap(),
    )
    .unwrap();
    assert!(json["force_law_by_direction"].is_null());
    let a = &json["direction_asymmetry"];
    assert!(
        a["relative_difference"].as_f64().unwrap() > 0.1,
        "premise: the directions differ: {a}"
    );
    assert!(
        err.contains("the two flow directions differ")
            && err.contains("sweep at least two speeds in each direction"),
        "{err}"
    );
}

#[test]
fn an_asymmetric_port_gets_a_law_per_direction_and_a_warning() {
    // Designer port 2: a 58-degree entry cone and a sudden exit.
    let dir = scratch("asymmetric");
    let (table, err) = two_way_sweep(&dir, 2);
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(table.with_file_name("damping.json")).unwrap(),
    )
    .unwrap();
    // (velocity, force, damping) of each row.
    type Row = (f64, f64, f64);
    let rows: Vec<Row> = json["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let f = |k: &str| r[k].as_f64().unwrap();
            (f("velocity_m_s"), f("force_z_n"), f("damping_n_s_m"))
        })
        .collect();
    // Premise: c at the same |v| more than 10 % apart between the directions.
    let fwd: Vec<Row> = rows.iter().copied().filter(|r| r.0 > 0.0).collect();
    let rev: Vec<Row> = rows.iter().copied().filter(|r| r.0 < 0.0).collect();
    let apart = fwd
        .iter()
        .zip(rev.iter().rev())
        .map(|(f, r): (&Row, &Row)| (f.2 - r.2).abs() / f.2.min(r.2))
        .fold(0.0, f64::max);
    assert!(apart > 0.1, "premise: an asymmetric port ({apart})");
    assert!(
        err.contains("the two flow directions differ")
            && err.contains(&format!("{:.0} % apart", 100.0 * apart)),
        "{err}"
    );
    // Each direction's law is the least-squares law through its own rows.
    let by = &json["force_law_by_direction"];
    let mut laws = Vec::new();
    for (way, side) in [("forward", &fwd), ("reverse", &rev)] {
        let vf: Vec<(f64, f64)> = side.iter().map(|r| (r.0, r.1)).collect();
        let (a, b) = least_squares_law(&vf);
        let law = &by[way]["law"];
        let (ga, gb) = (
            law["linear_n_s_m"].as_f64().unwrap(),
            law["quadratic_n_s2_m2"].as_f64().unwrap(),
        );
        assert!(
            (ga - a).abs() < 1e-6 * (a.abs() + b.abs() * 1e-2),
            "{way}: c_lin {ga} vs {a}"
        );
        assert!((gb / b - 1.0).abs() < 1e-6, "{way}: c_quad {gb} vs {b}");
        laws.push((a, b));
    }
    // frf's describing function is the mean of the two laws' at every frequency's amplitude.
    let model = dir.join("model.toml");
    std::fs::write(&model, case_text("screen-absorber.toml")).unwrap();
    let o = Command::new(BIN)
        .args([
            "frf",
            model.to_str().unwrap(),
            "--damping",
            table.to_str().unwrap(),
        ])
        .args([
            "--port-from",
            "table",
            "--out",
            dir.join("frf").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("frf/frf.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (c_col, v_col) = (
        col("absorber_damping_n_s_m"),
        col("damper_velocity_amplitude_m_s"),
    );
    let df = |(a, b): (f64, f64), v: f64| a + 8.0 / (3.0 * std::f64::consts::PI) * b * v;
    for line in csv.lines().skip(1).step_by(100) {
        let x: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
        let want = 0.5 * (df(laws[0], x[v_col]) + df(laws[1], x[v_col]));
        assert!((x[c_col] / want - 1.0).abs() < 1e-6, "{line}: {want}");
    }
    // A port whose directions agree (designer port 5, Re_port 224) gets no warning.
    let dir = scratch("symmetric");
    let (_, err) = two_way_sweep(&dir, 5);
    assert!(!err.contains("directions differ"), "{err}");
}

/// The README's list of the default job's files (the block whose lines start `out/...: `)
/// against the files under `out`, point numbers written NN.
fn assert_readme_lists_the_files_of(out: &Path) {
    use std::collections::{BTreeMap, BTreeSet};
    let readme =
        std::fs::read_to_string(format!("{}/README.md", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let mut listed: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in readme
        .lines()
        .filter(|l| l.starts_with("out/") && l.contains(": "))
    {
        let (folders, files) = line.split_once(": ").unwrap();
        let files: BTreeSet<String> = match files.strip_prefix("(the same as ") {
            Some(other) => listed[&format!("out/{}", other.trim_end_matches(')'))].clone(),
            None => files.split_whitespace().map(str::to_string).collect(),
        };
        for f in folders.split(", ") {
            let f = if f.starts_with("out/") {
                f.to_string()
            } else {
                format!("out/{f}")
            };
            listed.insert(f, files.clone());
        }
    }
    assert!(listed.len() >= 8, "README's file list: {listed:?}");
    let numbered = |name: &str| {
        let digits: String = name.chars().filter(char::is_ascii_digit).collect();
        if name.contains('-')
            && digits.len() == 2
            && name
                .split('-')
                .nth(1)
                .is_some_and(|t| t.starts_with(&digits))
        {
            name.replacen(&digits, "NN", 1)
        } else {
            name.to_string()
        }
    };
    let mut written: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut walk = vec![out.to_path_buf()];
    while let Some(d) = walk.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if e.file_type().unwrap().is_dir() {
                walk.push(e.path());
            } else if !name.starts_with('.') {
                let rel = d.strip_prefix(out).unwrap().to_string_lossy().into_owned();
                let key = if rel.is_empty() {
                    "out/".to_string()
                } else {
                    format!("out/{rel}/")
                };
                written.entry(key).or_default().insert(numbered(&name));
            }
        }
    }
    assert_eq!(
        listed, written,
        "README's list against the files portdamp run writes"
    );
}

/// The numbered labels of the axis whose labels share one coordinate (`by_x`: the y axis, whose
/// labels share x), as numbers.
fn axis_labels(numbers: &[(f64, f64, String)], by_x: bool) -> Vec<f64> {
    let key = |n: &(f64, f64, String)| if by_x { n.0 } else { n.1 };
    let most = numbers
        .iter()
        .map(key)
        .max_by_key(|k| numbers.iter().filter(|n| key(n) == *k).count());
    numbers
        .iter()
        .filter(|n| Some(key(n)) == most)
        .map(|n| n.2.parse().unwrap())
        .collect()
}

#[test]
fn plots_number_their_log_axes_between_decades_round_and_keep_legends_off_the_curves() {
    let dir = scratch("plots");
    let (table, _) = designer_sweep_at(&dir, 5, &[-1.0, -0.5, 0.5, 1.0]);
    let sweep = table.parent().unwrap().to_path_buf();
    let model = std::fs::read_to_string(format!(
        "{}/cases/screen-absorber.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let (code, err, _) = frf(&dir, &model, None);
    assert_eq!(code, 0, "{err}");
    // (file, x axis logarithmic, y axis logarithmic)
    let plots = [
        (sweep.join("damping-loglog.svg"), true, true),
        (sweep.join("pressure-drop-loglog.svg"), true, true),
        (sweep.join("damping.svg"), false, false),
        (sweep.join("pressure-drop.svg"), false, false),
        (dir.join("out/force-transmissibility.svg"), false, true),
        (dir.join("out/alpha11.svg"), false, true),
    ];
    for (file, log_x, log_y) in plots {
        let svg = std::fs::read_to_string(&file).unwrap();
        let numbers = common::svg_numbers(&svg);
        for (_, _, text) in &numbers {
            // As a reader writes a number: no "20000.0", no float noise.
            assert!(
                !text.ends_with(".0") && text.len() <= 8,
                "{}: tick label {text:?}",
                file.display()
            );
        }
        for (by_x, log) in [(false, log_x), (true, log_y)] {
            let labels = axis_labels(&numbers, by_x);
            // A tick at zero reads 0, not the axis' float noise (6.94e-18).
            let top = labels.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                labels.iter().all(|v| *v == 0.0 || v.abs() > 1e-6 * top),
                "{}: {labels:?}",
                file.display()
            );
            assert!(
                labels.len() >= 3,
                "{}: {} axis numbered at {labels:?} only",
                file.display(),
                if by_x { "y" } else { "x" }
            );
            // A log axis is numbered between its decades too, so a value can be read off it.
            if log {
                assert!(
                    labels
                        .iter()
                        .any(|v| (v.log10() - v.log10().round()).abs() > 1e-6),
                    "{}: log axis numbered at powers of ten only: {labels:?}",
                    file.display()
                );
            }
        }
        let (legend, curves) = common::svg_legend_and_curves(&svg);
        // Nothing was solved at rest: no line joins the two directions across x' = 0.
        if !log_x && file.starts_with(&sweep) {
            let row = numbers
                .iter()
                .map(|n| n.1)
                .max_by_key(|y| numbers.iter().filter(|n| n.1 == *y).count());
            let zero = numbers
                .iter()
                .find(|n| n.2 == "0" && Some(n.1) == row)
                .map(|n| n.0)
                .expect("an x label at 0");
            for c in &curves {
                for s in c.windows(2) {
                    assert!(
                        (s[0].0 - zero) * (s[1].0 - zero) >= 0.0,
                        "{}: a line crosses x' = 0 from {:?} to {:?}",
                        file.display(),
                        s[0],
                        s[1]
                    );
                }
            }
        }
        let legend = legend.unwrap_or_else(|| panic!("{}: no legend", file.display()));
        // One entry per thing drawn: no label twice.
        let mut entries: Vec<String> = common::svg_texts(&svg)
            .into_iter()
            .filter(|t| t.0 > legend[0] && t.0 < legend[2] && t.1 > legend[1] && t.1 < legend[3])
            .map(|t| t.2)
            .collect();
        let n = entries.len();
        entries.sort();
        entries.dedup();
        assert_eq!(entries.len(), n, "{}: legend {entries:?}", file.display());
        assert!(!curves.is_empty(), "{}: no curves", file.display());
        assert!(
            !common::crosses(legend, &curves),
            "{}: the legend {legend:?} covers a curve",
            file.display()
        );
    }
}

#[test]
fn png_writes_each_plot_beside_its_svg_with_its_text_set() {
    use resvg::tiny_skia::Pixmap;
    let dir = scratch("png");
    let model = format!("{}/cases/screen-absorber.toml", env!("CARGO_MANIFEST_DIR"));
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["frf", &model, "--png", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, listed) = common::manifest_names(&out);
    let svgs: Vec<String> = listed
        .iter()
        .filter(|n| n.ends_with(".svg"))
        .cloned()
        .collect();
    assert!(!svgs.is_empty());
    for svg in svgs {
        let png = svg.replace(".svg", ".png");
        assert!(listed.contains(&png), "the set lists no {png}");
        let pixmap = Pixmap::decode_png(&std::fs::read(out.join(&png)).unwrap()).unwrap();
        // Twice the SVG's 800x560, for slides.
        assert_eq!((pixmap.width(), pixmap.height()), (1600, 1120), "{png}");
        // The title is set: dark pixels in its band (the SVG centres it 21 px from the top).
        let dark = (30..80)
            .flat_map(|y| (400..1200).map(move |x| (x, y)))
            .filter(|&(x, y)| pixmap.pixel(x, y).is_some_and(|p| p.red() < 128))
            .count();
        assert!(dark > 100, "{png}: {dark} dark pixels in the title band");
    }
}
