//! The geometry battery: ordinary designer ports the solver was never tuned on, drawn by a
//! seeded generator, each solved with both models, in both directions and with both kinds of
//! ends, with the default settings. Every point must give a steady answer or an honest
//! time-averaged one: no divergence, no linear-solver failure, no "not-converged".
//!
//! The ranges are those of the ports a designer draws (issue 16): sudden ends or 10-60 degree
//! cones, area ratios (d/D)^2 of 0.03-0.35, L/d of 2-12, reservoir gaps from 2 % of D, a port
//! Reynolds number of 100-2000 laminar and 5e3-1e5 with k-epsilon.

use crate::case::Case;
use crate::pipeline;
use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;
use serde::Serialize;
use std::time::Instant;

/// The seed of the committed battery.
pub const SEED: u64 = 16;
/// Ports in the committed battery.
pub const PORTS: usize = 40;

/// Water at 20 C (the seed cases' fluid), kg/m^3 and Pa s.
const WATER: (f64, f64) = (1000.0, 1.0e-3);

/// One end of a drawn port.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum End {
    /// A square edge.
    Sudden,
    /// A cone of `half_angle_deg` widening to `mouth_diameter_m`.
    Cone {
        /// Cone half angle, degrees.
        half_angle_deg: f64,
        /// Diameter where the cone meets the port face, m.
        mouth_diameter_m: f64,
    },
}

impl End {
    fn toml(self) -> String {
        match self {
            End::Sudden => "\"sudden\"".to_string(),
            End::Cone {
                half_angle_deg,
                mouth_diameter_m,
            } => format!(
                "{{ cone_half_angle_deg = {half_angle_deg:.3}, mouth_diameter = {mouth_diameter_m:.6} }}"
            ),
        }
    }

    fn length(self, port_diameter_m: f64) -> f64 {
        match self {
            End::Sudden => 0.0,
            End::Cone {
                half_angle_deg,
                mouth_diameter_m,
            } => 0.5 * (mouth_diameter_m - port_diameter_m) / half_angle_deg.to_radians().tan(),
        }
    }
}

/// A drawn port and the two Reynolds numbers it is solved at.
#[derive(Debug, Clone, Serialize)]
pub struct DesignerPort {
    /// `b<seed>-<index>`.
    pub name: String,
    /// Sleeve bore D, m.
    pub reservoir_diameter_m: f64,
    /// Port bore d, m.
    pub port_diameter_m: f64,
    /// Port body length L, m.
    pub port_length_m: f64,
    /// Reservoir gap upstream, m.
    pub upstream_length_m: f64,
    /// Reservoir gap downstream, m.
    pub downstream_length_m: f64,
    /// Upstream end.
    pub inlet: End,
    /// Downstream end.
    pub outlet: End,
    /// Port Reynolds number of the laminar solves.
    pub reynolds_laminar: f64,
    /// Port Reynolds number of the k-epsilon solves.
    pub reynolds_turbulent: f64,
}

fn log_uniform(rng: &mut XorShiftRng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
}

fn draw_end(rng: &mut XorShiftRng, d: f64, big_d: f64, room_m: f64) -> End {
    if rng.random::<f64>() < 0.4 {
        return End::Sudden;
    }
    let half_angle_deg = rng.random_range(10.0..60.0);
    let mouth = d + (big_d - d) * rng.random_range(0.4..0.95);
    let cone = End::Cone {
        half_angle_deg,
        mouth_diameter_m: mouth,
    };
    // A shallow cone on a short port would not fit in the body: narrow its mouth until it does.
    let length = cone.length(d);
    if length <= room_m {
        cone
    } else {
        End::Cone {
            half_angle_deg,
            mouth_diameter_m: d + (mouth - d) * room_m / length,
        }
    }
}

