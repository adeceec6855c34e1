//! Ports the solver was not tuned on, where SIMPLEC alone gives no answer: the solver says what
//! kind of answer it gives, and no limit cycle passes as converged.

use portdamp::case::Case;
use portdamp::pipeline;
use solver::monitor::{Convergence, IntegralMonitor, Sample};

/// A k-epsilon port case in water: `geometry` holds the `[geometry]` keys after `kind`, `flow`
/// the `[flow]` keys after `model`, one per line.
fn water_port(name: &str, geometry: &str, flow: &str) -> String {
    format!(
        "name = \"{name}\"\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n\
         [geometry]\nkind = \"port\"\n{geometry}[flow]\nmodel = \"k-epsilon\"\n{flow}"
    )
}

/// A 45-degree diffuser exit into a thin reservoir gap with the open pressure outlet, at Re_port
/// 45 000: SIMPLEC's iterates flip between two states on alternate iterations.
fn diffuser() -> String {
    water_port(
        "diffuser45",
        "reservoir_diameter = 0.100\nport_diameter = 0.030\nport_length = 0.12\n\
         upstream_length = 0.01\ndownstream_length = 0.01\ninlet = \"sudden\"\n\
         outlet = { cone_half_angle_deg = 45, mouth_diameter = 0.080 }\n",
        "velocity = 0.15\nends = \"open\"\n",
    )
}

#[test]
fn a_flip_flopping_diffuser_is_not_called_converged_and_gets_a_time_averaged_answer() {
    // The flip-flop is that of the mesh graded by a fixed ratio: on the log-layer mesh that the
    // log-law k-epsilon takes by default its iterates no longer alternate clearly (issue 33).
    let case = Case::from_toml(&format!("{}[mesh]\nwall_grading = 4.0\n", diffuser())).unwrap();
    let v = 0.15;
    // SIMPLEC alone, 1000 iterations: dp_total of every iteration.
    let (mut s, _) = pipeline::build_solver(&case, v).unwrap();
    let mut flow = pipeline::starting_flow(&case, &mut s, v).unwrap();
    let rho = case.fluid.density_kg_m3;
    let mut dp = Vec::new();
    for it in 1..=1000 {
        s.relaxed_iteration(&mut flow, it).unwrap();
        dp.push(Sample::of(&s.mesh, &flow, rho, s.mu_face(), it, 0.0).dp_total_pa);
    }
    // A period-2 limit cycle: neighbours far apart, every other iterate close.
    let tail = &dp[dp.len() - 100..];
    let (mut jump, mut same) = (0.0f64, 0.0f64);
    for i in 2..tail.len() {
        jump = jump.max((tail[i] - tail[i - 1]).abs() / tail[i].abs());
        same = same.max((tail[i] - tail[i - 2]).abs() / tail[i].abs());
    }
    assert!(
        jump > 10.0 * same,
        "flip {jump:.3e}, every other {same:.3e}"
    );
    // Sampled every 10th iteration the cycle hides; sampled every iteration it shows.
    let mut tenth = IntegralMonitor::new(10, 300, 1e-3);
    let mut every = IntegralMonitor::new(1, 300, 1e-3);
    for (i, d) in dp.iter().enumerate() {
        let it = i + 1;
        if tenth.due(it) {
            tenth.push(it, [*d, 1.0]);
        }
        every.push(it, [*d, 1.0]);
    }
    let (seen_tenth, seen_every) = (tenth.variation().unwrap(), every.variation().unwrap());
    assert!(
        seen_every > 10.0 * seen_tenth,
        "{seen_every} against {seen_tenth}"
    );
    assert!(!every.settled());
    // The solver's own answer: not steady, but time-averaged, after both steady algorithms said
    // why they gave up (k-epsilon's start is the relaxed one); its mean lies between the two
    // states SIMPLEC flips between.
    let solved = pipeline::solve(&case, v, |_| {}).unwrap().summary;
    assert_eq!(solved.convergence, Convergence::TimeAveraged);
    let kinds: Vec<&str> = solved.fallbacks.iter().map(|f| f.from.as_str()).collect();
    assert_eq!(kinds, ["SIMPLEC", "pseudo-transient continuation"]);
    let t = solved.time_average.expect("time statistics");
    let (lo, hi) = tail[tail.len() - 2..]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, d| {
            (a.0.min(*d), a.1.max(*d))
        });
    assert!(
        lo < t.dp_total_pa.mean && t.dp_total_pa.mean < hi,
        "mean {} outside the flip-flop's {lo}..{hi}",
        t.dp_total_pa.mean
    );
    assert!(t.dp_total_pa.min <= t.dp_total_pa.mean && t.dp_total_pa.mean <= t.dp_total_pa.max);
    assert!(solved
        .dp_total_amplitude_pa
        .is_some_and(|a| a.is_finite() && a >= 0.0));
}

