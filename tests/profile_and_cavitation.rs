//! The axial profile a user reads friction slopes from, and the cavitation check: the profile of
//! developed laminar pipe flow has the Hagen-Poiseuille slope and carries the same mass flow at
//! every plane; the lowest pressure of flow through a designer port lies below the mean, and the
//! check flags cavitation exactly when that pressure, at the charge pressure of `fluid`, falls
//! below the vapour pressure.

mod common;

use portdamp::case::Case;
use portdamp::validate::battery::{self, Point};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_portdamp");

fn profile(text: &str) -> Vec<[f64; 5]> {
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "z_m,area_m2,p_static_pa,p_total_pa,u_bulk_m_s"
    );
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

#[test]
fn the_pipe_profile_has_the_poiseuille_slope_and_one_mass_flow() {
    let dir = common::scratch("profile", "pipe");
    let case = format!("{}/cases/pipe-laminar.toml", env!("CARGO_MANIFEST_DIR"));
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["solve", &case, "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = profile(&std::fs::read_to_string(out.join("profile.csv")).unwrap());
    assert!(rows.len() > 20, "{} planes", rows.len());
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "ascending z");
    // Re 100, D 10 mm: developed after about 0.06 Re D = 60 mm of the 400 mm pipe.
    let (d, u, mu) = (0.010, 0.01, 1.0e-3);
    let developed: Vec<&[f64; 5]> = rows
        .iter()
        .filter(|r| (0.15..=0.35).contains(&r[0]))
        .collect();
    let n = developed.len() as f64;
    let (mz, mp) = developed
        .iter()
        .fold((0.0, 0.0), |(a, b), r| (a + r[0] / n, b + r[2] / n));
    let slope = developed
        .iter()
        .map(|r| (r[0] - mz) * (r[2] - mp))
        .sum::<f64>()
        / developed.iter().map(|r| (r[0] - mz).powi(2)).sum::<f64>();
    let exact = -32.0 * mu * u / (d * d);
    assert!(
        common::rel(slope, exact).abs() < 0.01,
        "dp/dz {slope} against Hagen-Poiseuille {exact}"
    );
    // Continuity: every plane carries the inlet's flow, U A.
    let area = std::f64::consts::PI * d * d / 4.0;
    for r in &rows {
        assert!(common::rel(r[1], area).abs() < 1e-9, "area at z = {}", r[0]);
        assert!(
            common::rel(r[4], u).abs() < 1e-6,
            "bulk velocity at z = {}",
            r[0]
        );
    }
}

/// The summary of a laminar designer port solved with `fluid` keys appended.
fn solve(port: usize, fluid: &str) -> serde_json::Value {
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let text = ports[port]
        .case_toml(&Point::laminar_closed(port))
        .replace("[fluid]\n", &format!("[fluid]\n{fluid}"));
    Case::from_toml(&text).expect("a valid case");
    let dir = common::scratch("cavitation", &format!("{port}-{}", fluid.len()));
    std::fs::write(dir.join("case.toml"), &text).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args([
            "solve",
            dir.join("case.toml").to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    v["stderr"] = String::from_utf8_lossy(&o.stderr).into_owned().into();
    v
}

#[test]
fn cavitation_is_flagged_exactly_below_the_vapour_pressure() {
    for port in [2, 7] {
        let at_rest = solve(port, "");
        let mean = portdamp::case::DEFAULT_MEAN_PRESSURE_PA;
        let below = at_rest["min_absolute_pressure_pa"].as_f64().unwrap() - mean;
        // The flow speeds up through the port: somewhere its pressure is below the mean.
        assert!(
            below < 0.0,
            "port {port}: lowest pressure {below} Pa from the mean"
        );
        assert_eq!(at_rest["cavitates"], false);
        let vapour = 2000.0;
        // Charged so that the lowest pressure lands half its depth below, then twice above,
        // the vapour pressure.
        for (charge, cavitates) in [(vapour - 0.5 * below, true), (vapour - 2.0 * below, false)] {
            let s = solve(
                port,
                &format!("mean_pressure = {charge}\nvapour_pressure = {vapour}\n"),
            );
            let lowest = s["min_absolute_pressure_pa"].as_f64().unwrap();
            assert!(
                (lowest - (charge + below)).abs() < 1e-6 * charge,
                "port {port}: {lowest} against {}",
                charge + below
            );
            assert_eq!(s["cavitates"], cavitates, "port {port} at {charge} Pa");
            assert_eq!(
                s["stderr"].as_str().unwrap().contains("cavitation"),
                cavitates
            );
        }
    }
}
