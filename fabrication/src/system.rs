//! Construction systems: how a web becomes lamellas, joints and parts, apart from where the web
//! comes from. A project names a built-in system (`[system] name = "..."`) or writes one inline
//! (its tables at the top level of the project file, with an optional `[system]` header
//! naming it and the web types it takes).
//!
//! The built-in systems are TOML files in `systems/`, compiled into the binary; each starts
//! with a `[system]` header (`name`, `title`, `web_types`, `description`).

use std::collections::BTreeMap;

use serde::Deserialize;

use lamella_core::WebType;

use crate::FabricationError;
use crate::template::{
    Hardware, JointSpec, Lamellas, Material, Nesting, Output, Panels, SaddleSpec, ScenarioInfo,
    Section, Stock, Template, WebSpec,
};

/// The built-in construction systems, by name.
pub const BUILTIN_SYSTEMS: [(&str, &str); 3] = [
    (
        "bamboo-double-lamella",
        include_str!("../../systems/bamboo-double-lamella.toml"),
    ),
    (
        "steel-glass-beams",
        include_str!("../../systems/steel-glass-beams.toml"),
    ),
    (
        "single-lamella",
        include_str!("../../systems/single-lamella.toml"),
    ),
];

/// What a construction system is called and which webs it can build.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemInfo {
    /// Short name (`bamboo-double-lamella`); `inline` for a system written in the project.
    pub name: String,
    pub title: String,
    /// The web types it builds; a web of another type is refused.
    pub web_types: Vec<WebType>,
    pub description: String,
}

impl SystemInfo {
    /// Whether the system builds webs of type `t`.
    pub fn accepts(&self, t: WebType) -> bool {
        self.web_types.contains(&t)
    }

    /// The accepted types as written in messages (`AAG, AGG`).
    pub fn types_list(&self) -> String {
        self.web_types
            .iter()
            .map(|t| t.name())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `Ok` when the system builds `t`, else bad input naming both.
    pub fn check_accepts(&self, t: WebType) -> Result<(), FabricationError> {
        if self.accepts(t) {
            return Ok(());
        }
        Err(FabricationError::WebTypeNotAccepted {
            system: self.name.clone(),
            web_type: t.name().into(),
            accepted: self.types_list(),
        })
    }
}

/// The `[system]` header.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    title: Option<String>,
    #[serde(default)]
    web_types: Option<Vec<String>>,
    #[serde(default)]
    description: Option<String>,
}

/// A project file, or a built-in system file (no `scenario`, no `web`). Plain tables so that
/// parse errors keep their key path and line.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Document {
    #[serde(default, alias = "project")]
    scenario: Option<ScenarioInfo>,
    #[serde(default)]
    web: Option<WebSpec>,
    #[serde(default)]
    system: Option<Header>,
    #[serde(default)]
    materials: Option<BTreeMap<String, Material>>,
    #[serde(default)]
    sections: Option<BTreeMap<String, Section>>,
    #[serde(default)]
    lamellas: Option<Lamellas>,
    #[serde(default)]
    hardware: Option<Hardware>,
    #[serde(default)]
    stock: Option<Stock>,
    #[serde(default)]
    nesting: Option<Nesting>,
    #[serde(default)]
    output: Option<Output>,
    #[serde(default)]
    panels: Option<Panels>,
    #[serde(default)]
    joint: Option<JointSpec>,
    #[serde(default)]
    saddle: Option<SaddleSpec>,
    /// Not a system table alone: a project that names a built-in system may write its
    /// own entries over the system's.
    #[serde(default)]
    specification: Option<crate::template::Specification>,
}

impl Document {
    fn parse(text: &str) -> Result<Document, String> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        toml::from_str(text).map_err(|e| lamella_core::error::plain_types(&e.to_string()))
    }

    /// Whether any table of a construction system is written here.
    fn has_tables(&self) -> bool {
        self.materials.is_some()
            || self.sections.is_some()
            || self.lamellas.is_some()
            || self.hardware.is_some()
            || self.stock.is_some()
            || self.nesting.is_some()
            || self.output.is_some()
            || self.panels.is_some()
            || self.joint.is_some()
            || self.saddle.is_some()
    }

    /// The system's name, title and web types from the header (`inline` and AAG when absent).
    fn info(&self, fallback_title: &str) -> Result<SystemInfo, String> {
        let h = self.system.clone().unwrap_or_default();
        let web_types = match &h.web_types {
            None => vec![WebType::Aag],
            Some(list) => {
                let mut out = Vec::new();
                for (k, s) in list.iter().enumerate() {
                    let t = WebType::parse(s)
                        .filter(|t| t.is_fabricable())
                        .ok_or_else(|| {
                            format!(
                                "`system.web_types[{k}]`: `{s}` is not a web type a system can \
                             build (AAG, AGG, AGAG)"
                            )
                        })?;
                    if !out.contains(&t) {
                        out.push(t);
                    }
                }
                if out.is_empty() {
                    return Err(
                        "`system.web_types` is empty: name the web types the system \
                                builds (AAG, AGG, AGAG)"
                            .into(),
                    );
                }
                out
            }
        };
        Ok(SystemInfo {
            name: h.name.unwrap_or_else(|| "inline".into()),
            title: h.title.unwrap_or_else(|| fallback_title.to_string()),
            web_types,
            description: h.description.unwrap_or_default(),
        })
    }
}

