//! The TOML case file: schema (serde), defaults and validation.
//!
//! Parsing is two-staged so that every mistake gets one clear message naming the key, the value
//! and what is allowed: serde reads a permissive raw form (kind-dependent keys are optional,
//! unknown keys are refused), then `Case::from_raw` checks each value and builds the geometry
//! outline and the solver settings. See the README for the reference table of every key.

use geometry::{MeshControls, Outline, PortEnd};
use serde::Deserialize;
use solver::{Fluid, SolverSettings};
use thiserror::Error;

/// A case-file value that cannot be used. Exit code 2.
#[derive(Debug, Error, Clone, PartialEq)]
#[error(
    "{} = {}: {}",
    shortened(key),
    shortened(value),
    shortened_words(&dynamics::error::compact_numbers(allowed))
)]
pub struct CaseError {
    /// Dotted key, e.g. `flow.velocity`.
    pub key: String,
    /// The value as found (or `(missing)`).
    pub value: String,
    /// What is allowed.
    pub allowed: String,
}

/// Inlet turbulence intensity u'/U: fully developed pipe flow has 0.16 Re^(-1/8) (Russo & Basse
/// 2016), 2.2 % even at Re 1e7, so below 0.1 % is no real inlet; 5e-324 gives k = 0 and a NaN.
const TURBULENCE_INTENSITY_RANGE: [f64; 2] = [1e-3, 1.0];

/// Smallest inlet turbulence length scale, m: Kolmogorov's (nu^3 / eps)^(1/4) with
/// eps ~ U^3 / d is about 6 um in the seed port at 2.6 m/s, so no eddy is smaller than 1 um;
/// 5e-324 m makes epsilon overflow and the solve end in a NaN.
const MIN_TURBULENCE_LENGTH_SCALE_M: f64 = 1e-6;

/// Longest case name, characters: it titles every plot.
const MAX_NAME_CHARS: usize = 100;

/// Longest value an error message quotes in full, characters: a line of a terminal.
const MAX_QUOTED_CHARS: usize = 80;

/// `value` as a message quotes it: whole when short, else its start and its length, so a
/// 10 MB value does not flood the terminal.
fn shortened(value: &str) -> String {
    let value = &dynamics::error::compact_numbers(value);
    let n = value.chars().count();
    if n <= MAX_QUOTED_CHARS {
        return value.to_string();
    }
    let head: String = value.chars().take(MAX_QUOTED_CHARS / 2).collect();
    format!("{head}... ({n} characters)")
}