/// Battery port b16-24 with the open outlet (`portdamp validate --battery`, seed 16): a sudden
/// entry, a 26-degree exit cone into a 2.6 mm gap, Re_port 75 600.
fn b16_24() -> String {
    water_port(
        "b16-24",
        "reservoir_diameter = 0.11448286899039675\nport_diameter = 0.06701055754646827\n\
         port_length = 0.393339996128131\nupstream_length = 0.01224722212180545\n\
         downstream_length = 0.002611192680005177\ninlet = \"sudden\"\n\
         outlet = { cone_half_angle_deg = 26.033394018682635, mouth_diameter = 0.1036820205462219 }\n",
        "velocity = 0.3866853071546072\nends = \"open\"\n",
    )
}

#[test]
fn a_limit_cycle_the_old_criterion_accepted_is_found_and_time_averaged() {
    // The build before issue 16 (sampling every 10th iteration, no continuity bound) called this
    // port converged by settled integrals after 390 iterations (variation 4.2e-4). SIMPLEC's
    // iterates are a limit cycle: the last 200 repeat themselves with a period of a few
    // iterations while the residuals stay on a plateau.
    let case = Case::from_toml(&b16_24()).unwrap();
    let v = case.flow.velocity.unwrap();
    let (mut s, _) = pipeline::build_solver(&case, v).unwrap();
    let mut flow = pipeline::starting_flow(&case, &mut s, v).unwrap();
    let rho = case.fluid.density_kg_m3;
    let mut dp = Vec::new();
    for it in 1..=600 {
        s.relaxed_iteration(&mut flow, it).unwrap();
        dp.push(Sample::of(&s.mesh, &flow, rho, s.mu_face(), it, 0.0).dp_total_pa);
    }
    let period = solver::stop::limit_cycle_period(&dp[dp.len() - 200..]);
    assert!(period.is_some_and(|p| p > 2), "period {period:?}");
    let st = &s.settings;
    let mut every = IntegralMonitor::new(1, st.settle_window, st.integral_tolerance);
    for (i, d) in dp.iter().enumerate() {
        every.push(i + 1, [*d, 1.0]);
    }
    assert!(!every.settled(), "{:?}", every.variation());
    // The solver finds the cycle in both steady algorithms and answers with a time mean.
    let solved = pipeline::solve(&case, v, |_| {}).unwrap().summary;
    assert_eq!(solved.convergence, Convergence::TimeAveraged);
    let reasons: Vec<&str> = solved.fallbacks.iter().map(|f| f.reason.as_str()).collect();
    assert_eq!(reasons.len(), 2);
    assert!(
        reasons.iter().all(|r| r.starts_with("limit cycle")),
        "{reasons:?}"
    );
    let t = solved.time_average.expect("time statistics");
    assert!(t.settled && t.dp_total_pa.min <= solved.dp_total_pa);
    assert!(solved.dp_total_pa <= t.dp_total_pa.max);
}

/// The plain sudden port of issue 16 (D 60 / d 20 mm), reversed at 0.2 m/s (Re_port 36 000).
fn plain_sudden(ends: &str) -> String {
    water_port(
        "plain-sudden",
        "reservoir_diameter = 0.060\nport_diameter = 0.020\nport_length = 0.100\n\
         upstream_length = 0.0027\ndownstream_length = 0.0027\ninlet = \"sudden\"\n\
         outlet = \"sudden\"\n",
        &format!("velocity = -0.2\nends = \"{ends}\"\n"),
    )
}

#[test]
fn reverse_flow_through_a_plain_sudden_port_converges_with_both_ends() {
    // Steady answers (by residuals, extrapolated or settled integrals), losses along the flow (negative
    // dp_total and force on the +z axis for flow along -z), positive damping, mass balanced.
    for ends in ["open", "closed"] {
        let case = Case::from_toml(&plain_sudden(ends)).unwrap();
        let s = pipeline::solve(&case, -0.2, |_| {}).unwrap().summary;
        assert!(
            matches!(
                s.convergence,
                Convergence::Residuals | Convergence::Extrapolated | Convergence::Integrals
            ),
            "{ends}: {:?} after {}",
            s.convergence,
            s.iterations
        );
        assert!(s.dp_total_pa < 0.0 && s.force_z_n < 0.0, "{ends}: {s:?}");
        assert!(s.damping_n_s_m > 0.0);
        assert!(s.max_mass_imbalance < 1e-6);
    }
}

