//! Oscillating flow: the periodic solve against Womersley's analytic pipe impedance, its observed
//! orders of accuracy, and the oscillate command's limits and files.

use portdamp::validate::womersley;

#[test]
fn womersley_impedance_within_one_percent_at_alpha_1_5_20() {
    for alpha in [1.0, 5.0, 20.0] {
        let (z, exact, _, repeating) = womersley::run(alpha, 16, 64).unwrap();
        assert!(repeating, "alpha {alpha}: the cycles did not repeat");
        let magnitude = z.norm() / exact.norm() - 1.0;
        let phase = z.arg() / exact.arg() - 1.0;
        assert!(
            magnitude.abs() < 0.01 && phase.abs() < 0.01,
            "alpha {alpha}: |Z| off by {magnitude:.2e}, arg Z by {phase:.2e}"
        );
    }
}

#[test]
fn womersley_impedance_converges_at_second_order_in_time_and_space() {
    for c in womersley::order_checks().unwrap() {
        assert!(
            c.pass,
            "{}: {} = {:.3} (formal 2)",
            c.case, c.quantity, c.computed
        );
    }
}

mod common;

use portdamp::case::Case;
use portdamp::oscillation::{self, Oscillation};
use portdamp::validate::battery::{self, Point};
use std::f64::consts::PI;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

/// A designer port of the committed battery (laminar, closed ends) the oscillation was not tuned
/// on: b16-01 is square-edged at both ends, b16-03 coned at both (32 and 11 degrees).
fn designer_port(i: usize) -> Case {
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let point = Point::laminar_closed(i);
    Case::from_toml(&ports[i].case_toml(&point)).unwrap()
}

/// The drive of `case` at Womersley number `wo` and Keulegan-Carpenter number `kc` on its bore.
fn drive(case: &Case, wo: f64, kc: f64, steps: usize) -> Oscillation {
    let d = case.port_diameter_m;
    let omega = wo * wo * case.fluid.nu() / (0.25 * d * d);
    Oscillation {
        frequency_hz: omega / (2.0 * PI),
        amplitude_m: kc * d / (2.0 * PI * oscillation::area_ratio(case)),
        steps_per_cycle: steps,
        max_cycles: oscillation::MAX_CYCLES,
        phases: 0,
        probe_planes_m: None,
        outer_tolerance: oscillation::OUTER_TOLERANCE,
        outer_correctors: oscillation::OUTER_CORRECTORS,
    }
}

#[test]
fn at_low_womersley_number_and_large_stroke_c_eq_is_the_steady_tables() {
    // Wo = 1.5: the viscous layer fills the bore within a fifth of a cycle, and a stroke of 100
    // bore diameters lets each jet form: the flow passes through the steady states, so c_eq is
    // the steady table's energy-equivalent damping (the 5 %).
    for i in [1, 3] {
        let case = designer_port(i);
        let o = drive(&case, 1.5, 100.0, 64);
        let u = o.amplitude_m * 2.0 * PI * o.frequency_hz;
        let speeds: Vec<f64> = oscillation::QUASI_STEADY_FRACTIONS
            .iter()
            .map(|f| f * u)
            .collect();
        let (table, _) = oscillation::steady_table(&case, &speeds).unwrap();
        let s = oscillation::oscillate(&case, &o, Some(&table), |_| {})
            .unwrap()
            .summary;
        assert!(s.cycles_repeat, "port {i}: cycles did not repeat");
        let ratio = s.c_eq_ratio_to_quasi_steady.unwrap();
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "port {i}: c_eq / quasi-steady = {ratio}"
        );
    }
}