/// Which tables a system must have, and the error naming the first one missing.
fn require<T>(v: Option<T>, table: &str, whose: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("{whose} has no `[{table}]` table"))
}

/// A built-in system's text, by name.
pub fn builtin_system_text(name: &str) -> Option<&'static str> {
    BUILTIN_SYSTEMS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The error for a system name that is not built in.
fn unknown_system(name: &str) -> FabricationError {
    FabricationError::UnknownSystem {
        name: name.to_string(),
        available: BUILTIN_SYSTEMS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// Every built-in system's header.
pub fn builtin_systems() -> Vec<SystemInfo> {
    BUILTIN_SYSTEMS
        .iter()
        .map(|(name, text)| {
            // The files are part of the build and tested; a broken one is a bug, not input.
            let doc = Document::parse(text)
                .unwrap_or_else(|e| panic!("built-in system `{name}` does not parse: {e}"));
            doc.info(name)
                .unwrap_or_else(|e| panic!("built-in system `{name}`: {e}"))
        })
        .collect()
}

/// A project (or a template with its system inline) resolved to a [`Template`]: its web
/// source and the construction system's tables, from the project itself or the built-in
/// system it names. `Err` is a message naming the key.
pub(crate) fn resolve(text: &str) -> Result<Template, FabricationError> {
    let doc = Document::parse(text).map_err(|message| FabricationError::Document { message })?;
    let spec = |message: String| FabricationError::Document { message };
    let scenario = doc
        .scenario
        .clone()
        .ok_or_else(|| spec("the project has no `[scenario]` (or `[project]`) table".into()))?;
    let web = doc
        .web
        .clone()
        .ok_or_else(|| spec("the project has no `[web]` table".into()))?;
    let named = doc.system.as_ref().and_then(|h| h.name.clone());
    // The project's own specification entries, laid over the system's below.
    let own = doc.specification.clone().unwrap_or_default();
    let (info, tables) = match named {
        Some(name) if !doc.has_tables() => {
            let header = doc.system.clone().unwrap_or_default();
            if header.title.is_some() || header.web_types.is_some() {
                return Err(spec(format!(
                    "`[system]` names the built-in system `{name}`: its title and web types \
                     are the system's own (write the system's tables here to define one)"
                )));
            }
            let text = builtin_system_text(&name).ok_or_else(|| unknown_system(&name))?;
            let sys = Document::parse(text)
                .map_err(|e| spec(format!("built-in system `{name}`: {e}")))?;
            (sys.info(&name).map_err(spec)?, sys)
        }
        _ => (doc.info(&scenario.title).map_err(spec)?, doc),
    };
    let mut t = assemble(scenario, web, info, tables)?;
    for (subject, items) in own {
        t.specification.entry(subject).or_default().extend(items);
    }
    Ok(t)
}

/// A template from its parts: the system's tables from `tables`.
fn assemble(
    scenario: ScenarioInfo,
    web: WebSpec,
    info: SystemInfo,
    tables: Document,
) -> Result<Template, FabricationError> {
    let whose = format!("construction system `{}`", info.name);
    let spec = |message: String| FabricationError::Document { message };
    Ok(Template {
        scenario,
        web,
        system: info,
        materials: require(tables.materials, "materials", &whose).map_err(spec)?,
        sections: require(tables.sections, "sections", &whose).map_err(spec)?,
        lamellas: require(tables.lamellas, "lamellas", &whose).map_err(spec)?,
        hardware: require(tables.hardware, "hardware", &whose).map_err(spec)?,
        stock: require(tables.stock, "stock", &whose).map_err(spec)?,
        nesting: tables.nesting.unwrap_or_default(),
        output: tables.output.unwrap_or_default(),
        panels: tables.panels,
        joint: tables.joint,
        saddle: tables.saddle,
        specification: tables.specification.unwrap_or_default(),
    })
}