#[test]
fn backflow_through_the_open_outlet_enters_at_rest_with_the_inlet_turbulence() {
    // The seed conical port with the open outlet: the exit cone's jet reaches the outlet plane
    // and fluid re-enters beside it. On those faces the incoming fluid is at rest and carries the
    // inlet's k and epsilon (OpenFOAM's inletOutlet, as the exported simpleFoam case has it);
    // where the flow leaves, the face values are the owner cells' (zero gradient).
    let text = portdamp::cases::EMBEDDED
        .iter()
        .find(|(f, _)| f.contains("conical"))
        .unwrap()
        .1
        .replace("ends = \"closed\"", "ends = \"open\"");
    let case = Case::from_toml(&text).unwrap();
    let solved = pipeline::solve(&case, 0.05, |_| {}).unwrap();
    let (m, f) = (&solved.solver.mesh, &solved.solution.flow);
    let fields = solved.solver.turbulence.as_ref().unwrap().fields();
    let [k, eps] = [fields[0], fields[1]];
    let inlet = pipeline::inlet_turbulence_of(&case, 0.05);
    let [k_in, eps_in] = [inlet[0], inlet[1]];
    let ni = m.n_internal();
    let outlet = m.mesh.patch(geometry::PatchKind::Outlet).unwrap();
    let mut backflow = 0;
    for face in outlet.faces() {
        let (b, o) = (face - ni, m.mesh.owner[face]);
        if f.phi[face] < 0.0 {
            backflow += 1;
            assert_eq!([f.u[0].boundary[b], f.u[1].boundary[b]], [0.0, 0.0]);
            assert_eq!([k.boundary[b], eps.boundary[b]], [k_in, eps_in]);
        } else {
            assert_eq!(f.u[0].boundary[b], f.u[0].internal[o]);
            assert_eq!(k.boundary[b], k.internal[o]);
        }
    }
    assert!(backflow > 0, "no backflow face: the check would be empty");
}

#[test]
fn a_shedding_diffuser_is_reported_as_a_time_mean_over_whole_periods() {
    // A 45-degree diffuser exit from a narrow throat ((d/D)^2 = 0.0625, Re_port 1e5) into a 20 mm
    // gap with the pressure outlet: no steady state (the build before issue 16 diverged here).
    // The answer is a time mean over whole periods of a genuinely periodic dp_total: a dominant
    // frequency, at least the three periods a block needs, and a range around the mean.
    let text = diffuser()
        .replace("port_diameter = 0.030", "port_diameter = 0.025")
        .replace("upstream_length = 0.01", "upstream_length = 0.02")
        .replace("downstream_length = 0.01", "downstream_length = 0.02")
        .replace("velocity = 0.15", "velocity = 0.25");
    let case = Case::from_toml(&text).unwrap();
    let solved = pipeline::solve(&case, 0.25, |_| {}).unwrap();
    // history.csv's clock runs on through the time loop: wall time never goes back.
    let seconds: Vec<f64> = solved.solution.samples.iter().map(|x| x.seconds).collect();
    assert!(
        seconds.windows(2).all(|w| w[1] >= w[0]),
        "history's seconds go back"
    );
    let s = solved.summary;
    assert_eq!(
        s.convergence,
        Convergence::TimeAveraged,
        "{:?}",
        s.fallbacks
    );
    let t = s.time_average.expect("time statistics");
    let f = t
        .dominant_frequency_hz
        .expect("a periodic flow has a frequency");
    assert!(f.is_finite() && f > 0.0);
    assert!(t.periods >= 3, "{} periods", t.periods);
    let dp = t.dp_total_pa;
    assert!(
        dp.min < dp.mean && dp.mean < dp.max && dp.amplitude() > 1e-3 * dp.mean,
        "{dp:?}"
    );
    // The period fits the averaging window: at least three periods in it.
    assert!(
        3.0 / f <= t.averaged_steps as f64 * t.dt_s * (1.0 + 1e-9),
        "f {f} Hz, dt {} s",
        t.dt_s
    );
}

