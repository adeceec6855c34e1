//! The turbulence models behind one registry: selection by name, and k-omega SST on fully
//! developed pipe flow, its Darcy friction factor against Colebrook's smooth-pipe correlation.

use portdamp::case::Case;
use portdamp::pipeline;
use portdamp::validate::measure::colebrook_smooth;
use portdamp::validate::turbulent::{friction_factor, model_pipe_case, D};

fn pipe_friction(model: &str, re: f64, y_plus: f64) -> (f64, f64) {
    let length_d = 60.0;
    let case = model_pipe_case(model, re, length_d, y_plus).unwrap();
    let u = case.flow.velocity.unwrap();
    let s = pipeline::solve(&case, u, |_| {}).unwrap();
    assert!(
        s.summary.converged,
        "{model} Re {re} y+ {y_plus}: not converged"
    );
    (
        friction_factor(&s, u, length_d * D).unwrap(),
        s.summary.yplus_mean,
    )
}

#[test]
fn sst_gives_the_smooth_pipe_friction_factor_with_its_first_cell_in_the_log_layer() {
    // The same 5 % as the k-epsilon pipe checks of `validate`.
    let re = 5e4;
    let reference = colebrook_smooth(re);
    let (f, y_plus) = pipe_friction("k-omega-sst", re, 50.0);
    assert!(
        (f / reference - 1.0).abs() < 0.05,
        "first cell at y+ {y_plus:.2}: f {f:.5} against Colebrook {reference:.5}"
    );
    assert!((30.0..100.0).contains(&y_plus), "y+ {y_plus:.2}");
}

#[test]
fn a_pipe_meshed_by_first_cell_yplus_has_that_y_plus_as_solved() {
    // mesh.first_cell_yplus sizes the wall cells from Colebrook's wall shear; the solved y+ of
    // the developed pipe (sqrt of the solved shear) must come out as asked, within 10 %.
    for (model, asked) in [("k-omega-sst", 1.0), ("k-epsilon", 50.0)] {
        let mut case = model_pipe_case(model, 5e4, 30.0, 50.0).unwrap();
        case.first_cell_yplus = Some(asked);
        case.mesh.radial_cells = 12;
        let u = case.flow.velocity.unwrap();
        let s = pipeline::solve(&case, u, |_| {}).unwrap();
        assert!(s.summary.converged, "{model}: not converged");
        let y = s.summary.yplus_bore_mean;
        assert!(
            (y / asked - 1.0).abs() < 0.10,
            "{model}: asked y+ {asked}, solved {y:.3}"
        );
    }
}

/// A water pipe of 20 mm bore and `length_m` with `model` at `velocity` m/s, then `extra` keys.
fn water_pipe(model: &str, length_m: f64, velocity: f64, extra: &str) -> String {
    format!(
        "name = \"m\"\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[geometry]\nkind = \"pipe\"\n\
         diameter = 0.02\nlength = {length_m}\n[flow]\nmodel = \"{model}\"\nvelocity = {velocity}\n{extra}"
    )
}