#[test]
fn at_high_womersley_number_and_small_stroke_l_eq_tends_to_potential_flows() {
    // KC = 0.1: no jet forms; the Stokes layers (sqrt(2) / Wo of the radius) are all that
    // separates the flow from potential flow, so L_eq approaches the inviscid value (non-orthogonal
    // corrected Laplace solve on the same mesh) as Wo grows.
    for i in [1, 3] {
        let case = designer_port(i);
        let gap = |wo: f64| {
            let s = oscillation::oscillate(&case, &drive(&case, wo, 0.1, 64), None, |_| {})
                .unwrap()
                .summary;
            assert!(s.cycles_repeat, "port {i} Wo {wo}: cycles did not repeat");
            s.equivalent_length_m / s.potential_flow_equivalent_length_m - 1.0
        };
        let (g100, g400) = (gap(100.0), gap(400.0));
        assert!(
            g100 > 0.0 && g100 < 0.03,
            "port {i}: L_eq {g100:+.4} off potential flow at Wo 100"
        );
        assert!(
            g400 > 0.0 && g400 < 0.6 * g100,
            "port {i}: L_eq {g400:+.4} off potential flow at Wo 400 (Wo 100: {g100:+.4})"
        );
    }
}

fn run(args: &[&str]) -> (i32, String) {
    let o = Command::new(BIN).args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn oscillate_writes_the_history_the_summary_the_loop_and_the_phases() {
    let dir = common::scratch("oscillation", "files");
    let case = dir.join("case.toml");
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let point = Point::laminar_closed(5);
    std::fs::write(&case, ports[5].case_toml(&point)).unwrap();
    let out = dir.join("out");
    let (code, err) = run(&[
        "oscillate",
        case.to_str().unwrap(),
        "--frequency",
        "0.5",
        "--amplitude",
        "2e-3",
        "--steps-per-cycle",
        "32",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // The folder is a complete set: its manifest lists the phase fields under phases/.
    let (complete, listed) = common::manifest_names(&out);
    assert!(complete);
    for f in [
        "oscillate.json",
        "history.csv",
        "phases.pvd",
        "phases/fields-00.vtu",
    ] {
        assert!(
            listed.iter().any(|n| n == f),
            "manifest lacks {f}: {listed:?}"
        );
    }
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let head: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    for column in [
        "time_s",
        "velocity_m_s",
        "dp_static_pa",
        "dp_total_pa",
        "force_z_n",
    ] {
        assert!(
            head.contains(&column),
            "history.csv lacks {column}: {head:?}"
        );
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("oscillate.json")).unwrap())
            .unwrap();
    for key in [
        "frequency_hz",
        "amplitude_m",
        "cycles",
        "cycle_energy_change",
        "dissipated_energy_j",
        "c_eq_n_s_m",
        "equivalent_length_m",
        "quasi_steady_c_eq_n_s_m",
        "womersley_number",
        "keulegan_carpenter_number",
    ] {
        assert!(
            json[key].as_f64().is_some_and(f64::is_finite),
            "oscillate.json: {key} = {}",
            json[key]
        );
    }
    // One row per time step; velocity = X w cos(w t), the relative motion's derivative.
    let cycles = json["cycles"].as_u64().unwrap() as usize;
    assert_eq!(history.lines().count(), 1 + 32 * cycles);
    let w = 2.0 * PI * 0.5;
    for line in history.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!((v[2] - 2e-3 * w * (w * v[0]).cos()).abs() < 1e-12, "{line}");
    }
    // c_eq is the energy per cycle over pi w X^2 (its definition).
    let e = json["dissipated_energy_j"].as_f64().unwrap();
    let c = json["c_eq_n_s_m"].as_f64().unwrap();
    assert!((c / (e / (PI * w * 4e-6)) - 1.0).abs() < 1e-12);
    let pvd = std::fs::read_to_string(out.join("phases.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), oscillation::PHASES);
    for f in [
        "loop.svg",
        "force-history.svg",
        "quasi-steady.csv",
        "phases/fields-00.vtu",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The loop's legend lies clear of the loop and the quasi-steady curve.
    for f in ["loop.svg", "force-history.svg"] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        let (legend, curves) = common::svg_legend_and_curves(&svg);
        let legend = legend.expect("a legend");
        assert!(
            !common::crosses(legend, &curves),
            "{f}: the legend covers a curve"
        );
    }
}

#[test]
fn bad_drives_and_wall_functions_are_refused_with_exit_code_2() {
    let case = format!("{}/cases/seed-sudden.toml", env!("CARGO_MANIFEST_DIR"));
    let out = common::scratch("oscillation", "bad");
    let out = out.to_str().unwrap();
    for (args, key) in [
        (
            vec![
                "--frequency",
                "-5",
                "--amplitude",
                "1e-4",
                "--model",
                "k-omega-sst",
            ],
            "--frequency",
        ),
        (
            vec![
                "--frequency",
                "20",
                "--amplitude",
                "0",
                "--model",
                "k-omega-sst",
            ],
            "--amplitude",
        ),
        (
            vec![
                "--frequency",
                "20",
                "--amplitude",
                "1e-4",
                "--model",
                "k-epsilon",
            ],
            "flow.model",
        ),
        (
            vec![
                "--frequency",
                "20",
                "--amplitude",
                "1e-4",
                "--model",
                "k-omega",
            ],
            "flow.model",
        ),
        (
            vec!["--amplitude", "1e-4", "--model", "laminar"],
            "--frequency",
        ),
    ] {
        let mut all = vec!["oscillate", case.as_str(), "--out", out, "--quiet"];
        all.extend(args.iter().copied());
        let (code, err) = run(&all);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
    }
    assert!(!std::path::Path::new(out).join("oscillate.json").exists());
}

/// The pimpleFoam export of an oscillation runs the drive `portdamp oscillate` runs, on its mesh:
/// the moving patches at `U = X w cos(w t')` with `t' = t + T/4` (a sine of amplitude `-X w` in
/// OpenFOAM's clock), the step `T / steps` for `cycles` periods, backward differencing, and the
/// oscillation's Stokes-layer mesh rather than the steady one.
#[test]
fn the_oscillating_openfoam_export_runs_the_same_drive_on_the_same_mesh() {
    let dir = common::scratch("oscillation", "export");
    let case_file = dir.join("case.toml");
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let point = Point::laminar_closed(3);
    std::fs::write(&case_file, ports[3].case_toml(&point)).unwrap();
    let case = Case::from_toml(&ports[3].case_toml(&point)).unwrap();
    let o = drive(&case, 100.0, 2.0, 64);
    let w = 2.0 * PI * o.frequency_hz;
    let (f, x) = (o.frequency_hz.to_string(), o.amplitude_m.to_string());
    let cells = |out: &std::path::Path| -> usize {
        let owner = std::fs::read_to_string(out.join("constant/polyMesh/owner")).unwrap();
        let at = owner.find("nCells:").unwrap() + "nCells:".len();
        owner[at..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let periodic = dir.join("periodic");
    let (code, err) = run(&[
        "export-openfoam",
        case_file.to_str().unwrap(),
        "--frequency",
        &f,
        "--amplitude",
        &x,
        "--cycles",
        "3",
        "--steps-per-cycle",
        "64",
        "--out",
        periodic.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let steady = dir.join("steady");
    let u = o.amplitude_m * w;
    let (code, err) = run(&[
        "export-openfoam",
        case_file.to_str().unwrap(),
        "--velocity",
        &u.to_string(),
        "--out",
        steady.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let value = |text: &str, key: &str| -> f64 {
        let line = text.lines().find(|l| l.starts_with(key)).unwrap();
        line[key.len()..]
            .trim()
            .trim_end_matches(';')
            .parse()
            .unwrap()
    };
    let control = std::fs::read_to_string(periodic.join("system/controlDict")).unwrap();
    assert!(control.contains("application     pimpleFoam;"));
    let dt = value(&control, "deltaT");
    assert!(
        (dt * o.frequency_hz * 64.0 - 1.0).abs() < 1e-12,
        "deltaT {dt}"
    );
    let end = value(&control, "endTime");
    assert!((end * o.frequency_hz - 3.0).abs() < 1e-12, "endTime {end}");
    let schemes = std::fs::read_to_string(periodic.join("system/fvSchemes")).unwrap();
    assert!(schemes.contains("default         backward;"));
    // Closed ends: both plugs and the sleeve move; the sine's scale is -X w along z.
    let u_file = std::fs::read_to_string(periodic.join("0/U")).unwrap();
    let scales: Vec<f64> = u_file
        .lines()
        .filter_map(|l| l.trim().strip_prefix("scale           constant (0 0 "))
        .map(|v| v.trim_end_matches(");").parse().unwrap())
        .collect();
    assert_eq!(scales.len(), 3, "{u_file}");
    for v in scales {
        assert!((v / -u - 1.0).abs() < 1e-12, "scale {v} against {}", -u);
    }
    let mesh = oscillation::oscillation_mesh(&case, u, w).unwrap();
    assert_eq!(cells(&periodic), mesh.n_cells());
    assert!(
        cells(&periodic) > cells(&steady),
        "the Stokes layer at Wo 100 needs thinner wall cells than the steady mesh"
    );
}

#[test]
fn a_bad_oscillating_export_exits_2_naming_the_option_and_writes_nothing() {
    let dir = common::scratch("oscillation", "export-bad");
    let out = dir.join("out");
    let case = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/seed-sudden.toml");
    for (args, needle) in [
        (["--frequency", "0", "--amplitude=1e-4"], "--frequency = 0"),
        (
            ["--frequency", "20", "--amplitude=-1e-4"],
            "--amplitude = -0.0001",
        ),
    ] {
        let mut all = vec!["export-openfoam", case];
        all.extend(args);
        all.extend(["--out", out.to_str().unwrap()]);
        let (code, err) = run(&all);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(needle), "{err}");
        assert!(!out.exists(), "files written for bad input");
    }
}

/// The Stokes-layer limit's constant against Womersley's exact pipe impedance: in a straight
/// pipe the potential flow slips past the wall at the bulk velocity everywhere, so the limit is
/// `c = (rho w delta / 2) 2 pi a L` and Womersley's resistance `Re Z (pi a^2)^2 L` tends to it as
/// `1 / alpha`: the wall's curvature, `delta / a = sqrt(2) / alpha`, is the next order, so the
/// relative gap is below a few over alpha and halves when alpha doubles.
#[test]
fn the_stokes_layer_limit_is_womersleys_pipe_resistance_at_high_alpha() {
    let case = common::case("pipe-laminar.toml");
    let (a, nu, rho) = (0.005, case.fluid.nu(), case.fluid.density_kg_m3);
    let mut gaps = Vec::new();
    for alpha in [50.0, 100.0] {
        let w = alpha * alpha * nu / (a * a);
        let u = 0.01;
        let mesh = oscillation::oscillation_mesh(&case, u, w).unwrap();
        let mut solver = portdamp::pipeline::solver_on_mesh(&case, mesh, u).unwrap();
        let limit = oscillation::stokes_layer_limit(&case, &mut solver, u, w, 4).unwrap();
        let z = portdamp::validate::womersley::impedance(a, w, rho, nu);
        let exact = z.re * (PI * a * a).powi(2) * case.outline.z_max();
        let gap = limit.c_eq_n_s_m / exact - 1.0;
        assert!(gap.abs() < 3.0 / alpha, "alpha {alpha}: {gap:.3e}");
        gaps.push(gap);
    }
    let ratio = gaps[1] / gaps[0];
    assert!((0.4..0.6).contains(&ratio), "gap ratio {ratio}: {gaps:?}");
}

/// The inertance the high-frequency limit tends to holds the bore's end effects: extrapolated
/// to an unconfined reservoir, the potential flow's end correction of a square-edged bore is the
/// flanged pipe's 0.8216 a (Norris & Sheng 1989), and it grows towards it as the reservoir widens.
#[test]
fn the_potential_flow_end_correction_is_the_flanged_pipes() {
    use portdamp::validate::end_correction::{self, FLANGED_END_CORRECTION};
    let c = [10.0, 20.0, 40.0].map(|ratio| end_correction::end_correction(ratio, 8).unwrap().0);
    assert!(
        c[0] < c[1] && c[1] < c[2] && c[2] < FLANGED_END_CORRECTION,
        "{c:?}"
    );
    let c0 = end_correction::extrapolated(c);
    assert!(
        (c0 / FLANGED_END_CORRECTION - 1.0).abs() < 0.01,
        "unconfined {c0} against {FLANGED_END_CORRECTION} ({c:?})"
    );
}

/// A thin orifice's resistance against the correlation of measured orifice impedance (oil, water
/// and air; J. Acoust. Soc. Am. 60, 1390, 1976): independent of `d / sqrt(nu / w)` above 10, and
/// linear below `V / sqrt(nu w) = 3` but not above it (an onset read as a 10 % departure, at a
/// third and three times the published one). The full `validate` adds the end correction's onset.
#[test]
fn a_thin_orifice_resistance_turns_nonlinear_where_measured() {
    use portdamp::validate::orifice::{solve, ONSET_DEPARTURE, RESISTANCE_ONSET};
    let linear = solve(30.0, 0.1).expect("d/delta 30, linear");
    let thin_layers = solve(300.0, 0.1).expect("d/delta 300, linear");
    let ratio = thin_layers.resistance / linear.resistance;
    assert!(
        (ratio - 1.0).abs() <= ONSET_DEPARTURE,
        "R/(rho sqrt(nu w)) at d/delta 300 over 30: {ratio:.4}"
    );
    let below = solve(30.0, RESISTANCE_ONSET / 3.0).expect("a third of the onset");
    let above = solve(30.0, 3.0 * RESISTANCE_ONSET).expect("three times the onset");
    let (b, a) = (
        below.resistance / linear.resistance - 1.0,
        above.resistance / linear.resistance - 1.0,
    );
    assert!(
        b <= ONSET_DEPARTURE,
        "R departs by {b:+.4} at V/sqrt(nu w) 1"
    );
    assert!(
        a >= ONSET_DEPARTURE,
        "R departs by only {a:+.4} at V/sqrt(nu w) 9"
    );
}

#[test]
fn oscillate_gives_one_verdict_on_stdout_and_a_line_per_cycle_with_its_energy() {
    let dir = common::scratch("oscillation", "verdict");
    let case = dir.join("case.toml");
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    std::fs::write(&case, ports[5].case_toml(&Point::laminar_closed(5))).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["oscillate", case.to_str().unwrap(), "--frequency", "0.5"])
        .args([
            "--amplitude",
            "2e-3",
            "--steps-per-cycle",
            "32",
            "--cycles",
            "5",
            "--no-quasi-steady",
        ])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    );
    assert!(o.status.success(), "{stderr}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("oscillate.json")).unwrap())
            .unwrap();
    let energies: Vec<f64> = json["cycle_energy_j"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.as_f64().unwrap())
        .collect();
    // The verdict from the cycles themselves: repeated, and the last 4 cycles' energies after
    // the start-up cycle within 0.5 % of the last one's.
    let after = &energies[1..];
    let last4 = &after[after.len().saturating_sub(4)..];
    let spread = (last4.iter().cloned().fold(f64::MIN, f64::max)
        - last4.iter().cloned().fold(f64::MAX, f64::min))
        / energies.last().unwrap().abs();
    // A period-2 flow's spread is its alternation, not scatter.
    let period_two = json["repeat_period_cycles"].as_u64() == Some(2);
    let periodic = json["cycles_repeat"].as_bool().unwrap()
        && (period_two || after.len() < 2 || spread <= 5e-3);
    assert_eq!(json["periodic"].as_bool(), Some(periodic), "{json}");
    let verdicts: Vec<&str> = stdout.lines().filter(|l| l.contains(" cycles (")).collect();
    assert_eq!(verdicts.len(), 1, "one verdict on stdout: {stdout}");
    let said_periodic = verdicts[0].contains(", periodic") && !verdicts[0].contains("not periodic");
    assert_eq!(said_periodic, periodic, "{}", verdicts[0]);
    assert!(
        !stderr.contains("do not repeat to"),
        "no second verdict: {stderr}"
    );
    // A progress line per cycle run, with that cycle's energy.
    for (k, e) in energies.iter().enumerate() {
        let head = format!("cycle {}/5: energy int F_z U dt = ", k + 1);
        let line = stderr
            .lines()
            .find(|l| l.contains(&head))
            .unwrap_or_else(|| panic!("no line for cycle {}: {stderr}", k + 1));
        let said: f64 = line
            .split(&head)
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (said / e - 1.0).abs() < 1e-5,
            "cycle {}: {said} vs {e}",
            k + 1
        );
    }
}

#[test]
fn a_map_resumes_the_points_a_killed_run_finished_and_only_those() {
    let port = &battery::designer_ports(battery::SEED, battery::PORTS)[1];
    let text = port.case_toml(&Point::laminar_closed(1));
    let case = Case::from_toml(&text).unwrap();
    let g = drive(&case, 1.5, 5.0, 16);
    let dir = common::scratch("oscillation", "map-resume");
    let file = dir.join("case.toml");
    std::fs::write(&file, &text).unwrap();
    // Four points: two waves on two threads, so a kill after the first leaves work undone.
    let command = |out: &std::path::Path, steps: &str| {
        let mut c = Command::new(BIN);
        c.args(["oscillate", file.to_str().unwrap(), "--map", "--quiet"])
            .args([
                "--no-quasi-steady",
                "--cycles",
                "4",
                "--steps-per-cycle",
                steps,
            ])
            .arg(format!(
                "--frequencies={},{}",
                g.frequency_hz,
                2.0 * g.frequency_hz
            ))
            .arg(format!(
                "--amplitudes={},{}",
                g.amplitude_m,
                2.0 * g.amplitude_m
            ))
            .args(["--out", out.to_str().unwrap()]);
        c
    };
    let run = |c: &mut Command| {
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let whole = dir.join("whole");
    run(&mut command(&whole, "16"));
    // The same map killed (SIGKILL) as soon as its first point is written.
    let out = dir.join("map");
    let mut child = command(&out, "16")
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let written = || {
        std::fs::read_dir(out.join("points")).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.path().join("oscillate.json").is_file())
            })
            .count()
        })
    };
    while written() == 0 && child.try_wait().unwrap().is_none() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(
        !out.join("manifest.json").exists(),
        "the map ended before the kill"
    );
    let kept = written();
    assert!((1..4).contains(&kept), "{kept} points written at the kill");
    let err = run(command(&out, "16").arg("--resume"));
    assert!(
        err.contains(&format!("resume: {kept} of 4 point(s) kept")),
        "{err}"
    );
    // The points solved again are those the whole run had (the solve is deterministic).
    assert_eq!(
        std::fs::read_to_string(out.join("map.csv")).unwrap(),
        std::fs::read_to_string(whole.join("map.csv")).unwrap()
    );
    let (complete, names) = common::manifest_names(&out);
    assert!(complete);
    let points = names
        .iter()
        .filter(|n| n.starts_with("points/") && n.ends_with("/oscillate.json"))
        .count();
    assert_eq!(points, 4, "{names:?}");
    // No temporary of the killed writer is left in the points' folders.
    for d in std::fs::read_dir(out.join("points")).unwrap() {
        for f in std::fs::read_dir(d.unwrap().path()).unwrap() {
            let name = f.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.contains(".tmp-"), "left behind: {name}");
        }
    }
    // Another drive keeps nothing of the earlier map.
    let err = run(command(&out, "20").arg("--resume"));
    assert!(err.contains("resume: 0 of 4 point(s) kept"), "{err}");
}
