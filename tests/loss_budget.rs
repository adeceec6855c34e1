//! The loss budget on designer ports of the battery generator (not the seed ports): its regions
//! add up to dp_total, its textbook terms are those of the port as drawn, and where the reservoirs
//! are deep its regions are the textbook fittings' losses.

use portdamp::case::Case;
use portdamp::loss_budget::LossBudget;
use portdamp::pipeline::{self, Summary};
use portdamp::textbook::{
    bevelled_contraction, borda_carnot, conical_diffuser, rennels_contraction,
};
use portdamp::validate::battery::{self, BatteryModel, DesignerPort, End, Point};
use portdamp::validate::measure::developed_expansion_loss;
use portdamp::wall_estimate::darcy_friction;

/// The k-epsilon solve (closed ends, the generator's default settings) of designer port `port`
/// in one direction, with its gaps replaced by `gaps_m` when given.
fn solve(port: &DesignerPort, i: usize, reverse: bool, gaps_m: Option<f64>) -> (Case, Summary) {
    let mut port = port.clone();
    if let Some(g) = gaps_m {
        port.upstream_length_m = g;
        port.downstream_length_m = g;
    }
    let point = Point {
        port: i,
        model: BatteryModel::Rans,
        reverse,
        closed: true,
    };
    let case = Case::from_toml(&port.case_toml(&point)).unwrap();
    let v = port.velocity(&point);
    let s = pipeline::solve(&case, v, |_| {}).unwrap().summary;
    assert!(s.converged, "{} v = {v}: {:?}", port.name, s.convergence);
    (case, s)
}

/// The textbook coefficients of the five regions, on the bore's dynamic pressure, from the
/// port's own parameters (the budget derives them from the meshed outline instead).
fn expected_coefficients(p: &DesignerPort, reverse: bool) -> [f64; 5] {
    let (d, big_d) = (p.port_diameter_m, p.reservoir_diameter_m);
    let (entry, exit) = if reverse {
        (p.outlet, p.inlet)
    } else {
        (p.inlet, p.outlet)
    };
    let cone_length = |e: End| match e {
        End::Sudden => 0.0,
        End::Cone {
            half_angle_deg,
            mouth_diameter_m,
        } => 0.5 * (mouth_diameter_m - d) / half_angle_deg.to_radians().tan(),
    };
    let f = darcy_friction(p.reynolds_turbulent);
    let k_entry = match entry {
        End::Sudden => rennels_contraction(d / big_d),
        // Rennels' bevel with the cone wall's friction (his conical contraction's term).
        End::Cone {
            half_angle_deg,
            mouth_diameter_m,
        } => {
            bevelled_contraction(
                d / big_d,
                (mouth_diameter_m - d) / (big_d - d),
                2.0 * half_angle_deg,
            ) + f * (1.0 - (d / mouth_diameter_m).powi(4))
                / (8.0 * half_angle_deg.to_radians().sin())
        }
    };
    let bore = p.port_length_m - cone_length(p.inlet) - cone_length(p.outlet);
    let (k_exit_lip, mouth) = match exit {
        End::Sudden => (0.0, d),
        End::Cone {
            half_angle_deg,
            mouth_diameter_m,
        } => (
            conical_diffuser(d / mouth_diameter_m, 2.0 * half_angle_deg, f),
            mouth_diameter_m,
        ),
    };
    let k_exit = borda_carnot((mouth / big_d).powi(2)) * (d / mouth).powi(4);
    [0.0, k_entry, f * bore / d, k_exit_lip, k_exit]
}

fn budget(s: &Summary) -> &LossBudget {
    s.loss_budget.as_ref().expect("a port has a loss budget")
}