/// `n` ports drawn from `seed`.
pub fn designer_ports(seed: u64, n: usize) -> Vec<DesignerPort> {
    let mut rng = XorShiftRng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            let big_d = rng.random_range(0.05..0.2);
            let area_ratio = rng.random_range(0.03..0.35);
            let d = big_d * f64::sqrt(area_ratio);
            let length = d * rng.random_range(2.0..12.0);
            // Gaps from 2 % to 30 % of D, thin ones as likely as deep ones.
            let upstream = big_d * log_uniform(&mut rng, 0.02, 0.3);
            let downstream = big_d * log_uniform(&mut rng, 0.02, 0.3);
            // Each cone may take at most 45 % of the body, so both fit.
            let inlet = draw_end(&mut rng, d, big_d, 0.45 * length);
            let outlet = draw_end(&mut rng, d, big_d, 0.45 * length);
            DesignerPort {
                name: format!("b{seed}-{i:02}"),
                reservoir_diameter_m: big_d,
                port_diameter_m: d,
                port_length_m: length,
                upstream_length_m: upstream,
                downstream_length_m: downstream,
                inlet,
                outlet,
                reynolds_laminar: log_uniform(&mut rng, 100.0, 2000.0),
                reynolds_turbulent: log_uniform(&mut rng, 5e3, 1e5),
            }
        })
        .collect()
}

/// The RANS model of the battery's turbulent points and the wall y+ their meshes are made for
/// (default: k-epsilon, graded by `mesh.wall_grading`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rans {
    /// Registry name.
    pub model: &'static str,
    /// `mesh.first_cell_yplus`, if any.
    pub first_cell_yplus: Option<f64>,
}

impl Default for Rans {
    fn default() -> Self {
        Rans {
            model: solver::turbulence::k_epsilon::ENTRY.name,
            first_cell_yplus: None,
        }
    }
}

/// Turbulence model of a battery point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BatteryModel {
    /// Laminar at `reynolds_laminar`.
    Laminar,
    /// The battery's RANS model (k-epsilon by default, `--model`; a row's own `model` names it)
    /// at `reynolds_turbulent`. Written `"rans"`: it was `"k-epsilon"` whatever model ran.
    Rans,
}

/// One solve of the battery.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    /// Index into the ports.
    pub port: usize,
    /// Model.
    pub model: BatteryModel,
    /// True for flow along -z.
    pub reverse: bool,
    /// True for the closed reservoirs' ends, false for the open pressure outlet.
    pub closed: bool,
}

impl Point {
    /// The laminar solve of `port` with closed ends, forward: where the oscillating-flow checks
    /// start from.
    pub fn laminar_closed(port: usize) -> Point {
        Point {
            port,
            model: BatteryModel::Laminar,
            reverse: false,
            closed: true,
        }
    }
}

impl DesignerPort {
    /// The relative velocity (m/s, signed) of a point: port velocity `Re nu / d` times the area ratio.
    pub fn velocity(&self, p: &Point) -> f64 {
        let re = match p.model {
            BatteryModel::Laminar => self.reynolds_laminar,
            BatteryModel::Rans => self.reynolds_turbulent,
        };
        let port_velocity = re * WATER.1 / WATER.0 / self.port_diameter_m;
        let area_ratio = (self.port_diameter_m / self.reservoir_diameter_m).powi(2);
        let v = port_velocity * area_ratio;
        if p.reverse {
            -v
        } else {
            v
        }
    }

    /// The case file of a point, with every solver setting left at its default.
    pub fn case_toml(&self, p: &Point) -> String {
        self.case_toml_with(p, &Rans::default())
    }

    /// The case file of a point whose turbulent points use `rans`.
    pub fn case_toml_with(&self, p: &Point, rans: &Rans) -> String {
        let mesh = rans
            .first_cell_yplus
            .filter(|_| p.model == BatteryModel::Rans)
            .map_or(String::new(), |y| {
                format!("[mesh]\nfirst_cell_yplus = {y}\n")
            });
        format!(
            "name = \"{name}\"\n\
             [fluid]\ndensity = {rho}\nviscosity = {mu}\n\
             [geometry]\nkind = \"port\"\nreservoir_diameter = {big_d:.6}\nport_diameter = {d:.6}\n\
             port_length = {l:.6}\nupstream_length = {up:.6}\ndownstream_length = {down:.6}\n\
             inlet = {inlet}\noutlet = {outlet}\n\
             [flow]\nmodel = \"{model}\"\nvelocity = {v:?}\nends = \"{ends}\"\n{mesh}",
            name = self.name,
            rho = WATER.0,
            mu = WATER.1,
            big_d = self.reservoir_diameter_m,
            d = self.port_diameter_m,
            l = self.port_length_m,
            up = self.upstream_length_m,
            down = self.downstream_length_m,
            inlet = self.inlet.toml(),
            outlet = self.outlet.toml(),
            model = match p.model {
                BatteryModel::Laminar => "laminar",
                BatteryModel::Rans => rans.model,
            },
            v = self.velocity(p),
            ends = if p.closed { "closed" } else { "open" },
        )
    }
}

