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
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::duty::{evaluate_duty, DutyMeasures, DutyPlan};
use super::{evaluate, Evaluation, ModelKind};
use crate::config::Config;
use crate::error::HemoptError;

/// One cached value: what it is of (`key`: the model or the duty), the
/// configuration text and version it was computed under, and the value.
#[derive(Debug, Serialize, Deserialize)]
struct Entry<T> {
    version: String,
    key: String,
    config: String,
    value: T,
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

/// The value of `key` under `cfg` from the cache file `<prefix>-<hash>.json` when
/// it holds this configuration, key and version exactly; else `compute`d and
/// stored (a failure to store is not the command's: only a faster next run
/// depends on it).
fn cached<T: Serialize + DeserializeOwned>(
    cfg: &Config,
    prefix: &str,
    key: &str,
    compute: impl FnOnce() -> Result<T, HemoptError>,
) -> Result<T, HemoptError> {
    cached_in(cache_dir(), cfg, prefix, key, compute)
}

/// [`cached`] in the folder `dir` (none: always computed).
fn cached_in<T: Serialize + DeserializeOwned>(
    dir: Option<PathBuf>,
    cfg: &Config,
    prefix: &str,
    key: &str,
    compute: impl FnOnce() -> Result<T, HemoptError>,
) -> Result<T, HemoptError> {
    let text = toml::to_string(cfg).ok();
    let version = env!("CARGO_PKG_VERSION");
    let path = match (&text, dir) {
        (Some(t), Some(dir)) => {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            (t, key, version).hash(&mut h);
            Some(dir.join(format!("{prefix}-{:016x}.json", h.finish())))
        }
        _ => None,
    };
    if let (Some(p), Some(t)) = (&path, &text) {
        // Only a regular file of bounded size (a FIFO here must not hang the run).
        let hit = crate::output::input::read_bounded("cache", p, 16 << 20)
            .ok()
            .and_then(|b| serde_json::from_slice::<Entry<T>>(&b).ok())
            .filter(|e| e.version == version && e.key == key && &e.config == t);
        if let Some(e) = hit {
            return Ok(e.value);
        }
    }
    let value = compute()?;
    if let (Some(p), Some(t)) = (path, text) {
        let entry = Entry {
            version: version.into(),
            key: key.into(),
            config: t,
            value,
        };
        store(&p, &entry).ok();
        return Ok(entry.value);
    }
    Ok(value)
}

/// The run-up objective and peak of a baseline, as cached.
#[derive(Debug, Serialize, Deserialize)]
struct Objective {
    objective: f64,
    peak: f64,
}

/// The baseline objective (all ratios 1) of model `kind` under `cfg`, from the
/// cache when it holds this configuration, else computed and stored.
pub fn baseline(cfg: &Config, kind: ModelKind) -> Result<Evaluation, HemoptError> {
    let o = cached(cfg, "baseline", &format!("model {}", kind.number()), || {
        let e = evaluate(cfg, kind, &DesignRatios::baseline())?;
        Ok(Objective {
            objective: e.objective,
            peak: e.peak,
        })
    })?;
    Ok(Evaluation {
        objective: o.objective,
        peak: o.peak,
        stats: Default::default(),
    })
}

/// The baseline's measures (all ratios 1) under `plan` (model No. 1), from the
/// cache when it holds this configuration and duty, else computed and stored.
pub fn duty_baseline(cfg: &Config, plan: &DutyPlan) -> Result<DutyMeasures, HemoptError> {
    cached(cfg, "duty", plan.duty.name(), || {
        Ok(evaluate_duty(cfg, plan, &DesignRatios::baseline())?.measures)
    })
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use std::cell::Cell;

    #[test]
    fn a_value_is_computed_once_per_configuration_and_key() {
        let dir = tempfile::tempdir().unwrap();
        let d = || Some(dir.path().to_path_buf());
        let calls = Cell::new(0);
        let compute = |v: f64| {
            calls.set(calls.get() + 1);
            Ok(v)
        };
        let cfg = Config::default();
        assert_eq!(
            cached_in(d(), &cfg, "t", "a", || compute(1.5)).unwrap(),
            1.5
        );
        assert_eq!(
            cached_in(d(), &cfg, "t", "a", || compute(9.0)).unwrap(),
            1.5
        );
        assert_eq!(calls.get(), 1, "the second call reads the file");
        // Another key, another configuration: computed.
        assert_eq!(
            cached_in(d(), &cfg, "t", "b", || compute(2.5)).unwrap(),
            2.5
        );
        let mut other = cfg.clone();
        other.integrator.rtol *= 0.5;
        assert_eq!(
            cached_in(d(), &other, "t", "a", || compute(3.5)).unwrap(),
            3.5
        );
        assert_eq!(calls.get(), 3);
        // A damaged file costs a recomputation, never a wrong value.
        for f in std::fs::read_dir(dir.path()).unwrap() {
            std::fs::write(f.unwrap().path(), b"{not json").unwrap();
        }
        assert_eq!(
            cached_in(d(), &cfg, "t", "a", || compute(4.5)).unwrap(),
            4.5
        );
        assert_eq!(calls.get(), 4);
        // No folder: always computed.
        assert_eq!(
            cached_in(None, &cfg, "t", "a", || compute(5.5)).unwrap(),
            5.5
        );
        assert_eq!(calls.get(), 5);
    }
}
