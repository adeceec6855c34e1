//! Where a port's loss comes from: its total-pressure drop split by region along the flow (the
//! entry gap, the entry lip, the bore, the exit lip, the exit gap), each region beside the
//! textbook term a designer adds up by hand for the same port (Rennels, Colebrook or
//! Hagen-Poiseuille, Borda-Carnot), and the case key that moves it. The region whose loss lies
//! furthest above its textbook term is the one to redesign. Method: docs/method.md, "Loss budget".

use crate::case::{Case, GeometryKind};
use crate::textbook;
use crate::wall_estimate::darcy_friction;
use geometry::{Outline, PatchKind, R, Z};
use serde::{Deserialize, Serialize};
use solver::fvmesh::FvMesh;
use solver::{report, Flow};

/// Port Reynolds number below which the textbook terms are indicative only: handbook minor-loss
/// coefficients are those of fully turbulent flow (Idelchik's diagrams state them for Re > 1e4).
const TURBULENT_CORRELATIONS_RE: f64 = 1e4;

/// A region whose loss exceeds its textbook term by more than this share of dp_total is named as
/// the one to change (smaller excesses lie within the textbook terms' own scatter, 10-30 %
/// between handbooks for the same fitting: Rennels & Hudson 2012, ch. 10).
const NOTABLE_EXCESS: f64 = 0.10;

/// The loss budget of one solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LossBudget {
    /// The regions in the order the flow meets them.
    pub regions: Vec<Region>,
    /// Sum of the regions' losses, Pa: dp_total of the flow the budget is taken on.
    pub sum_pa: f64,
    /// Sum of the textbook terms, Pa: the loss a designer would estimate by hand.
    pub textbook_sum_pa: f64,
    /// `rho V_port^2 / 2` of the bore's bulk velocity, Pa: the basis of every textbook K.
    pub bore_dynamic_pressure_pa: f64,
    /// The flow whose planes the budget is taken on: "steady", or "time-mean" for a
    /// time-averaged answer (its sum is dp_total of the time-mean flow, which differs from the
    /// time mean of dp_total by what the unsteadiness carries).
    pub flow: String,
    /// Why the textbook terms are only indicative here, when they are.
    #[serde(default)]
    pub textbook_note: Option<String>,
}

/// One region of the budget. Losses are along the flow (positive: a loss) in either direction;
/// dp_total is signed along +z, so the budget sums to its magnitude.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// "entry gap", "entry lip", "bore", "exit lip" or "exit gap", along the flow.
    pub region: String,
    /// Axial extent in the case's coordinates, m (increasing). The entry lip's takes in the
    /// bore's: its loss is that from its face to the bore's far end less the bore's friction.
    pub z_m: [f64; 2],
    /// Total-pressure loss of the region, Pa.
    pub loss_pa: f64,
    /// The textbook term for the same region, Pa.
    pub textbook_pa: f64,
    /// Which textbook term, with its coefficient on `bore_dynamic_pressure_pa`.
    pub textbook: String,
    /// The case key that moves this region's loss.
    pub changed_by: String,
}

/// The port in the frame of the flow (z along it), m: the sleeve radius, the port faces, the
/// ends of the narrowest (bore) radius and the mouth radii at the two faces.
#[derive(Debug, Clone, Copy)]
struct Shape {
    big_r: f64,
    z_max: f64,
    faces: [f64; 2],
    bore: [f64; 2],
    r_bore: f64,
    r_entry: f64,
    r_exit: f64,
}

impl Shape {
    /// `None` for a domain without reservoir gaps at both ends (a pipe or a duct).
    fn of(outline: &Outline) -> Option<Shape> {
        let [z0, z1] = outline.port_z?;
        let z_max = outline.z_max();
        if z0 <= 0.0 || z1 >= z_max {
            return None;
        }
        let big_r = outline.top.first()?[1];
        let body: Vec<[f64; 2]> = outline
            .top
            .iter()
            .copied()
            .filter(|p| p[0] >= z0 && p[0] <= z1)
            .collect();
        let r_bore = body.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let tolerance = 1e-12 * big_r;
        let at_bore: Vec<f64> = body
            .iter()
            .filter(|p| (p[1] - r_bore).abs() <= tolerance)
            .map(|p| p[0])
            .collect();
        let mouth = |z: f64| {
            body.iter()
                .filter(|p| p[0] == z)
                .map(|p| p[1])
                .fold(f64::INFINITY, f64::min)
        };
        Some(Shape {
            big_r,
            z_max,
            faces: [z0, z1],
            bore: [
                at_bore.iter().copied().fold(f64::INFINITY, f64::min),
                at_bore.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            ],
            r_bore,
            r_entry: mouth(z0),
            r_exit: mouth(z1),
        })
    }
}