/// `text` with every word longer than a quoted value shortened as [`shortened`] does: parsers
/// quote the offending key or variant inside their own messages.
fn shortened_words(text: &str) -> String {
    text.split(' ')
        .map(|w| {
            if w.chars().count() > MAX_QUOTED_CHARS {
                shortened(w)
            } else {
                w.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

pub(crate) fn bad(key: &str, value: impl std::fmt::Display, allowed: &str) -> CaseError {
    CaseError {
        key: key.to_string(),
        value: value.to_string(),
        allowed: allowed.to_string(),
    }
}

fn missing(key: &str, allowed: &str) -> CaseError {
    bad(key, "(missing)", allowed)
}

/// `value` up to a `#` comment outside any string (a `\"` inside a basic string does not end it).
fn without_comment(value: &str) -> &str {
    let mut quote = None;
    let mut escaped = false;
    for (i, c) in value.char_indices() {
        match (quote, c) {
            (Some('"'), '\\') if !escaped => {
                escaped = true;
                continue;
            }
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), _) if c == q && !escaped => quote = None,
            (None, '#') => return &value[..i],
            _ => {}
        }
        escaped = false;
    }
    value
}

/// serde's "unknown field `x`, expected one of `a`, `b`, ..." as "unknown field `x`: did you mean
/// `a`?" when one key of the same table lies within a third of its length in edits (Damerau-
/// Levenshtein; a typo, not another key); other messages unchanged.
fn nearest_key(message: &str) -> String {
    let Some(rest) = message.strip_prefix("unknown field `") else {
        return message.to_string();
    };
    let Some((unknown, expected)) = rest.split_once('`') else {
        return message.to_string();
    };
    let nearest = expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|k| (strsim::damerau_levenshtein(unknown, k), k))
        .min();
    match nearest {
        Some((d, key)) if d <= (unknown.chars().count() / 3).max(1) => {
            format!("unknown field `{unknown}`: did you mean `{key}`?")
        }
        _ => message.to_string(),
    }
}

/// A TOML or schema error of `text` as one message naming the dotted key, the value as written
/// and what the parser wanted, with its line and column (toml's own message is a multi-line
/// caret drawing). `file_key` names the file when the error is not at a `key = value` line.
pub(crate) fn toml_error(file_key: &str, text: &str, e: &toml::de::Error) -> CaseError {
    // A syntax error belongs to no key: the line after an unclosed array is not the culprit.
    if let Err(syntax) = text.parse::<toml::Table>() {
        let message = syntax.message().trim().replace('\n', " ");
        let at = syntax.span().map_or(0, |s| s.start.min(text.len()));
        let line_no = text[..at].matches('\n').count() + 1;
        let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
        let column = text[line_start..at].chars().count() + 1;
        let line = text[line_start..].lines().next().unwrap_or("").trim();
        return bad(
            file_key,
            format!("line {line_no}: {line}"),
            &format!("{message} (line {line_no}, column {column})"),
        );
    }
    let message = nearest_key(&e.message().trim().replace('\n', " "));
    let Some(at) = e.span().map(|s| s.start.min(text.len())) else {
        return bad(file_key, "(not valid TOML)", &message);
    };
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let line_no = text[..line_start].matches('\n').count() + 1;
    let column = text[line_start..at].chars().count() + 1;
    let line = text[line_start..].lines().next().unwrap_or("").trim();
    let where_ = format!("{message} (line {line_no}, column {column})");
    match line.split_once('=') {
        Some((key, value)) if !line.starts_with('[') => {
            // The table the line belongs to: the last `[header]` above it.
            let table = text[..line_start]
                .lines()
                .map(str::trim)
                .rfind(|l| l.starts_with('['))
                .map(|h| h.trim_matches(|c| c == '[' || c == ']').trim());
            let key = key.trim().trim_matches('"');
            let dotted = table.map_or(key.to_string(), |t| format!("{t}.{key}"));
            bad(&dotted, without_comment(value).trim(), &where_)
        }
        _ => bad(file_key, format!("line {line_no}: {line}"), &where_),
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCase {
    name: Option<String>,
    fluid: Option<RawFluid>,
    geometry: Option<RawGeometry>,
    flow: Option<RawFlow>,
    #[serde(default)]
    mesh: RawMesh,
    #[serde(default)]
    solver: SolverSettings,
}

/// `[mesh]`: the mesher's controls plus the wall y+ the application turns into a cell height.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMesh {
    radial_cells: Option<usize>,
    aspect_ratio: Option<f64>,
    wall_grading: Option<f64>,
    min_block_cells: Option<usize>,
    first_cell_yplus: Option<f64>,
}

/// Range of `mesh.first_cell_yplus`: from a resolved viscous sublayer to the top of the log layer.
pub const FIRST_CELL_YPLUS_RANGE: std::ops::RangeInclusive<f64> = 0.1..=300.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFluid {
    density: Option<f64>,
    viscosity: Option<f64>,
    mean_pressure: Option<f64>,
    vapour_pressure: Option<f64>,
}

/// Mean absolute pressure of an unpressurised absorber: one standard atmosphere, Pa.
pub const DEFAULT_MEAN_PRESSURE_PA: f64 = 101_325.0;
/// Vapour pressure of water at 20 C, Pa (IAPWS-95 saturation pressure, 2.3393 kPa).
pub const DEFAULT_VAPOUR_PRESSURE_PA: f64 = 2_339.3;

/// What a single-phase solve assumes of the pressure level: the liquid stays above its vapour
/// pressure everywhere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureLevel {
    /// Mean absolute pressure of the fluid in the absorber (its charge pressure), Pa.
    pub mean_pressure_pa: f64,
    /// Vapour pressure of the liquid, Pa.
    pub vapour_pressure_pa: f64,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RawEnd {
    Named(String),
    Cone(RawCone),
    Other(toml::Value),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCone {
    cone_half_angle_deg: f64,
    mouth_diameter: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGeometry {
    kind: Option<String>,
    reservoir_diameter: Option<f64>,
    port_diameter: Option<f64>,
    port_length: Option<f64>,
    upstream_length: Option<f64>,
    downstream_length: Option<f64>,
    inlet: Option<RawEnd>,
    outlet: Option<RawEnd>,
    diameter: Option<f64>,
    length: Option<f64>,
    /// Read as lists of any length so that a point with more or fewer than two coordinates is
    /// refused by name (a fixed `[f64; 2]` would silently drop a third value).
    wall: Option<Vec<Vec<f64>>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFlow {
    model: Option<String>,
    velocity: Option<f64>,
    velocities: Option<Vec<f64>>,
    sleeve: Option<String>,
    ends: Option<String>,
    /// The key `ends` replaced; read only to say so.
    outlet_boundary: Option<toml::Value>,
    inlet_profile: Option<String>,
    turbulence_intensity: Option<f64>,
    turbulence_length_scale: Option<f64>,
}

/// What closes the domain at its two end planes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndsKind {
    /// The device's closed reservoirs: both end planes are the end plugs, walls moving with the
    /// sleeve through which the fluid passes at the uniform velocity U (the source study's ends);
    /// the pressure level is referenced in one cell. The default of `port` and `profile`.
    Closed,
    /// An open system: a velocity inlet upstream and a fixed static pressure (0 Pa gauge)
    /// downstream, through which the flow leaves freely. The default of `pipe`.
    Open,
}

impl EndsKind {
    /// The case-file name of the ends.
    pub fn name(self) -> &'static str {
        match self {
            EndsKind::Closed => "closed",
            EndsKind::Open => "open",
        }
    }

    /// What the ends are, in a few words for reports.
    pub fn description(self) -> &'static str {
        match self {
            EndsKind::Closed => "the closed reservoirs' end plugs, moving with the sleeve",
            EndsKind::Open => "velocity inlet and fixed-pressure outlet: an open system",
        }
    }
}

/// The inlet plane's velocity distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InletKind {
    /// Uniform axial velocity.
    Uniform,
    /// Fully developed Hagen-Poiseuille profile (pipes only).
    Parabolic,
}

/// The turbulence model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    /// No turbulence model: laminar Navier-Stokes.
    Laminar,
    /// A RANS model of the solver's registry, by its name (`"k-epsilon"`).
    Rans(&'static str),
}

impl Model {
    /// The case-file name of the model.
    pub fn name(self) -> &'static str {
        match self {
            Model::Laminar => "laminar",
            Model::Rans(name) => name,
        }
    }

    /// The registry entry of a RANS model; `None` in laminar flow.
    pub fn turbulence(self) -> Option<&'static solver::turbulence::ModelEntry> {
        match self {
            Model::Laminar => None,
            Model::Rans(name) => solver::turbulence::model(name),
        }
    }

    /// The names of the model's transported fields (none in laminar flow).
    pub fn equations(self) -> Vec<&'static str> {
        self.turbulence()
            .map_or(Vec::new(), |m| m.equations.to_vec())
    }
}

