//! Scene files: one physical situation in TOML, values with units (`"50 um"`, `"3 MPa"`).
//!
//! A scene states the sediment, the fluids, the state and the forcing; seep computes the
//! dimensionless groups, picks the cheapest model valid for them ([`classify`]) and runs only the
//! physics that model needs ([`run`]). Unknown keys are errors (with a suggestion), and parse
//! errors name the file, line and key.

mod chart;
mod classify;
mod classify_compaction;
mod classify_venting;
mod compaction_scene;
mod drainage_scene;
mod lake_scene;
mod output_dir;
mod provenance;
mod ridge_scene;
mod run;
mod schema;

pub use classify::{Classification, Group, Model, Regime, classify};
pub use output_dir::OutputDir;
pub use provenance::{git_revision, git_revision_in};
pub use run::{RunSummary, run};
pub use schema::{
    ConduitFlow, Domain, Drainage, Fluids, Forcing, Hydrate, Scene, Sediment, State, need,
};

use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// What can go wrong with a scene.
#[derive(Debug)]
#[non_exhaustive]
pub enum SceneError {
    /// The file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML did not parse or did not match the schema (the message has line, column, key).
    Parse {
        /// The file.
        path: PathBuf,
        /// toml's message, which quotes the line and points at the key.
        message: String,
    },
    /// The scene parsed but asks for something inconsistent or out of range.
    Invalid {
        /// What is wrong.
        message: String,
    },
    /// A model failed while running.
    Model {
        /// The model.
        model: Model,
        /// Its error.
        message: String,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            SceneError::Parse { path, message } => write!(f, "{}: {message}", path.display()),
            SceneError::Invalid { message } => write!(f, "invalid scene: {message}"),
            SceneError::Model { model, message } => write!(f, "{model} failed: {message}"),
        }
    }
}

impl std::error::Error for SceneError {}

impl Scene {
    /// Parses a scene from TOML text; `path` is used in error messages only.
    ///
    /// A relative `forcing.csv` is taken relative to the directory of `path`.
    pub fn from_toml(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            path: path.to_path_buf(),
            message: locate_forcing_key(text, &e).unwrap_or_else(|| e.to_string()),
        })?;
        scene.anchor_relative_paths(path);
        Ok(scene)
    }

    /// Takes a relative `forcing.csv` relative to the directory of the scene file `path`.
    pub fn anchor_relative_paths(&mut self, path: &Path) {
        if let Forcing::HydrostaticLoad { csv: Some(csv), .. } = &mut self.forcing
            && csv.is_relative()
            && let Some(dir) = path.parent()
        {
            *csv = dir.join(&*csv);
        }
    }

    /// Reads and parses a scene file.
    pub fn read(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| SceneError::Io { path: path.to_path_buf(), source })?;
        Self::from_toml(&text, path)
    }
}

/// toml points errors inside the internally tagged `[forcing]` table at its header (serde buffers
/// a tagged enum's content, losing the spans). This finds the key: the one whose removal makes
/// the error go away or change, and the line it is on; `None` when the error is elsewhere.
fn locate_forcing_key(text: &str, error: &toml::de::Error) -> Option<String> {
    let span = error.span()?;
    if !text.get(span)?.trim_start().starts_with("[forcing") {
        return None;
    }
    let table: toml::Table = toml::from_str(text).ok()?;
    let forcing = table.get("forcing")?.as_table()?;
    let key = forcing.keys().filter(|k| *k != "kind").find(|k| {
        let mut without = forcing.clone();
        without.remove(*k);
        Forcing::deserialize(toml::Value::Table(without)).err().is_none_or(|e| {
            e.message() != error.message() && !e.message().contains(&format!("missing field `{k}`"))
        })
    })?;
    let mut section = "";
    for (index, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if trimmed.starts_with('[') {
            section = trimmed.trim_start_matches('[').split(']').next().unwrap_or("").trim();
        } else if section == "forcing"
            && trimmed
                .strip_prefix(key.as_str())
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        {
            let column = line.len() - trimmed.len() + 1;
            return Some(format!(
                "TOML parse error at line {}, column {column}, key `forcing.{key}`\n  |\n{} | {line}\n  |\n{}",
                index + 1,
                index + 1,
                error.message().trim_end()
            ));
        }
    }
    None
}

/// Writes `contents` to `path` atomically (seep-core's temporary-file-and-rename).
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), SceneError> {
    seep_core::write_atomically(path, contents)
        .map_err(|source| SceneError::Io { path: path.to_path_buf(), source })
}