/// The solved flow's figures the budget is made of, in the frame of the flow.
pub struct SolvedFlow<'a> {
    /// The solver's mesh (mirrored for reverse flow).
    pub mesh: &'a FvMesh,
    /// The flow (the time-mean flow of a time-averaged answer).
    pub flow: &'a Flow,
    /// Effective viscosity on each face, Pa s.
    pub mu_face: &'a [f64],
    /// True when `flow` is a time-mean flow.
    pub time_mean: bool,
}

/// The loss budget of `case` solved at the reservoir velocity `v` (m/s; negative is reverse
/// flow, solved mirrored), or `None` for a domain without reservoir gaps.
pub fn budget(case: &Case, v: f64, solved: &SolvedFlow) -> Option<LossBudget> {
    let reverse = v < 0.0;
    let outline = if reverse {
        case.outline.mirrored()
    } else {
        case.outline.clone()
    };
    let shape = Shape::of(&outline)?;
    let (mesh, flow) = (solved.mesh, solved.flow);
    let rho = case.fluid.density_kg_m3;
    let p0_in = report::flux_weighted_total_pressure(mesh, flow, rho, PatchKind::Inlet)?;
    let p0_out = report::flux_weighted_total_pressure(mesh, flow, rho, PatchKind::Outlet)?;
    let plane = |z: f64| report::plane_total_pressure(mesh, flow, rho, z);
    let [z0, z1] = shape.faces;
    let [za, zb] = shape.bore;
    let (p0_face_in, p0_bore_end, p0_face_out) = (plane(z0)?, plane(zb)?, plane(z1)?);
    // The bore's wall shear, over its cross-section: the friction loss of the straight bore.
    let bore_area = std::f64::consts::PI * shape.r_bore * shape.r_bore;
    let g = &mesh.mesh;
    let bore_faces = g.patch(PatchKind::PortWall)?.faces().filter(|&f| {
        let c = g.face_centre[f];
        (c[R] - shape.r_bore).abs() <= 1e-9 * shape.big_r && c[Z] >= za && c[Z] <= zb
    });
    let (_, shear) = report::wall_force_z_of(mesh, flow, solved.mu_face, bore_faces);
    let friction = shear / bore_area;
    let losses = [
        p0_in - p0_face_in.1,
        p0_face_in.1 - p0_bore_end.1 - friction,
        friction,
        p0_bore_end.1 - p0_face_out.1,
        p0_face_out.1 - p0_out,
    ];
    // The entry lip's loss is that from its face to the bore's end less the bore's friction:
    // its extent takes in the bore, where the vena contracta mixes out.
    let extents = [[0.0, z0], [z0, zb], [za, zb], [zb, z1], [z1, shape.z_max]];
    let q = 0.5 * rho * case.port_velocity(v).powi(2);
    let re = case.port_reynolds(v);
    let terms = textbook_terms(&shape, re, case.kind == GeometryKind::Profile);
    let keys = changed_by(case.kind, reverse);
    let names = ["entry gap", "entry lip", "bore", "exit lip", "exit gap"];
    let regions: Vec<Region> = (0..5)
        .map(|i| {
            let [a, b] = extents[i];
            let z_m = if reverse {
                [shape.z_max - b, shape.z_max - a]
            } else {
                [a, b]
            };
            Region {
                region: names[i].to_string(),
                z_m,
                loss_pa: losses[i],
                textbook_pa: terms[i].0 * q,
                textbook: terms[i].1.clone(),
                changed_by: keys[i].to_string(),
            }
        })
        .collect();
    Some(LossBudget {
        sum_pa: regions.iter().map(|r| r.loss_pa).sum(),
        textbook_sum_pa: regions.iter().map(|r| r.textbook_pa).sum(),
        regions,
        bore_dynamic_pressure_pa: q,
        flow: if solved.time_mean {
            "time-mean"
        } else {
            "steady"
        }
        .to_string(),
        textbook_note: (re < TURBULENT_CORRELATIONS_RE).then(|| {
            format!(
                "at Re_port = {re:.0} the textbook minor losses, correlations of fully turbulent \
                 flow (Re above about 1e4), are indicative only"
            )
        }),
    })
}