#[test]
fn thin_gaps_behind_a_long_shallow_entry_cone_converge_from_the_default_start() {
    // A narrow throat ((d/D)^2 = 0.04) behind a 10-degree, 170 mm entry cone with a sudden exit,
    // gaps of 2 % of D, k-epsilon at Re_port 3000 and 8000, both ends: the kind of port that
    // diverged in the p equation when issue 16 was filed. From the potential-flow start the steady
    // loop's first algorithm answers by itself (no fallback) on the graded mesh of issue 16, with a
    // loss along the flow and mass balanced. On the log-layer mesh the log-law k-epsilon takes by
    // default (which no wall cell reaches at Re_port 3000: y+ stays below 30) the answer may come
    // after a fallback, but it comes, with the same loss sign and mass balance.
    for re in [3000.0, 8000.0] {
        for ends in ["open", "closed"] {
            for graded in [true, false] {
                let v = re * 1e-6 / 0.02 * (0.02f64 / 0.1).powi(2);
                let mesh = if graded {
                    "[mesh]\nwall_grading = 4.0\n"
                } else {
                    ""
                };
                let text = water_port(
                    "shallow-entry",
                    "reservoir_diameter = 0.100\nport_diameter = 0.020\nport_length = 0.20\n\
                     upstream_length = 0.002\ndownstream_length = 0.002\n\
                     inlet = { cone_half_angle_deg = 10, mouth_diameter = 0.080 }\noutlet = \"sudden\"\n",
                    &format!("velocity = {v}\nends = \"{ends}\"\n{mesh}"),
                );
                let case = Case::from_toml(&text).unwrap();
                let s = pipeline::solve(&case, v, |_| {}).unwrap().summary;
                assert!(
                    (s.fallbacks.is_empty() || !graded) && s.converged,
                    "Re {re} {ends} graded {graded}: {:?} {:?}",
                    s.convergence,
                    s.fallbacks
                );
                assert!(s.dp_total_pa > 0.0 && s.max_mass_imbalance < 1e-6, "{s:?}");
            }
        }
    }
}

/// The shipped seed sudden port (k-omega SST on its y+ 0.5 mesh).
fn seed_sudden() -> Case {
    let text = portdamp::cases::EMBEDDED
        .iter()
        .find(|(f, _)| f.contains("sudden"))
        .unwrap()
        .1;
    let case = Case::from_toml(text).unwrap();
    assert_eq!(case.flow.model.name(), "k-omega-sst", "the shipped model");
    case
}

/// simpleFoam's kOmegaSST on the seed sudden port's exported mesh at 0.05 m/s, its 500th
/// iteration (BENCHMARKS.md section 1): dp_total in Pa and F_z in N.
const SIMPLEFOAM_SEED_SUDDEN: [f64; 2] = [36_973.0, 742.2];

#[test]
fn the_seed_sudden_port_with_sst_is_steady_from_the_pseudo_transient_start() {
    // The default start reaches a steady state without a fallback: the mass balance that relaxed
    // SIMPLEC holds on a plateau (below) falls with the growing pseudo-time step, and dp_total
    // and F_z lie within 1 % of simpleFoam's on the same mesh.
    let case = seed_sudden();
    let s = pipeline::solve(&case, 0.05, |_| {}).unwrap().summary;
    assert!(
        s.converged && s.fallbacks.is_empty() && s.convergence != Convergence::TimeAveraged,
        "{:?} {:?}",
        s.convergence,
        s.fallbacks
    );
    for (value, reference) in [s.dp_total_pa, s.force_z_n]
        .into_iter()
        .zip(SIMPLEFOAM_SEED_SUDDEN)
    {
        assert!(
            (value / reference - 1.0).abs() < 0.01,
            "{value} against {reference}"
        );
    }
}

#[test]
fn a_stationary_sst_flow_is_handed_to_the_time_loop_and_its_mean_matches_simplefoam() {
    // The same port from the relaxed start: under SIMPLEC at 0.8 momentum and turbulence converge
    // while continuity stays on a plateau (a stationary, not steady, iteration). SIMPLEC hands it
    // to the time loop without pseudo-transient continuation, and the time mean, known to
    // integral_tolerance by its batch-means interval, lies within 1 % of simpleFoam's kOmegaSST on
    // the same exported mesh.
    let mut case = seed_sudden();
    case.solver.steady_start = Some(solver::SteadyStart::Relaxed);
    let s = pipeline::solve(&case, 0.05, |_| {}).unwrap().summary;
    assert_eq!(
        s.convergence,
        Convergence::TimeAveraged,
        "{:?}",
        s.fallbacks
    );
    let reasons: Vec<&str> = s.fallbacks.iter().map(|f| f.reason.as_str()).collect();
    assert_eq!(reasons.len(), 1, "{reasons:?}");
    assert!(
        reasons[0].starts_with("continuity on a plateau"),
        "{reasons:?}"
    );
    let t = s.time_average.expect("time statistics");
    let tolerance = case.solver.integral_tolerance;
    for (i, mean, reference) in [
        (
            t.dp_total_interval,
            s.dp_total_pa,
            SIMPLEFOAM_SEED_SUDDEN[0],
        ),
        (t.force_z_interval, s.force_z_n, SIMPLEFOAM_SEED_SUDDEN[1]),
    ] {
        let i = i.expect("a batch-means interval");
        assert!(i.relative_half_width() < tolerance, "{i:?}");
        assert_eq!(i.mean, mean);
        assert!(
            (mean / reference - 1.0).abs() < 0.01,
            "{mean} against {reference}"
        );
    }
}