/// Every point of `ports`: both models, both directions, both kinds of ends.
pub fn points(ports: &[DesignerPort]) -> Vec<Point> {
    let mut out = Vec::new();
    for port in 0..ports.len() {
        for model in [BatteryModel::Laminar, BatteryModel::Rans] {
            for closed in [true, false] {
                for reverse in [false, true] {
                    out.push(Point {
                        port,
                        model,
                        reverse,
                        closed,
                    });
                }
            }
        }
    }
    out
}

/// The outcome of one point.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Port name.
    pub port: String,
    /// The point.
    pub point: Point,
    /// The model it was solved with.
    pub model: String,
    /// Port Reynolds number.
    pub reynolds_port: f64,
    /// Kind of answer ("residuals", "extrapolated", "integrals", "time-averaged",
    /// "not-converged") or the error.
    pub answer: String,
    /// True for a usable answer.
    pub ok: bool,
    /// Outer iterations, over every algorithm.
    pub iterations: usize,
    /// Time steps of the time loop (0 when a steady algorithm answered).
    pub time_steps: usize,
    /// Total-pressure drop, Pa (0 when the solve failed).
    pub dp_total_pa: f64,
    /// Wall time, s.
    pub seconds: f64,
}

/// Solves one point.
pub fn solve_point(port: &DesignerPort, p: &Point, rans: &Rans) -> Row {
    let start = Instant::now();
    let model = match p.model {
        BatteryModel::Laminar => "laminar",
        BatteryModel::Rans => rans.model,
    }
    .to_string();
    let outcome = Case::from_toml(&port.case_toml_with(p, rans)).and_then(|case| {
        let v = port.velocity(p);
        pipeline::solve(&case, v, |_| {}).map(|s| (case.port_reynolds(v), s.summary))
    });
    let seconds = start.elapsed().as_secs_f64();
    match outcome {
        Ok((re, s)) => Row {
            port: port.name.clone(),
            point: *p,
            model,
            reynolds_port: re,
            answer: s.convergence.name().to_string(),
            ok: s.converged,
            iterations: s.iterations,
            time_steps: s.time_average.as_ref().map_or(0, |t| t.time_steps),
            dp_total_pa: s.dp_total_pa,
            seconds,
        },
        Err(e) => Row {
            port: port.name.clone(),
            point: *p,
            model,
            reynolds_port: 0.0,
            answer: format!("error: {e:#}"),
            ok: false,
            iterations: 0,
            time_steps: 0,
            dp_total_pa: 0.0,
            seconds,
        },
    }
}

/// The table of `rows`, one line per point, and a tally.
pub fn table(rows: &[Row]) -> String {
    let mut out = format!(
        "{:<8} {:<19} {:<6} {:<7} {:>9} {:<14} {:>6} {:>6} {:>12} {:>8}\n",
        "port",
        "model",
        "ends",
        "dir",
        "Re_port",
        "answer",
        "iters",
        "steps",
        "dp_total Pa",
        "wall s"
    );
    for r in rows {
        let answer: String = r.answer.chars().take(60).collect();
        out.push_str(&format!(
            "{:<8} {:<19} {:<6} {:<7} {:>9.0} {:<14} {:>6} {:>6} {:>12.5e} {:>8.2}\n",
            r.port,
            r.model,
            if r.point.closed { "closed" } else { "open" },
            if r.point.reverse {
                "reverse"
            } else {
                "forward"
            },
            r.reynolds_port,
            answer,
            r.iterations,
            r.time_steps,
            r.dp_total_pa,
            r.seconds
        ));
    }
    let ok = rows.iter().filter(|r| r.ok).count();
    let count = |kind: &str| rows.iter().filter(|r| r.answer == kind).count();
    out.push_str(&format!(
        "{ok} of {} points answered: {} by residuals, {} extrapolated, {} by settled integrals, \
         {} time-averaged; {} not converged, {} failed\n",
        rows.len(),
        count("residuals"),
        count("extrapolated"),
        count("integrals"),
        count("time-averaged"),
        count("not-converged"),
        rows.iter()
            .filter(|r| r.answer.starts_with("error"))
            .count()
    ));
    out
}
