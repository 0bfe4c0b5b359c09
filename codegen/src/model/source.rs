//! Located errors: from spans of the model text (and offsets inside its strings) to
//! `FILE:LINE:COLUMN` messages.

use super::error::{ModelError, ModelErrorKind};
use std::ops::Range;
use toml::Spanned;

/// The model text being read, for messages.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Src<'a> {
    pub path: &'a str,
    pub text: &'a str,
}

impl Src<'_> {
    /// An error at the start of `span`; without a position for a document built in code
    /// (no text).
    pub(crate) fn at(
        &self,
        span: &Range<usize>,
        kind: ModelErrorKind,
        msg: impl Into<String>,
    ) -> ModelError {
        if self.text.is_empty() {
            return ModelError::whole_file(self.path, kind, msg);
        }
        ModelError::at(self.path, self.text, span.start, kind, msg)
    }

    /// An error at byte `inner` of the value of the string `s`: exact for strings without
    /// escapes, else at the string's start.
    pub(crate) fn in_expr(
        &self,
        s: &Spanned<String>,
        inner: usize,
        kind: ModelErrorKind,
        msg: impl Into<String>,
    ) -> ModelError {
        if self.text.is_empty() {
            return ModelError::whole_file(self.path, kind, msg);
        }
        let span = s.span();
        let at =
            content_start(self.text, &span, s.get_ref()).map_or(span.start, |start| start + inner);
        ModelError::at(self.path, self.text, at, kind, msg)
    }
}

/// Where the value of the string at `span` starts in `text`, if its characters map one to
/// one onto the file's (no escapes): `"…"`, `'…'`, `"""…"""`, `'''…'''`.
fn content_start(text: &str, span: &Range<usize>, value: &str) -> Option<usize> {
    let raw = text.get(span.clone())?;
    let (open, close) = if raw.starts_with("\"\"\"") || raw.starts_with("'''") {
        (3, 3)
    } else if raw.starts_with('"') || raw.starts_with('\'') {
        (1, 1)
    } else {
        return None;
    };
    let inner = raw.get(open..raw.len().checked_sub(close)?)?;
    // A multi-line string drops a newline right after its opening delimiter.
    let skip = if open == 3 {
        if inner.starts_with("\r\n") {
            2
        } else if inner.starts_with('\n') {
            1
        } else {
            0
        }
    } else {
        0
    };
    (inner.get(skip..)? == value).then_some(span.start + open + skip)
}