#[test]
fn the_budget_adds_up_to_dp_total_and_sets_the_drawn_ports_textbook_terms_beside_it() {
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    // Ports 0-3 of the generator: sudden and coned ends, thin and deep gaps.
    for (i, port) in ports.iter().enumerate().take(4) {
        for reverse in [false, true] {
            let (case, s) = solve(port, i, reverse, None);
            let b = budget(&s);
            // Steady answers: the regions' total-pressure losses telescope from plug to plug.
            assert!(
                (b.sum_pa / s.dp_total_pa.abs() - 1.0).abs() < 0.005,
                "{} reverse {reverse}: budget {} Pa, dp_total {} Pa",
                port.name,
                b.sum_pa,
                s.dp_total_pa
            );
            let q = 0.5 * case.fluid.density_kg_m3 * s.port_velocity_m_s.powi(2);
            let expected = expected_coefficients(port, reverse);
            for (r, k) in b.regions.iter().zip(expected) {
                // The case file gives lengths to a micrometre: K to about 1e-4 of itself.
                assert!(
                    (r.textbook_pa - k * q).abs() <= 1e-3 * (k * q).max(1e-3 * q),
                    "{} reverse {reverse} {}: textbook {} Pa, K {k} gives {} Pa ({})",
                    port.name,
                    r.region,
                    r.textbook_pa,
                    k * q,
                    r.textbook
                );
            }
            // The regions in the case's coordinates, along the flow: the entry gap at the end the
            // flow comes from (the case file gives lengths to a micrometre).
            let cone = |e: End| match e {
                End::Sudden => 0.0,
                End::Cone {
                    half_angle_deg,
                    mouth_diameter_m,
                } => {
                    0.5 * (mouth_diameter_m - port.port_diameter_m)
                        / half_angle_deg.to_radians().tan()
                }
            };
            let up = port.upstream_length_m;
            let body = [up, up + port.port_length_m];
            let end = body[1] + port.downstream_length_m;
            let bore = [body[0] + cone(port.inlet), body[1] - cone(port.outlet)];
            let (expected, keys): ([[f64; 2]; 5], [&str; 5]) = if reverse {
                (
                    [
                        [body[1], end],
                        [bore[0], body[1]],
                        bore,
                        [body[0], bore[0]],
                        [0.0, up],
                    ],
                    [
                        "geometry.downstream_length",
                        "geometry.outlet",
                        "geometry.port_length, geometry.port_diameter",
                        "geometry.inlet",
                        "geometry.upstream_length",
                    ],
                )
            } else {
                (
                    [
                        [0.0, up],
                        [body[0], bore[1]],
                        bore,
                        [bore[1], body[1]],
                        [body[1], end],
                    ],
                    [
                        "geometry.upstream_length",
                        "geometry.inlet",
                        "geometry.port_length, geometry.port_diameter",
                        "geometry.outlet",
                        "geometry.downstream_length",
                    ],
                )
            };
            for ((r, z), key) in b.regions.iter().zip(expected).zip(keys) {
                assert!(
                    (r.z_m[0] - z[0]).abs() < 2e-6 && (r.z_m[1] - z[1]).abs() < 2e-6,
                    "{} reverse {reverse} {}: at {:?} m, the port has it at {z:?} m",
                    port.name,
                    r.region,
                    r.z_m
                );
                assert_eq!(r.changed_by, key, "{} reverse {reverse}", port.name);
            }
        }
    }
}

#[test]
fn with_deep_reservoirs_the_regions_are_the_textbook_fittings() {
    // Gaps of twelve step heights (D - d)/2, past the reattachment of a sudden expansion (6-8 step
    // heights): the plugs are far enough that the port draws from and discharges into free
    // reservoirs, where the handbooks' fittings apply. The project's fitting tolerances
    // (validate): developed Borda-Carnot within 10 %, Rennels within 15 %.
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    let sudden: Vec<(usize, &DesignerPort)> = ports
        .iter()
        .enumerate()
        .filter(|(_, p)| p.inlet == End::Sudden && p.outlet == End::Sudden)
        .filter(|(_, p)| p.reynolds_turbulent > 1e4)
        // A bore long enough for the profile to redevelop after the vena contracta, as developed
        // Borda-Carnot assumes at the exit.
        .filter(|(_, p)| p.port_length_m > 8.0 * p.port_diameter_m)
        .take(2)
        .collect();
    assert_eq!(sudden.len(), 2, "the generator draws square-edged ports");
    for (i, port) in sudden {
        let step = 0.5 * (port.reservoir_diameter_m - port.port_diameter_m);
        let (case, s) = solve(port, i, false, Some(12.0 * step));
        let b = budget(&s);
        let q = 0.5 * case.fluid.density_kg_m3 * s.port_velocity_m_s.powi(2);
        let sigma = (port.port_diameter_m / port.reservoir_diameter_m).powi(2);
        let exit = b.regions[4].loss_pa / q;
        assert!(
            (exit / developed_expansion_loss(sigma) - 1.0).abs() < 0.10,
            "{}: exit gap K {exit}, developed Borda-Carnot {}",
            port.name,
            developed_expansion_loss(sigma)
        );
        let entry = (b.regions[0].loss_pa + b.regions[1].loss_pa) / q;
        let rennels = rennels_contraction(sigma.sqrt());
        assert!(
            (entry / rennels - 1.0).abs() < 0.15,
            "{}: entry gap and lip K {entry}, Rennels {rennels}",
            port.name
        );
    }
}
