//! What a run may replace: never one of its own inputs; a file hemopt did not
//! write, or a write-protected one, only with `--force`
//! ([`crate::output::target`]). Every output of a command is opened through
//! its run's policy.

use std::path::{Path, PathBuf};

use crate::output::identity::same_file;

/// The inputs of a run and its `--force`.
#[derive(Debug, Clone, Default)]
pub struct Policy {
    force: bool,
    inputs: Vec<(String, PathBuf)>,
}

impl Policy {
    /// A run with `--force` given or not, with no inputs yet.
    pub fn new(force: bool) -> Policy {
        Policy {
            force,
            inputs: Vec::new(),
        }
    }

    /// The same with the file `path` read for `option` among the inputs.
    pub fn with_input(mut self, option: &str, path: &Path) -> Policy {
        self.inputs.push((option.to_string(), path.to_path_buf()));
        self
    }

    /// The same with each of the files `paths` read for `option` among the
    /// inputs.
    pub fn with_inputs<'a>(
        self,
        option: &str,
        paths: impl IntoIterator<Item = &'a Path>,
    ) -> Policy {
        paths
            .into_iter()
            .fold(self, |p, path| p.with_input(option, path))
    }

    /// Whether `--force` was given.
    pub fn force(&self) -> bool {
        self.force
    }

    /// The option and path of the input `dest` is the same file as: the same
    /// canonical path, or the same device and inode.
    pub fn input_at(&self, dest: &Path) -> Option<(&str, &Path)> {
        self.inputs
            .iter()
            .find(|(_, p)| same_file(dest, p))
            .map(|(o, p)| (o.as_str(), p.as_path()))
    }
}