/// What kind of domain the case describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GeometryKind {
    /// A straight pipe.
    Pipe,
    /// A port between two reservoirs (sudden or conical ends).
    Port,
    /// A user-drawn port wall between two reservoirs.
    Profile,
}

/// Flow conditions of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowSpec {
    /// Turbulence model.
    pub model: Model,
    /// Relative (reservoir bulk) velocity for `solve`, m/s.
    pub velocity: Option<f64>,
    /// Velocities for `sweep`, m/s.
    pub velocities: Vec<f64>,
    /// True when the sleeve moves with the bulk velocity (port frame).
    pub sleeve_moving: bool,
    /// What closes the two end planes.
    pub ends: EndsKind,
    /// Inlet velocity distribution.
    pub inlet: InletKind,
    /// Inlet turbulence intensity `u'/U` (fraction), for k-epsilon.
    pub turbulence_intensity: f64,
    /// Inlet turbulence length scale, m, for k-epsilon (default 0.07 x inlet diameter).
    pub turbulence_length_scale_m: f64,
}

/// A validated case.
#[derive(Debug, Clone)]
pub struct Case {
    /// Case name, used in output.
    pub name: String,
    /// Fluid properties.
    pub fluid: Fluid,
    /// Domain kind.
    pub kind: GeometryKind,
    /// Domain outline.
    pub outline: Outline,
    /// Reservoir (or pipe) diameter at the inlet plane, m.
    pub inlet_diameter_m: f64,
    /// Narrowest wall diameter (the port bore), m.
    pub port_diameter_m: f64,
    /// Mesh controls.
    pub mesh: MeshControls,
    /// First-cell y+ the walls are meshed for (`mesh.first_cell_yplus`, else the model's own when
    /// the case sets no `mesh.wall_grading`), from the estimated wall shear at each velocity;
    /// `None` grades by `mesh.wall_grading`.
    pub first_cell_yplus: Option<f64>,
    /// Flow conditions.
    pub flow: FlowSpec,
    /// SIMPLE controls.
    pub solver: SolverSettings,
    /// `fluid.mean_pressure` and `fluid.vapour_pressure`, for the cavitation check.
    pub pressure_level: PressureLevel,
}

/// `geometry.wall` as `[z, r]` pairs: each point must hold exactly two numbers.
fn wall_points(wall: &[Vec<f64>]) -> Result<Vec<[f64; 2]>, CaseError> {
    wall.iter()
        .enumerate()
        .map(|(i, p)| match p.as_slice() {
            &[z, r] => Ok([z, r]),
            _ => Err(bad(
                &format!("geometry.wall[{i}]"),
                format!("{p:?}"),
                "must be one [z, r] pair in m (two numbers)",
            )),
        })
        .collect()
}

fn need(v: Option<f64>, key: &str, what: &str) -> Result<f64, CaseError> {
    v.ok_or_else(|| missing(key, what))
}

/// Checks a relative velocity: finite, non-zero, |v| <= 100 m/s.
pub fn check_velocity(key: &str, v: f64) -> Result<f64, CaseError> {
    // The damping table's own range (1 nm/s: no sleeve moves slower; below it the mesh's wall
    // cells, sized from the wall shear, underflow).
    let min = dynamics::damping::table::MIN_SPEED_M_S;
    if v.is_finite() && (min..=100.0).contains(&v.abs()) {
        Ok(v)
    } else {
        Err(bad(
            key,
            v,
            &format!(
                "must be a velocity in m/s with {min:e} <= |v| <= 100 (zero flow has no damping \
                 coefficient; negative means reverse flow)"
            ),
        ))
    }
}

