//! Checkpoint and restart: the whole assembly (grains, walls, contact history, bonds, ledger,
//! step count), and a saturated assembly with its fluid network and pressures, as JSON with
//! round-trip floats, so a restarted run is bit-identical.

use crate::atomic_write::write_atomically;
use crate::{Assembly, Error, SaturatedAssembly};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;

fn encode(value: &impl Serialize) -> Result<String, Error> {
    serde_json::to_string(value).map_err(|e| Error::Checkpoint(e.to_string()))
}

fn decode<T: DeserializeOwned>(json: &str) -> Result<T, Error> {
    serde_json::from_str(json).map_err(|e| Error::Checkpoint(e.to_string()))
}

fn read(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path)
        .map_err(|e| Error::Io { path: path.display().to_string(), reason: e.to_string() })
}

impl Assembly {
    /// Encodes the assembly as JSON (floats round-trip exactly).
    pub fn to_checkpoint(&self) -> Result<String, Error> {
        encode(self)
    }

    /// Decodes an assembly written by [`Assembly::to_checkpoint`].
    pub fn from_checkpoint(json: &str) -> Result<Assembly, Error> {
        decode(json)
    }

    /// Writes a checkpoint file (temporary file + rename).
    pub fn save_checkpoint(&self, path: &Path) -> Result<(), Error> {
        write_atomically(path, self.to_checkpoint()?.as_bytes())
    }

    /// Reads a checkpoint file.
    pub fn load_checkpoint(path: &Path) -> Result<Assembly, Error> {
        Assembly::from_checkpoint(&read(path)?)
    }

    /// A hash of the exact bits of every grain's position, velocity, angle and spin (FNV-1a).
    pub fn state_hash(&self) -> u64 {
        let g = self.grains();
        let mut h = seep_core::BitHash::new();
        for k in 0..g.len() {
            let (x, v) = (g.position(k), g.velocity(k));
            for value in [x[0], x[1], v[0], v[1], g.angle(k), g.spin(k)] {
                h.f64(value);
            }
        }
        h.finish()
    }
}

impl SaturatedAssembly {
    /// Encodes grains, fluid network, pressures and coupling as JSON (floats round-trip
    /// exactly; the fluid's cached stability limit and factorisation are recomputed, with the
    /// same bits).
    pub fn to_checkpoint(&self) -> Result<String, Error> {
        encode(self)
    }

    /// Decodes a saturated assembly written by [`SaturatedAssembly::to_checkpoint`].
    pub fn from_checkpoint(json: &str) -> Result<SaturatedAssembly, Error> {
        decode(json)
    }

    /// Writes a checkpoint file (temporary file + rename).
    pub fn save_checkpoint(&self, path: &Path) -> Result<(), Error> {
        write_atomically(path, self.to_checkpoint()?.as_bytes())
    }

    /// Reads a checkpoint file.
    pub fn load_checkpoint(path: &Path) -> Result<SaturatedAssembly, Error> {
        SaturatedAssembly::from_checkpoint(&read(path)?)
    }
}