/// The textbook coefficient (on the bore's dynamic pressure) and its description for each of
/// the five regions, at port Reynolds number `re`.
fn textbook_terms(s: &Shape, re: f64, drawn: bool) -> [(f64, String); 5] {
    // A drawn wall's ends are taken as a straight cone between them.
    let as_drawn = if drawn {
        " (a straight cone through the drawn wall's ends)"
    } else {
        ""
    };
    let f = darcy_friction(re);
    let beta = s.r_bore / s.big_r;
    let [z0, z1] = s.faces;
    let [za, zb] = s.bore;
    let curtain = 2.0 * s.r_entry * z0 / (s.r_bore * s.r_bore);
    let gap = (
        0.0,
        format!(
            "none: a textbook port draws from a free reservoir (this gap's curtain 2 pi r h is \
             {curtain:.2} of the bore's area)"
        ),
    );
    let entry = if s.r_entry > s.r_bore {
        let depth = s.r_entry - s.r_bore;
        let angle = 2.0 * (depth / (za - z0)).atan().to_degrees();
        let c_b = depth / (s.big_r - s.r_bore);
        // With the cone wall's own friction, as Rennels' conical contraction adds it.
        let cone_friction =
            f * (1.0 - (s.r_bore / s.r_entry).powi(4)) / (8.0 * (0.5 * angle.to_radians()).sin());
        let k = textbook::bevelled_contraction(beta, c_b, angle) + cone_friction;
        (
            k,
            format!(
                "Rennels bevelled contraction ({angle:.0} deg included, C_B {c_b:.2}) with its \
                 cone's friction{as_drawn}, K = {k:.3}"
            ),
        )
    } else {
        let k = textbook::rennels_contraction(beta);
        (k, format!("Rennels sharp-edged contraction, K = {k:.3}"))
    };
    let l_over_d = (zb - za) / (2.0 * s.r_bore);
    let law = if re < 2300.0 {
        "Hagen-Poiseuille 64/Re"
    } else {
        "Colebrook smooth-pipe"
    };
    let bore = (
        f * l_over_d,
        format!("{law} friction f = {f:.4} over L/d = {l_over_d:.2}"),
    );
    let exit_lip = if s.r_exit > s.r_bore {
        let angle = 2.0 * ((s.r_exit - s.r_bore) / (z1 - zb)).atan().to_degrees();
        let k = textbook::conical_diffuser(s.r_bore / s.r_exit, angle, f);
        (
            k,
            format!(
                "Rennels conical diffuser ({angle:.0} deg included, to d = {:.4} m){as_drawn}, \
                 K = {k:.3}",
                2.0 * s.r_exit
            ),
        )
    } else {
        (
            0.0,
            "none: a square-edged exit expands in the gap".to_string(),
        )
    };
    let mouth = (s.r_bore / s.r_exit).powi(4);
    let k_exit = textbook::borda_carnot((s.r_exit / s.big_r).powi(2)) * mouth;
    let exit_gap = (
        k_exit,
        format!("Borda-Carnot exit of the mouth's jet into the sleeve, K = {k_exit:.3}"),
    );
    [gap, entry, bore, exit_lip, exit_gap]
}

/// The case key that moves each region's loss, along the flow.
fn changed_by(kind: GeometryKind, reverse: bool) -> [&'static str; 5] {
    let (entry_gap, exit_gap) = if reverse {
        ("geometry.downstream_length", "geometry.upstream_length")
    } else {
        ("geometry.upstream_length", "geometry.downstream_length")
    };
    match kind {
        GeometryKind::Profile => [
            entry_gap,
            "geometry.wall",
            "geometry.wall",
            "geometry.wall",
            exit_gap,
        ],
        _ => {
            let (entry, exit) = if reverse {
                ("geometry.outlet", "geometry.inlet")
            } else {
                ("geometry.inlet", "geometry.outlet")
            };
            [
                entry_gap,
                entry,
                "geometry.port_length, geometry.port_diameter",
                exit,
                exit_gap,
            ]
        }
    }
}

/// The part of the port to redesign: of the entry (gap and lip), the bore and the exit (lip and
/// gap), the one whose loss lies furthest above its textbook terms, when that excess is over
/// [`NOTABLE_EXCESS`] of `dp_total_pa`. A gap and its lip go together: a fitting's loss falls on
/// both sides of its face plane (a diffuser's mixing past its mouth, a thin gap's contraction
/// inside the lip), so neither alone is compared with its textbook term.
pub fn advice(b: &LossBudget, dp_total_pa: f64) -> Option<String> {
    let dp_total_pa = dp_total_pa.abs();
    let parts: [(&str, &[usize]); 3] = [
        ("entry gap and lip", &[0, 1]),
        ("bore", &[2]),
        ("exit lip and gap", &[3, 4]),
    ];
    let (name, loss, textbook, terms, keys) = parts
        .iter()
        .filter(|(_, members)| members.iter().all(|&i| i < b.regions.len()))
        .map(|(name, members)| {
            let regions: Vec<&Region> = members.iter().map(|&i| &b.regions[i]).collect();
            let terms: Vec<&str> = regions
                .iter()
                .filter(|r| r.textbook_pa > 0.0)
                .map(|r| r.textbook.as_str())
                .collect();
            let mut keys: Vec<&str> = regions.iter().map(|r| r.changed_by.as_str()).collect();
            keys.dedup();
            (
                *name,
                regions.iter().map(|r| r.loss_pa).sum::<f64>(),
                regions.iter().map(|r| r.textbook_pa).sum::<f64>(),
                terms.join("; "),
                keys.join(" or "),
            )
        })
        .max_by(|x, y| (x.1 - x.2).total_cmp(&(y.1 - y.2)))?;
    let excess = loss - textbook;
    (excess > NOTABLE_EXCESS * dp_total_pa).then(|| {
        format!(
            "the {name} carry {:.0} % of dp_total, {excess:.3e} Pa above the textbook ({terms}): \
             changing {keys} is what moves it",
            100.0 * loss / dp_total_pa,
        )
    })
}