#[test]
fn the_models_are_selected_by_name_and_an_unknown_one_is_refused_with_the_list() {
    let text = |model: &str| water_pipe(model, 0.2, 1.0, "");
    for model in ["laminar", "k-epsilon", "k-epsilon-two-layer", "k-omega-sst"] {
        let case = portdamp::case::Case::from_toml(&text(model)).unwrap();
        assert_eq!(case.flow.model.name(), model);
    }
    let err = portdamp::case::Case::from_toml(&text("spalart"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("flow.model")
            && err.contains("\"spalart\"")
            && err.contains("\"laminar\", \"k-epsilon\", \"k-epsilon-two-layer\", \"k-omega-sst\""),
        "{err}"
    );
}

#[test]
fn the_two_layer_k_epsilon_gives_the_smooth_pipe_friction_with_a_resolved_wall() {
    // BENCHMARKS.md section 7: +0.76 % at y+ 1 on 16 radial cells; the log-law model is +76 %
    // there. Colebrook itself fits the smooth-pipe data to about 2 %.
    let re = 5e4;
    let mut case = model_pipe_case("k-epsilon-two-layer", re, 60.0, 50.0).unwrap();
    case.first_cell_yplus = Some(1.0);
    case.mesh.radial_cells = 16;
    let u = case.flow.velocity.unwrap();
    let s = pipeline::solve(&case, u, |_| {}).unwrap();
    assert!(
        matches!(
            s.summary.convergence,
            solver::monitor::Convergence::Residuals | solver::monitor::Convergence::Extrapolated
        ),
        "a developed pipe has a steady answer the iteration converges to: {:?}",
        s.summary.convergence
    );
    let f = friction_factor(&s, u, 60.0 * D).unwrap();
    let reference = colebrook_smooth(re);
    assert!(
        (f / reference - 1.0).abs() < 0.02,
        "y+ {:.2}: f {f:.5} against Colebrook {reference:.5}",
        s.summary.yplus_bore_mean
    );
}

#[test]
fn the_two_layer_k_epsilon_answers_on_designer_ports_meshed_for_y_plus_1() {
    // Ports of the committed battery the model was not tuned on: a sudden port with thin gaps,
    // a coned one, both directions, closed ends, at their turbulent Reynolds numbers. Every one
    // answers, loses total pressure along the flow, and its bore's first cell is where the
    // meshing put it (the two-layer model's valid y+ <= 1.5).
    use portdamp::validate::battery::{self, BatteryModel, Point, Rans};
    let rans = Rans {
        model: "k-epsilon-two-layer",
        first_cell_yplus: Some(1.0),
    };
    let ports = battery::designer_ports(battery::SEED, battery::PORTS);
    for (i, reverse) in [(25, false), (25, true), (11, false), (1, true)] {
        let point = Point {
            port: i,
            model: BatteryModel::Rans,
            reverse,
            closed: true,
        };
        let text = ports[i].case_toml_with(&point, &rans);
        let case = portdamp::case::Case::from_toml(&text).unwrap();
        let v = ports[i].velocity(&point);
        let s = pipeline::solve(&case, v, |_| {})
            .unwrap_or_else(|e| panic!("port {i} reverse {reverse}: {e:#}"))
            .summary;
        assert!(
            s.converged,
            "port {i} reverse {reverse}: {:?}",
            s.convergence
        );
        assert!(
            s.dp_total_pa * v.signum() > 0.0,
            "port {i}: dp_total {}",
            s.dp_total_pa
        );
        assert!(
            s.yplus_bore_mean <= 1.5,
            "port {i}: bore y+ {}",
            s.yplus_bore_mean
        );
    }
}

#[test]
fn a_model_spread_meshes_the_second_model_for_its_own_wall_treatment() {
    // An SST pipe meshed for y+ 0.5, spread to the log-law k-epsilon: the spread's case must mesh
    // for the wall functions' log layer (y+ 30-100), where k-epsilon's developed friction lies
    // within validate's 5 % of Colebrook; on SST's sublayer mesh the wall functions are 5-76 % off
    // (BENCHMARKS.md section 7).
    let (re, length_d) = (5e4, 30.0);
    let u = re * 1.0e-6 / D;
    let text = format!(
        "name = \"spread-pipe\"\n[fluid]\ndensity = 1000.0\nviscosity = 1.0e-3\n[geometry]\nkind = \"pipe\"\n\
         diameter = {D}\nlength = {}\n[flow]\nmodel = \"k-omega-sst\"\nvelocity = {u}\n\
         turbulence_length_scale = {}\n[mesh]\nfirst_cell_yplus = 0.5\nradial_cells = 12\n",
        length_d * D,
        0.07 * D
    );
    let spread = Case::with_model(&text, "k-epsilon", "--spread").unwrap();
    assert_eq!(spread.flow.model.name(), "k-epsilon");
    let s = pipeline::solve(&spread, u, |_| {}).unwrap();
    assert!(s.summary.converged);
    let y = s.summary.yplus_bore_mean;
    assert!((30.0..100.0).contains(&y), "spread's bore y+ {y:.2}");
    let f = friction_factor(&s, u, length_d * D).unwrap();
    let reference = colebrook_smooth(re);
    assert!(
        (f / reference - 1.0).abs() < 0.05,
        "y+ {y:.1}: f {f:.5} against Colebrook {reference:.5}"
    );
}

#[test]
fn the_log_law_k_epsilon_puts_its_first_cell_in_the_log_layer_unless_the_case_grades_the_walls() {
    // Without mesh keys the wall functions' walls are meshed for their own range, y+ 30-100
    // (Pope 2000, sec. 7.1.4), as solved on a developed pipe at Re 5e4; a case that sets
    // mesh.wall_grading keeps the mesh graded by that ratio.
    let text = |mesh: &str| water_pipe("k-epsilon", 1.2, 2.5, mesh);
    let case = Case::from_toml(&text("")).unwrap();
    let s = pipeline::solve(&case, 2.5, |_| {}).unwrap().summary;
    assert!(s.converged);
    assert!(
        (30.0..=100.0).contains(&s.yplus_bore_mean),
        "y+ {:.2}",
        s.yplus_bore_mean
    );
    let graded = Case::from_toml(&text("[mesh]\nwall_grading = 4.0\n")).unwrap();
    assert_eq!(graded.first_cell_yplus, None);
    assert_eq!(graded.mesh.wall_grading, 4.0);
}
