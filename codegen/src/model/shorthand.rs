//! `[system]` shorthands: short files that stand for a general document (as SymPy's
//! `models.py` builds ready-made systems from the general classes). The model layer knows
//! no shorthand by name: the front end ([`crate::load`]) passes the ones it offers, and a
//! file with a `[system]` table is handed to the one whose `kind` it names.

use super::error::ModelError;
use super::{Limits, Model};

/// What a model written as a shorthand was written as: the shorthand's `kind`, its size in
/// its own unit (e.g. the seed's number of links), and a one-line summary for messages
/// (`"5-link cart_pendulum"`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Origin {
    /// The `[system] kind`.
    pub kind: String,
    /// The shorthand's size, in its own unit.
    pub size: usize,
    /// A one-line summary.
    pub summary: String,
}

/// A file with a `[system]` table, handed to a [`Shorthand`].
pub(crate) struct ShorthandFile<'a> {
    /// The file name, for messages.
    pub path: &'a str,
    /// The whole text.
    pub text: &'a str,
    /// Every kind on offer (for the message naming an unknown one).
    pub kinds: &'a [&'static str],
}

impl ShorthandFile<'_> {
    /// `supported: "a", "b"` for the message about an unknown kind.
    pub(crate) fn supported(&self) -> String {
        let kinds: Vec<String> = self.kinds.iter().map(|k| format!("\"{k}\"")).collect();
        kinds.join(", ")
    }
}

/// One shorthand: reads its own schema (errors at file:line:column of its file) and builds
/// the general document it stands for.
pub(crate) trait Shorthand: Sync {
    /// The `[system] kind` it reads.
    fn kind(&self) -> &'static str;
    /// Read `file` into a model whose [`Model::shorthand`] is set. Also called for a file
    /// whose kind no shorthand reads (then it reports the file's first problem, the unknown
    /// kind at the latest, naming [`ShorthandFile::kinds`]).
    fn read(&self, file: &ShorthandFile<'_>, limits: &Limits) -> Result<Model, ModelError>;
}

/// The shorthand that reads `table` (a file with a `[system]` table): the one named by its
/// `kind`, else the first (which reports the problem).
pub(crate) fn reader<'s>(
    table: &toml::Table,
    shorthands: &[&'s dyn Shorthand],
) -> Option<&'s dyn Shorthand> {
    let kind = table
        .get("system")
        .and_then(|s| s.get("kind"))
        .and_then(|k| k.as_str());
    shorthands
        .iter()
        .find(|s| Some(s.kind()) == kind)
        .or(shorthands.first())
        .copied()
}