/// The budget of one solve as lines of text: its basis, then a line per region (extent, loss,
/// share of `dp_total_pa`, textbook term), then the region to redesign when there is one.
pub fn lines(b: &LossBudget, dp_total_pa: f64) -> Vec<String> {
    let dp_total_pa = dp_total_pa.abs();
    let mut out = vec![format!(
        "loss budget along the flow ({} flow): regions sum to {:.4e} Pa (|dp_total| {:.4e} Pa); \
         the textbook terms of the same port to {:.4e} Pa",
        b.flow, b.sum_pa, dp_total_pa, b.textbook_sum_pa
    )];
    out.push(format!(
        "  {:<10} {:>17} {:>11} {:>7} {:>13}  textbook term",
        "region", "z [m]", "loss [Pa]", "share", "textbook [Pa]"
    ));
    for r in &b.regions {
        out.push(format!(
            "  {:<10} {:>8.4}-{:<8.4} {:>11.4e} {:>6.1}% {:>13.4e}  {}",
            r.region,
            r.z_m[0],
            r.z_m[1],
            r.loss_pa,
            100.0 * r.loss_pa / dp_total_pa,
            r.textbook_pa,
            r.textbook
        ));
    }
    if let Some(note) = &b.textbook_note {
        out.push(format!("  note: {note}"));
    }
    if let Some(a) = advice(b, dp_total_pa) {
        out.push(format!("  {a}"));
    }
    out
}

/// The budgets of a sweep as a table: a row per velocity with each region's loss and, in
/// brackets, its textbook term (Pa), then the sum over dp_total.
pub fn sweep_lines(points: &[(f64, f64, &LossBudget)]) -> Vec<String> {
    let Some((_, _, first)) = points.first() else {
        return Vec::new();
    };
    let mut header = format!("{:>12}", "v [m/s]");
    for r in &first.regions {
        header.push_str(&format!(" {:>19}", r.region));
    }
    header.push_str(&format!(" {:>12}", "sum/|dp_tot|"));
    let mut out = vec![
        "loss budget along the flow, Pa: CFD [textbook] per region (entry = the end the flow \
         comes from; summary.json holds each region's extent and textbook term)"
            .to_string(),
        header,
    ];
    for (v, dp_total, b) in points {
        let mut row = format!("{v:>12.5}");
        for r in &b.regions {
            row.push_str(&format!(
                " {:>19}",
                format!("{:.3e} [{:.2e}]", r.loss_pa, r.textbook_pa)
            ));
        }
        row.push_str(&format!(" {:>12.4}", b.sum_pa / dp_total.abs()));
        out.push(row);
    }
    out
}

/// The budget as a markdown table (region, extent, loss, share, textbook term, key).
pub fn markdown(b: &LossBudget, dp_total_pa: f64) -> String {
    let dp_total_pa = dp_total_pa.abs();
    let mut r = String::from(
        "| region | z [m] | loss [Pa] | share of dp_total | textbook [Pa] | textbook term | changed by |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for g in &b.regions {
        r.push_str(&format!(
            "| {} | {:.4}-{:.4} | {:.4e} | {:.1} % | {:.4e} | {} | `{}` |\n",
            g.region,
            g.z_m[0],
            g.z_m[1],
            g.loss_pa,
            100.0 * g.loss_pa / dp_total_pa,
            g.textbook_pa,
            g.textbook,
            g.changed_by
        ));
    }
    r.push_str(&format!(
        "| sum | | {:.4e} | {:.1} % | {:.4e} | | |\n",
        b.sum_pa,
        100.0 * b.sum_pa / dp_total_pa,
        b.textbook_sum_pa
    ));
    r
}
