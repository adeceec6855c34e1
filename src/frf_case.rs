//! The absorber model file of `portdamp frf`: the dynamics crate's `[model]` and `[frequency]`
//! tables exactly as that crate defines them, plus optional tables read here:
//!
//! ```toml
//! [hydraulic]                      # derive m_B and R/r from the port (replaces [model.absorber], which may then be left out)
//! reservoir_diameter_m = 0.160
//! port_diameter_m = 0.022
//! port_length_m = 0.205
//! density_kg_m3 = 1000.0
//! [spring]                         # the absorber spring as measured k(f)(1 + i eta(f))
//! table = "appendix-g"             # or a CSV path (frequency_hz,stiffness_n_m,loss_factor), relative to the model file
//! [damping]
//! method = "describing_function"   # "energy_integral" | "seed_lookup": how a CFD table becomes c_eq(V)
//! [plot]
//! damping_values_n_s_m = [0.0, 0.01, 0.1]   # absorber dampers overlaid in the plots (linear runs)
//! ```

use crate::case::CaseError;
use dynamics::{DampingMethod, HydraulicPort, ModelFile, SpringTable};
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpringSection {
    table: String,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct DampingSection {
    #[serde(default)]
    method: DampingMethod,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct PlotSection {
    #[serde(default)]
    damping_values_n_s_m: Vec<f64>,
}

/// A validated absorber model file.
#[derive(Debug, Clone)]
pub struct FrfCase {
    /// `[model]` and `[frequency]`.
    pub model: ModelFile,
    /// `[hydraulic]`, when the absorber is described by its port.
    pub hydraulic: Option<HydraulicPort>,
    /// `[spring]`, when the absorber spring is measured.
    pub spring: Option<SpringTable>,
    /// How a CFD damping table becomes an equivalent damper.
    pub method: DampingMethod,
    /// Absorber dampers to overlay in the plots, N s/m.
    pub overlay_damping_n_s_m: Vec<f64>,
    /// True when the model file had neither `[hydraulic]` nor `[model.absorber]` and the port
    /// recorded with the CFD input was used as `[hydraulic]`.
    pub port_from_inputs: bool,
}

/// A part of the model file that does not match its schema. The TOML itself parsed, but toml
/// keeps no position for a section taken out of the table, so the message names the section.
fn invalid_section(key: &str, e: impl std::fmt::Display) -> CaseError {
    crate::case::bad(key, "(invalid)", &e.to_string().trim().replace('\n', " "))
}

/// `[model.absorber]` of a point mass `m_B` on a lever `R/r` (no moment of inertia).
fn lever_table(mass_kg: f64, ratio: f64) -> toml::Value {
    let mut a = toml::Table::new();
    a.insert("mass_kg".into(), toml::Value::Float(mass_kg));
    a.insert("inertia_kg_m2".into(), toml::Value::Float(0.0));
    a.insert("ratio".into(), toml::Value::Float(ratio));
    a.insert("r_m".into(), toml::Value::Float(1.0));
    toml::Value::Table(a)
}

impl FrfCase {
    /// Reads a model file; relative spring paths resolve against its directory.
    pub fn read(path: &Path) -> anyhow::Result<FrfCase> {
        Self::read_with_port(path, None)
    }

    /// Reads a model file, taking `port` as its `[hydraulic]` when it has neither that nor
    /// `[model.absorber]` (the port a sweep recorded in `damping.json`).
    pub fn read_with_port(path: &Path, port: Option<HydraulicPort>) -> anyhow::Result<FrfCase> {
        let text = std::fs::read_to_string(path).map_err(|e| CaseError {
            key: "MODEL".to_string(),
            value: path.display().to_string(),
            allowed: format!("must be a readable TOML model file ({e})"),
        })?;
        Self::from_toml_with_port(&text, path.parent().unwrap_or(Path::new(".")), port)
    }

    /// Parses a model file from text; `dir` resolves relative spring table paths.
    pub fn from_toml(text: &str, dir: &Path) -> anyhow::Result<FrfCase> {
        Self::from_toml_with_port(text, dir, None)
    }

    /// [`FrfCase::from_toml`] with the fallback `port` of [`FrfCase::read_with_port`].
    pub fn from_toml_with_port(
        text: &str,
        dir: &Path,
        port: Option<HydraulicPort>,
    ) -> anyhow::Result<FrfCase> {
        let mut value: toml::Table =
            toml::from_str(text).map_err(|e| crate::case::toml_error("model file", text, &e))?;
        // serde would list only the required tables as expected; name them all.
        const TABLES: [&str; 6] = [
            "model",
            "frequency",
            "hydraulic",
            "spring",
            "damping",
            "plot",
        ];
        if let Some(k) = value.keys().find(|k| !TABLES.contains(&k.as_str())) {
            return Err(CaseError {
                key: k.clone(),
                value: "(given)".to_string(),
                allowed: format!(
                    "is not a table of a model file (its tables: [{}])",
                    TABLES.join("], [")
                ),
            }
            .into());
        }
        let take = |v: &mut toml::Table, k: &str| v.remove(k);
        let hydraulic: Option<HydraulicPort> = take(&mut value, "hydraulic")
            .map(|v| v.try_into().map_err(|e| invalid_section("[hydraulic]", e)))
            .transpose()?;
        let has_absorber = matches!(
            value.get("model"),
            Some(toml::Value::Table(m)) if m.contains_key("absorber")
        );
        let port_from_inputs = hydraulic.is_none() && !has_absorber && port.is_some();
        let hydraulic = if port_from_inputs { port } else { hydraulic };
        let spring: Option<SpringSection> = take(&mut value, "spring")
            .map(|v| v.try_into().map_err(|e| invalid_section("[spring]", e)))
            .transpose()?;
        let damping: DampingSection = take(&mut value, "damping")
            .map(|v| v.try_into().map_err(|e| invalid_section("[damping]", e)))
            .transpose()?
            .unwrap_or_default();
        let plot: PlotSection = take(&mut value, "plot")
            .map(|v| v.try_into().map_err(|e| invalid_section("[plot]", e)))
            .transpose()?
            .unwrap_or_default();
        if hydraulic.is_none() && !has_absorber && value.contains_key("model") {
            // Every other mistake of the file first: a lever stands in for the missing port, so
            // that an unknown key beside it is not hidden behind the port's absence.
            let mut probe = value.clone();
            if let Some(toml::Value::Table(m)) = probe.get_mut("model") {
                m.insert("absorber".into(), lever_table(1.0, 2.0));
            }
            toml::Value::Table(probe)
                .try_into::<ModelFile>()
                .map_err(|e| invalid_section("model file", e))?;
            return Err(CaseError {
                key: "model.absorber".to_string(),
                value: "(missing)".to_string(),
                allowed: "give [hydraulic] (the port: D, d, L, rho) or [model.absorber] (m_B, I_G, R/r, r), \
                          or --damping DIR/damping.csv of a sweep, whose damping.json records the port"
                    .to_string(),
            }
            .into());
        }
        // With [hydraulic], [model.absorber] may be left out: it is the lever the port implies.
        if let (Some(h), Some(toml::Value::Table(m))) = (&hydraulic, value.get_mut("model")) {
            if !m.contains_key("absorber") {
                h.validate()?;
                m.insert(
                    "absorber".into(),
                    lever_table(h.port_fluid_mass_kg(), h.area_ratio()),
                );
            }
        }
        let model: ModelFile = toml::Value::Table(value)
            .try_into()
            .map_err(|e| invalid_section("model file", e))?;
        model.validate()?;
        if let Some(h) = &hydraulic {
            h.validate()?;
        }
        let spring = match spring {
            None => None,
            Some(s) if s.table == "appendix-g" => Some(SpringTable::appendix_g()),
            Some(s) => {
                let p = dir.join(&s.table);
                let text = std::fs::read_to_string(&p).map_err(|e| CaseError {
                    key: "spring.table".to_string(),
                    value: s.table.clone(),
                    allowed: format!("must be \"appendix-g\" or a readable CSV frequency_hz,stiffness_n_m,loss_factor ({e})"),
                })?;
                Some(SpringTable::from_csv(&text)?)
            }
        };
        for (i, &c) in plot.damping_values_n_s_m.iter().enumerate() {
            if !(c.is_finite() && c >= 0.0) {
                return Err(CaseError {
                    key: format!("plot.damping_values_n_s_m[{i}]"),
                    value: c.to_string(),
                    allowed: "must be >= 0 N s/m".to_string(),
                }
                .into());
            }
        }
        Ok(FrfCase {
            model,
            hydraulic,
            spring,
            method: damping.method,
            overlay_damping_n_s_m: plot.damping_values_n_s_m,
            port_from_inputs,
        })
    }

    /// The absorber system: the model's masses, springs and dampers with the lever of
    /// `[hydraulic]` if given, else of `[model.absorber]`.
    pub fn system(&self) -> anyhow::Result<dynamics::AbsorberSystem> {
        let system = self.model.system()?;
        let Some(h) = &self.hydraulic else {
            return Ok(system);
        };
        let m = &self.model.model;
        Ok(dynamics::AbsorberSystem::new(
            system.system(),
            &m.masses_kg,
            &m.stiffness_n_m,
            &m.damping_n_s_m,
            h.lever()?,
        )?)
    }
}