/// Densities of a liquid or gas, kg/m^3: from a rarefied gas to beyond mercury (13.5e3).
const DENSITY_RANGE_KG_M3: [f64; 2] = [1e-3, 1e5];
/// Dynamic viscosities, Pa s: from a gas (1e-5) to a stiff grease (1e4), with room.
const VISCOSITY_RANGE_PA_S: [f64; 2] = [1e-7, 1e5];

fn port_end(key: &str, raw: Option<RawEnd>, reservoir_d: f64) -> Result<PortEnd, CaseError> {
    match raw {
        None => Ok(PortEnd::Sudden),
        Some(RawEnd::Named(s)) if s == "sudden" => Ok(PortEnd::Sudden),
        Some(RawEnd::Named(s)) => Err(bad(
            key,
            format!("{s:?}"),
            "must be \"sudden\" or { cone_half_angle_deg = <deg>, mouth_diameter = <m> }",
        )),
        Some(RawEnd::Cone(RawCone {
            cone_half_angle_deg,
            mouth_diameter,
        })) => Ok(PortEnd::Cone {
            half_angle_deg: cone_half_angle_deg,
            mouth_diameter_m: mouth_diameter.unwrap_or(reservoir_d),
        }),
        Some(RawEnd::Other(v)) => Err(bad(
            key,
            v.to_string(),
            "must be \"sudden\" or { cone_half_angle_deg = <deg>, mouth_diameter = <m> } (only these two keys; \
             mouth_diameter defaults to reservoir_diameter)",
        )),
    }
}

impl Case {
    /// Parses and validates a case from TOML text.
    pub fn from_toml(text: &str) -> Result<Case, anyhow::Error> {
        let raw: RawCase = toml::from_str(text).map_err(|e| toml_error("case file", text, &e))?;
        Case::from_raw(raw)
    }

