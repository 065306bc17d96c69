//! The baseline objective of a configuration, computed once: `objective --ratios`
//! and every improvement figure need `J_0` of the same configuration, which costs
//! as much as the design's own evaluation.
//!
//! The value is kept on disk in the user's cache folder (`$HEMOPT_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/hemopt`, else `$HOME/.cache/hemopt`), one small JSON file per
//! configuration and model, keyed by a hash of the whole configuration as TOML, the
//! model and hemopt's version, and holding that TOML itself: a file is used only when
//! its configuration text and version match exactly, so a hash collision or a stale
//! file costs a recomputation, never a wrong answer. A cache that cannot be read or
//! written only makes the command slower. The duties' baseline measures
//! ([`duty_baseline`]) are kept the same way, one file per configuration and duty.

use std::hash::{Hash, Hasher};
use std::io::Write;
use std::path::PathBuf;

use hemopt_core::hem::DesignRatios;
use serde::{Deserialize, Serialize};

use super::duty::{evaluate_duty, DutyMeasures, DutyPlan};
use super::{evaluate, Evaluation, ModelKind};
use crate::config::Config;
use crate::error::HemoptError;

#[derive(Debug, Serialize, Deserialize)]
struct Entry {
    version: String,
    model: u8,
    config: String,
    objective: f64,
    peak: f64,
}

fn cache_dir() -> Option<PathBuf> {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    var("HEMOPT_CACHE_DIR")
        .or_else(|| var("XDG_CACHE_HOME").map(|d| d.join("hemopt")))
        .or_else(|| var("HOME").map(|d| d.join(".cache").join("hemopt")))
}

/// The baseline objective (all ratios 1) of model `kind` under `cfg`, from the
/// cache when it holds this configuration, else computed and stored.
pub fn baseline(cfg: &Config, kind: ModelKind) -> Result<Evaluation, HemoptError> {
    let text = toml::to_string(cfg).ok();
    let version = env!("CARGO_PKG_VERSION");
    let path = match (&text, cache_dir()) {
        (Some(t), Some(dir)) => {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            (t, kind.number(), version).hash(&mut h);
            Some(dir.join(format!("baseline-{:016x}.json", h.finish())))
        }
        _ => None,
    };
    if let (Some(p), Some(t)) = (&path, &text) {
        let hit = std::fs::read(p)
            .ok()
            .and_then(|b| serde_json::from_slice::<Entry>(&b).ok())
            .filter(|e| e.version == version && e.model == kind.number() && &e.config == t);
        if let Some(e) = hit {
            return Ok(Evaluation {
                objective: e.objective,
                peak: e.peak,
                stats: Default::default(),
            });
        }
    }
    let e = evaluate(cfg, kind, &DesignRatios::baseline())?;
    if let (Some(p), Some(t)) = (path, text) {
        let entry = Entry {
            version: version.into(),
            model: kind.number(),
            config: t,
            objective: e.objective,
            peak: e.peak,
        };
        // Only a faster next run depends on this: a failure is not the command's.
        if store(&p, &entry).is_err() {
            return Ok(e);
        }
    }
    Ok(e)
}

#[derive(Debug, Serialize, Deserialize)]
struct DutyEntry {
    version: String,
    duty: String,
    config: String,
    measures: DutyMeasures,
}

/// The baseline's measures (all ratios 1) under `plan` (model No. 1), from the
/// cache when it holds this configuration and duty, else computed and stored.
pub fn duty_baseline(cfg: &Config, plan: &DutyPlan) -> Result<DutyMeasures, HemoptError> {
    let text = toml::to_string(cfg).ok();
    let version = env!("CARGO_PKG_VERSION");
    let duty = plan.duty.name();
    let path = match (&text, cache_dir()) {
        (Some(t), Some(dir)) => {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            (t, duty, version).hash(&mut h);
            Some(dir.join(format!("duty-{:016x}.json", h.finish())))
        }
        _ => None,
    };
    if let (Some(p), Some(t)) = (&path, &text) {
        let hit = std::fs::read(p)
            .ok()
            .and_then(|b| serde_json::from_slice::<DutyEntry>(&b).ok())
            .filter(|e| e.version == version && e.duty == duty && &e.config == t);
        if let Some(e) = hit {
            return Ok(e.measures);
        }
    }
    let m = evaluate_duty(cfg, plan, &DesignRatios::baseline())?.measures;
    if let (Some(p), Some(t)) = (path, text) {
        let entry = DutyEntry {
            version: version.into(),
            duty: duty.into(),
            config: t,
            measures: m,
        };
        // Only a faster next run depends on this: a failure is not the command's.
        store(&p, &entry).ok();
    }
    Ok(m)
}

/// Write the entry beside its place and rename it there (readers see a whole
/// file or none); a failed write removes what it left.
fn store(path: &std::path::Path, entry: &impl Serialize) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    std::fs::create_dir_all(dir)?;
    let bytes = serde_json::to_vec(entry).map_err(std::io::Error::other)?;
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(&bytes).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        // Nothing else to do with a cache file that could not be written.
        std::fs::remove_file(&tmp).ok();
    }
    written
}
