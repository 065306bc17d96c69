//! Every output of a command is opened through its run's [`Policy`]: a set of
//! files, a folder of results, or a streamed CSV.

use std::path::Path;

use crate::error::HemoptError;
use crate::output::policy::Policy;
use crate::output::sink::RowSink;
use crate::output::stage::Stage;

impl Policy {
    /// A stage for the files `paths` (all in one folder), named by `option`.
    pub fn files(&self, option: &'static str, paths: &[&Path]) -> Result<Stage, HemoptError> {
        Stage::files(self, option, paths)
    }

    /// A stage for the folder of results `dir` written by `command`, which
    /// may hold the files `names`.
    pub fn folder(
        &self,
        option: &'static str,
        dir: &Path,
        command: &str,
        names: &[String],
    ) -> Result<Stage, HemoptError> {
        Stage::folder(self, option, dir, command, names)
    }

    /// A CSV written row by row into `path` (header next).
    pub fn rows(&self, option: &'static str, path: &Path) -> Result<RowSink, HemoptError> {
        RowSink::open(self, option, path)
    }
}