    /// The case of `text` solved with the RANS model `model` instead (the model spread of
    /// `sweep --spread` and `run`): `flow.model` replaced and `mesh.first_cell_yplus` set to the
    /// first-cell y+ that model's wall treatment is advised for (`WallRange::advised`: 50 for the
    /// log-law k-epsilon, 0.5 for SST), so that each model is meshed for the range its own wall
    /// treatment holds in and not for the other's; every other key stays. `key` names the option
    /// that asked for it in the errors.
    pub fn with_model(text: &str, model: &str, key: &str) -> Result<Case, anyhow::Error> {
        let case = Case::from_toml(text)?;
        let names: Vec<String> = solver::turbulence::MODELS
            .iter()
            .map(|m| format!("{:?}", m.name))
            .collect();
        let Some(entry) = solver::turbulence::model(model) else {
            return Err(bad(
                key,
                format!("{model:?}"),
                &format!("must be one of {}", names.join(", ")),
            )
            .into());
        };
        if case.flow.model == Model::Laminar {
            return Err(bad(
                key,
                format!("{model:?}"),
                "needs a turbulent case: flow.model is \"laminar\", whose flow no RANS model describes",
            )
            .into());
        }
        if case.flow.model == Model::Rans(entry.name) {
            return Err(bad(
                key,
                format!("{model:?}"),
                &format!(
                    "must differ from the case's flow.model; one of {}",
                    names.join(", ")
                ),
            )
            .into());
        }
        let mut table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| toml_error("case file", text, &e))?;
        if let Some(toml::Value::Table(flow)) = table.get_mut("flow") {
            flow.insert("model".into(), toml::Value::String(entry.name.into()));
        }
        let mesh = table
            .entry("mesh")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let toml::Value::Table(mesh) = mesh {
            mesh.insert(
                "first_cell_yplus".into(),
                toml::Value::Float(entry.wall_yplus.advised),
            );
        }
        let text = toml::to_string(&table).map_err(|e| anyhow::anyhow!("case file: {e}"))?;
        Case::from_toml(&text)
    }

    fn from_raw(raw: RawCase) -> Result<Case, anyhow::Error> {
        let name = raw
            .name
            .ok_or_else(|| missing("name", "a case name (string)"))?;
        // The name titles plots (SVG, which no control character may enter) and names folders.
        if name.trim().is_empty()
            || name.contains(['/', '\\'])
            || name.chars().any(char::is_control)
            || name.chars().count() > MAX_NAME_CHARS
        {
            return Err(bad(
                "name",
                format!("{name:?}"),
                &format!(
                    "a non-empty name of at most {MAX_NAME_CHARS} characters, without path separators \
                     or control characters"
                ),
            )
            .into());
        }
        let rf = raw
            .fluid
            .ok_or_else(|| missing("fluid", "a [fluid] table with density and viscosity"))?;
        let density = need(rf.density, "fluid.density", "a density in kg/m^3 > 0")?;
        let viscosity = need(
            rf.viscosity,
            "fluid.viscosity",
            "a dynamic viscosity in Pa s > 0",
        )?;
        for (key, v, [lo, hi], unit) in [
            ("fluid.density", density, DENSITY_RANGE_KG_M3, "kg/m^3"),
            ("fluid.viscosity", viscosity, VISCOSITY_RANGE_PA_S, "Pa s"),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(bad(key, v, &format!("must lie in [{lo:e}, {hi:e}] {unit}")).into());
            }
        }
        let pressure_level = PressureLevel {
            mean_pressure_pa: rf.mean_pressure.unwrap_or(DEFAULT_MEAN_PRESSURE_PA),
            vapour_pressure_pa: rf.vapour_pressure.unwrap_or(DEFAULT_VAPOUR_PRESSURE_PA),
        };
        if !(pressure_level.mean_pressure_pa.is_finite() && pressure_level.mean_pressure_pa > 0.0) {
            return Err(bad(
                "fluid.mean_pressure",
                pressure_level.mean_pressure_pa,
                "must be an absolute pressure > 0 Pa",
            )
            .into());
        }
        if !(pressure_level.vapour_pressure_pa.is_finite()
            && pressure_level.vapour_pressure_pa >= 0.0
            && pressure_level.vapour_pressure_pa < pressure_level.mean_pressure_pa)
        {
            return Err(bad(
                "fluid.vapour_pressure",
                pressure_level.vapour_pressure_pa,
                "must be >= 0 Pa and below fluid.mean_pressure (else the liquid boils at rest)",
            )
            .into());
        }
        let g = raw
            .geometry
            .ok_or_else(|| missing("geometry", "a [geometry] table"))?;
        let kind_name = g
            .kind
            .clone()
            .ok_or_else(|| missing("geometry.kind", "\"pipe\", \"port\" or \"profile\""))?;
        let mouth = |end: &Option<RawEnd>| match end {
            Some(RawEnd::Cone(c)) => c.mouth_diameter,
            _ => None,
        };
        let diameters: Vec<(&str, f64)> = [
            ("geometry.diameter", g.diameter),
            ("geometry.reservoir_diameter", g.reservoir_diameter),
            ("geometry.port_diameter", g.port_diameter),
            ("geometry.inlet.mouth_diameter", mouth(&g.inlet)),
            ("geometry.outlet.mouth_diameter", mouth(&g.outlet)),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect();
        let gaps: Vec<(&str, f64)> = [
            ("geometry.upstream_length", g.upstream_length),
            ("geometry.downstream_length", g.downstream_length),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect();
        let lengths: Vec<(&str, f64)> = [
            ("geometry.length", g.length),
            ("geometry.port_length", g.port_length),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .chain(gaps.iter().copied())
        .collect();
        crate::dimensions::check_sizes(&crate::dimensions::Sizes {
            diameters_m: &diameters,
            lengths_m: &lengths,
            gaps_m: &gaps,
            reservoir_diameter_m: g.reservoir_diameter.or(g.diameter),
        })?;
        let length = "a length in m > 0";
        let given: Vec<(&str, bool)> = vec![
            ("reservoir_diameter", g.reservoir_diameter.is_some()),
            ("port_diameter", g.port_diameter.is_some()),
            ("port_length", g.port_length.is_some()),
            ("upstream_length", g.upstream_length.is_some()),
            ("downstream_length", g.downstream_length.is_some()),
            ("inlet", g.inlet.is_some()),
            ("outlet", g.outlet.is_some()),
            ("diameter", g.diameter.is_some()),
            ("length", g.length.is_some()),
            ("wall", g.wall.is_some()),
        ];
        let allowed: &[&str] = match kind_name.as_str() {
            "pipe" => &["diameter", "length"],
            "port" => &[
                "reservoir_diameter",
                "port_diameter",
                "port_length",
                "upstream_length",
                "downstream_length",
                "inlet",
                "outlet",
            ],
            "profile" => &[
                "reservoir_diameter",
                "upstream_length",
                "downstream_length",
                "wall",
            ],
            _ => &[],
        };
        if let Some((k, _)) = given
            .iter()
            .find(|(k, present)| *present && !allowed.is_empty() && !allowed.contains(k))
        {
            return Err(bad(
                &format!("geometry.{k}"),
                "(given)",
                &format!(
                    "is not a key of kind = {kind_name:?} (its keys: {})",
                    allowed.join(", ")
                ),
            )
            .into());
        }
        let (kind, outline, inlet_d) = match kind_name.as_str() {
            "pipe" => {
                let d = need(g.diameter, "geometry.diameter", length)?;
                let l = need(g.length, "geometry.length", length)?;
                (GeometryKind::Pipe, Outline::pipe(d, l)?, d)
            }
            "port" => {
                let big_d = need(g.reservoir_diameter, "geometry.reservoir_diameter", length)?;
                let d = need(g.port_diameter, "geometry.port_diameter", length)?;
                let l = need(g.port_length, "geometry.port_length", length)?;
                let up = need(g.upstream_length, "geometry.upstream_length", length)?;
                let down = need(g.downstream_length, "geometry.downstream_length", length)?;
                let inlet = port_end("geometry.inlet", g.inlet, big_d)?;
                let outlet = port_end("geometry.outlet", g.outlet, big_d)?;
                (
                    GeometryKind::Port,
                    Outline::port(big_d, d, l, up, down, inlet, outlet)?,
                    big_d,
                )
            }
            "profile" => {
                let big_d = need(g.reservoir_diameter, "geometry.reservoir_diameter", length)?;
                let up = need(g.upstream_length, "geometry.upstream_length", length)?;
                let down = need(g.downstream_length, "geometry.downstream_length", length)?;
                let wall = g.wall.as_deref().ok_or_else(|| {
                    missing(
                        "geometry.wall",
                        "a list of [z, r] points in m, z from the upstream port face",
                    )
                })?;
                let wall = wall_points(wall)?;
                (
                    GeometryKind::Profile,
                    Outline::profile(big_d, up, down, &wall)?,
                    big_d,
                )
            }
            other => {
                return Err(bad(
                    "geometry.kind",
                    format!("{other:?}"),
                    "must be \"pipe\", \"port\" or \"profile\"",
                )
                .into())
            }
        };

        let d = MeshControls::default();
        let mesh = MeshControls {
            radial_cells: raw.mesh.radial_cells.unwrap_or(d.radial_cells),
            aspect_ratio: raw.mesh.aspect_ratio.unwrap_or(d.aspect_ratio),
            wall_grading: raw.mesh.wall_grading.unwrap_or(d.wall_grading),
            min_block_cells: raw.mesh.min_block_cells.unwrap_or(d.min_block_cells),
            ..d
        };
        mesh.validate()?;
        if let Some(y) = raw.mesh.first_cell_yplus {
            if !(y.is_finite() && FIRST_CELL_YPLUS_RANGE.contains(&y)) {
                return Err(bad(
                    "mesh.first_cell_yplus",
                    y,
                    &format!(
                        "must lie in [{}, {}] (1 resolves the viscous sublayer, 30-100 suits wall functions)",
                        FIRST_CELL_YPLUS_RANGE.start(),
                        FIRST_CELL_YPLUS_RANGE.end()
                    ),
                )
                .into());
            }
        }
        let flow = flow_spec(raw.flow, kind, inlet_d)?;
        validate_solver(&raw.solver)?;
        let port_d = 2.0 * outline.r_min();
        let fastest = flow
            .velocity
            .map(|v| ("flow.velocity", v))
            .into_iter()
            .chain(flow.velocities.iter().map(|&v| ("flow.velocities", v)))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        if let Some((key, v)) = fastest {
            crate::dimensions::check_port_flow(&crate::dimensions::PortFlow {
                velocity: (key, v.abs()),
                reservoir_diameter_m: inlet_d,
                port_diameter_m: port_d,
                density_kg_m3: density,
                viscosity_pa_s: viscosity,
            })?;
        }
        Ok(Case {
            name,
            fluid: Fluid {
                density_kg_m3: density,
                viscosity_pa_s: viscosity,
            },
            kind,
            outline,
            inlet_diameter_m: inlet_d,
            port_diameter_m: port_d,
            mesh,
            // The model's wall mesh unless the case chose one: its own y+, or a grading ratio.
            first_cell_yplus: raw.mesh.first_cell_yplus.or(match raw.mesh.wall_grading {
                Some(_) => None,
                None => flow
                    .model
                    .turbulence()
                    .and_then(|m| m.wall_yplus.mesh_default),
            }),
            flow,
            solver: raw.solver,
            pressure_level,
        })
    }

    /// The port as the absorber dynamics sees it: reservoir and narrowest-bore diameters, the
    /// fluid, and the bore-equivalent length `L_eq = int A_d / A(z) dz` (a cone holds more fluid
    /// but moves it slower), so the port fluid's mass is `rho A_d L_eq` and the lever `(D/d)^2`.
    /// `None` for an outline without a port body (a plain pipe).
    pub fn hydraulic_port(&self) -> Option<dynamics::HydraulicPort> {
        if self.kind == GeometryKind::Pipe {
            return None;
        }
        Some(dynamics::HydraulicPort {
            reservoir_diameter_m: self.inlet_diameter_m,
            port_diameter_m: self.port_diameter_m,
            port_length_m: self.outline.bore_equivalent_length()?,
            density_kg_m3: self.fluid.density_kg_m3,
        })
    }

    /// The mesh controls at reservoir velocity `v` (m/s): with `mesh.first_cell_yplus`, the wall
    /// cells are as high as the wall shear estimated at `v` asks for.
    pub fn mesh_controls(&self, v: f64) -> MeshControls {
        MeshControls {
            wall_cell_m: self
                .first_cell_yplus
                .map(|y| crate::wall_estimate::wall_cell_height(self, v, y)),
            ..self.mesh
        }
    }

    /// The mesh of `outline` (this case's, or its mirror image for reverse flow) with `controls`;
    /// a mesh refused as too large names the case length where most of its cells lie.
    pub fn build_mesh(
        &self,
        outline: &Outline,
        controls: &MeshControls,
        mirrored: bool,
    ) -> anyhow::Result<geometry::Mesh> {
        geometry::Mesh::build(outline, controls).map_err(|e| match e {
            geometry::GeometryError::TooManyCells {
                cells,
                max,
                z_m,
                share_percent,
                ..
            } => {
                let z_max = self.outline.z_max();
                let mid = 0.5 * (z_m[0] + z_m[1]);
                let mid = if mirrored { z_max - mid } else { mid };
                let (key, length) = self.length_at(mid);
                bad(
                    key,
                    format!("{length} m"),
                    &format!(
                        "the mesh would hold {cells:.3e} cells (at most {max}), {share_percent:.0} % \
                         of them along this length: shorten it, lower mesh.radial_cells or raise \
                         mesh.aspect_ratio"
                    ),
                )
                .into()
            }
            e => e.into(),
        })
    }

    /// The case key of the length of the domain part holding axial position `z_m` (case
    /// coordinates), with that length, m.
    fn length_at(&self, z_m: f64) -> (&'static str, f64) {
        let z_max = self.outline.z_max();
        match (self.kind, self.outline.port_z) {
            (GeometryKind::Port | GeometryKind::Profile, Some([a, _])) if z_m < a => {
                ("geometry.upstream_length", a)
            }
            (GeometryKind::Port | GeometryKind::Profile, Some([_, b])) if z_m > b => {
                ("geometry.downstream_length", z_max - b)
            }
            (GeometryKind::Port, Some([a, b])) => ("geometry.port_length", b - a),
            (GeometryKind::Profile, Some([a, b])) => ("geometry.wall", b - a),
            _ => ("geometry.length", z_max),
        }
    }

    /// Bulk velocity in the narrowest section for a reservoir velocity `v`, m/s (continuity).
    pub fn port_velocity(&self, v: f64) -> f64 {
        v * (self.inlet_diameter_m / self.port_diameter_m).powi(2)
    }

    /// Reynolds number in the narrowest section, `rho V_port d / mu`.
    pub fn port_reynolds(&self, v: f64) -> f64 {
        self.fluid.density_kg_m3 * self.port_velocity(v).abs() * self.port_diameter_m
            / self.fluid.viscosity_pa_s
    }
}

fn flow_spec(
    raw: Option<RawFlow>,
    kind: GeometryKind,
    inlet_diameter_m: f64,
) -> Result<FlowSpec, CaseError> {
    let f = raw.ok_or_else(|| missing("flow", "a [flow] table"))?;
    let model = match f.model.as_deref().unwrap_or("laminar") {
        "laminar" => Model::Laminar,
        other => match solver::turbulence::model(other) {
            Some(entry) => Model::Rans(entry.name),
            None => {
                let names: Vec<String> = std::iter::once("laminar")
                    .chain(solver::turbulence::MODELS.iter().map(|m| m.name))
                    .map(|n| format!("{n:?}"))
                    .collect();
                return Err(bad(
                    "flow.model",
                    format!("{other:?}"),
                    &format!("must be one of {}", names.join(", ")),
                ));
            }
        },
    };
    let velocity = f
        .velocity
        .map(|v| check_velocity("flow.velocity", v))
        .transpose()?;
    let velocities = f.velocities.unwrap_or_default();
    for (i, &v) in velocities.iter().enumerate() {
        check_velocity(&format!("flow.velocities[{i}]"), v)?;
        if i > 0 && v <= velocities[i - 1] {
            return Err(bad(
                &format!("flow.velocities[{i}]"),
                v,
                &format!(
                    "must be greater than the previous entry {} (the list must increase)",
                    velocities[i - 1]
                ),
            ));
        }
    }
    let sleeve_moving = match f.sleeve.as_deref().unwrap_or("moving") {
        "moving" => true,
        "stationary" => false,
        other => {
            return Err(bad(
                "flow.sleeve",
                format!("{other:?}"),
                "must be \"moving\" or \"stationary\"",
            ))
        }
    };
    if let Some(v) = &f.outlet_boundary {
        return Err(bad(
            "flow.outlet_boundary",
            v,
            "is no longer a key: use flow.ends = \"closed\" (end plugs at both ends, the \
             device's closed reservoirs) or \"open\" (velocity inlet, pressure outlet)",
        ));
    }
    let default_ends = match kind {
        GeometryKind::Pipe => "open",
        GeometryKind::Port | GeometryKind::Profile => "closed",
    };
    let ends =
        match f.ends.as_deref().unwrap_or(default_ends) {
            "closed" => EndsKind::Closed,
            "open" => EndsKind::Open,
            other => return Err(bad(
                "flow.ends",
                format!("{other:?}"),
                "must be \"closed\" (end plugs moving with the sleeve at both ends) or \"open\" \
                 (velocity inlet, fixed-pressure outlet)",
            )),
        };
    let inlet = match f.inlet_profile.as_deref().unwrap_or("uniform") {
        "uniform" => InletKind::Uniform,
        "parabolic" if kind == GeometryKind::Pipe => InletKind::Parabolic,
        other => {
            return Err(bad(
                "flow.inlet_profile",
                format!("{other:?}"),
                "must be \"uniform\", or \"parabolic\" for kind = \"pipe\"",
            ))
        }
    };
    if inlet == InletKind::Parabolic && ends == EndsKind::Closed {
        return Err(bad(
            "flow.inlet_profile",
            "\"parabolic\"",
            "needs flow.ends = \"open\": an end plug passes the fluid at a uniform velocity",
        ));
    }
    let turbulence_intensity = f.turbulence_intensity.unwrap_or(0.05);
    let [lo, hi] = TURBULENCE_INTENSITY_RANGE;
    if !(turbulence_intensity.is_finite() && (lo..=hi).contains(&turbulence_intensity)) {
        return Err(bad(
            "flow.turbulence_intensity",
            turbulence_intensity,
            &format!("must lie in [{lo}, {hi}] (a fraction: 0.05 is 5 %)"),
        ));
    }
    let turbulence_length_scale_m = f.turbulence_length_scale.unwrap_or(0.07 * inlet_diameter_m);
    if !(turbulence_length_scale_m.is_finite()
        && turbulence_length_scale_m >= MIN_TURBULENCE_LENGTH_SCALE_M)
    {
        return Err(bad(
            "flow.turbulence_length_scale",
            turbulence_length_scale_m,
            &format!("must be a length in m >= {MIN_TURBULENCE_LENGTH_SCALE_M:e}"),
        ));
    }
    Ok(FlowSpec {
        turbulence_intensity,
        turbulence_length_scale_m,
        model,
        velocity,
        velocities,
        sleeve_moving,
        ends,
        inlet,
    })
}

fn validate_solver(s: &SolverSettings) -> Result<(), CaseError> {
    let unit = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 && v <= 1.0 {
            Ok(())
        } else {
            Err(bad(key, v, "must lie in (0, 1]"))
        }
    };
    unit("solver.relax_u", s.relax_u)?;
    unit("solver.relax_p", s.relax_p)?;
    unit("solver.relax_turbulence", s.relax_turbulence)?;
    unit("solver.relax_turbulence_start", s.relax_turbulence_start)?;
    if s.max_iterations == 0 {
        return Err(bad("solver.max_iterations", 0, "must be >= 1"));
    }
    if !(s.tolerance.is_finite() && s.tolerance > 0.0 && s.tolerance < 1.0) {
        return Err(bad("solver.tolerance", s.tolerance, "must lie in (0, 1)"));
    }
    // Below 1e-10 the CG residual would stall at round-off before reaching it.
    if !(s.pressure_tolerance.is_finite()
        && s.pressure_tolerance >= 1e-10
        && s.pressure_tolerance < 1.0)
    {
        return Err(bad(
            "solver.pressure_tolerance",
            s.pressure_tolerance,
            "must lie in [1e-10, 1)",
        ));
    }
    if !(s.plateau_tolerance.is_finite() && s.plateau_tolerance > 0.0 && s.plateau_tolerance < 1.0)
    {
        return Err(bad(
            "solver.plateau_tolerance",
            s.plateau_tolerance,
            "must lie in (0, 1)",
        ));
    }
    if !(s.integral_tolerance.is_finite()
        && s.integral_tolerance > 0.0
        && s.integral_tolerance < 1.0)
    {
        return Err(bad(
            "solver.integral_tolerance",
            s.integral_tolerance,
            "must lie in (0, 1)",
        ));
    }
    if s.settle_window < 50 {
        return Err(bad(
            "solver.settle_window",
            s.settle_window,
            "must be >= 50 iterations",
        ));
    }
    // Each difference holds two copies of the whole state: 20 bound it to 40 copies.
    if s.anderson_depth > 20 {
        return Err(bad(
            "solver.anderson_depth",
            s.anderson_depth,
            "must be an integer in [0, 20]",
        ));
    }
    // Anderson accelerates a stationary map; pseudo-time steps that grow as the residuals fall
    // are none.
    if s.anderson_depth > 0 && s.steady_start != Some(solver::SteadyStart::Relaxed) {
        return Err(bad(
            "solver.anderson_depth",
            s.anderson_depth,
            "must be 0 unless solver.steady_start = \"relaxed\"",
        ));
    }
    if !(s.divergence_limit.is_finite() && s.divergence_limit > 1.0) {
        return Err(bad(
            "solver.divergence_limit",
            s.divergence_limit,
            "must be > 1",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_are_cut_outside_strings_only() {
        assert_eq!(without_comment(" 0.205   # m, port length"), " 0.205   ");
        assert_eq!(without_comment(r#" "a # b" # c"#), r#" "a # b" "#);
        assert_eq!(without_comment(r#" "a \" # b" # c"#), r#" "a \" # b" "#);
        assert_eq!(without_comment(" 'a # b' # c"), " 'a # b' ");
        assert_eq!(without_comment(" [1, 2]"), " [1, 2]");
    }
}
