//! Errors of model files: always one line, naming the file, line and column.

use std::fmt;

/// What kind of problem a [`ModelError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ModelErrorKind {
    /// The file could not be read.
    Io,
    /// The text is not valid TOML.
    Syntax,
    /// Valid TOML that does not fit the schema: an unknown key, a wrong type, a missing key.
    Schema,
    /// A name that is not a valid, non-keyword Rust identifier.
    Identifier,
    /// A value out of its domain: non-finite, non-positive, an unknown `kind`, ….
    Value,
    /// A list or matrix of the wrong length or shape.
    Shape,
    /// A size beyond the configured limit (e.g. `links` above `--max-links`).
    Limit,
    /// An expression that is not well formed (syntax, `^`, nesting too deep).
    Expression,
    /// An unknown or duplicate name.
    Name,
    /// A frame or point used before its declaration.
    Order,
    /// A vector where a scalar belongs (or the reverse), or a name of the wrong kind.
    Type,
    /// Kinematic or constraint equations of the wrong number or form (not linear,
    /// not solvable).
    Equations,
}

/// An error in a model file. `Display` gives one line: `FILE:LINE:COLUMN: message`
/// (or `FILE: message` when there is no position, e.g. for I/O errors). Lines and columns
/// count from 1; columns count characters, not bytes. Everything taken from the file is
/// quoted with control, format and non-ASCII characters escaped, so a hostile value can
/// neither break the line nor reorder what a terminal shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    /// The file name as given (for messages).
    pub path: String,
    /// 1-based line, 0 when the error has no position.
    pub line: usize,
    /// 1-based column in characters, 0 when the error has no position.
    pub column: usize,
    /// What went wrong, by kind.
    pub kind: ModelErrorKind,
    /// The message, without the location prefix.
    pub message: String,
}

impl ModelError {
    /// An error at byte offset `offset` of `text`.
    pub(crate) fn at(
        path: &str,
        text: &str,
        offset: usize,
        kind: ModelErrorKind,
        message: impl Into<String>,
    ) -> ModelError {
        let (line, column) = line_column(text, offset);
        ModelError {
            path: path.to_string(),
            line,
            column,
            kind,
            message: one_line(&message.into()),
        }
    }

    /// An error without a position.
    pub(crate) fn whole_file(
        path: &str,
        kind: ModelErrorKind,
        message: impl Into<String>,
    ) -> ModelError {
        ModelError {
            path: path.to_string(),
            line: 0,
            column: 0,
            kind,
            message: one_line(&message.into()),
        }
    }
}

/// A schema error of serde (an unknown key, a wrong type, a missing key) at its position in
/// `src`.
pub(crate) fn schema_error(src: &super::source::Src<'_>, e: &toml::de::Error) -> ModelError {
    let at = e.span().map_or(0, |s| s.start);
    ModelError::at(src.path, src.text, at, ModelErrorKind::Schema, e.message())
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = sanitize(&self.path);
        if self.line == 0 {
            write!(f, "{path}: {}", self.message)
        } else {
            write!(f, "{path}:{}:{}: {}", self.line, self.column, self.message)
        }
    }
}

impl std::error::Error for ModelError {}

/// 1-based `(line, column)` of byte offset `offset` in `text`; the column counts characters.
/// Offsets past the end, or inside a multi-byte character, are clamped to a valid position.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = text[line_start..offset].chars().count() + 1;
    (line, column)
}

/// Is `c` a character that must never reach a terminal raw: controls, bidirectional
/// overrides/isolates/marks, zero-width and other invisible format characters.
pub fn is_dangerous_char(c: char) -> bool {
    c.is_control()
        || matches!(c,
            '\u{00AD}'
            | '\u{034F}'
            | '\u{061C}'
            | '\u{115F}'..='\u{1160}'
            | '\u{17B4}'..='\u{17B5}'
            | '\u{180B}'..='\u{180F}'
            | '\u{200B}'..='\u{200F}'
            | '\u{202A}'..='\u{202E}'
            | '\u{2060}'..='\u{206F}'
            | '\u{3164}'
            | '\u{FE00}'..='\u{FE0F}'
            | '\u{FEFF}'
            | '\u{FFA0}'
            | '\u{FFF0}'..='\u{FFFB}'
            | '\u{E0000}'..='\u{E0FFF}')
}

/// `s` with every dangerous character (see [`is_dangerous_char`]) escaped as `\u{…}`;
/// printable non-ASCII text is kept (for file names).
pub fn sanitize(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if is_dangerous_char(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}

/// `s` in double quotes with `"`, `\` and everything outside printable ASCII escaped, so
/// that look-alike letters are visibly not ASCII (`"\u{430}"` for a Cyrillic `а`).
pub fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            ' '..='~' => out.push(c),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            _ => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
        }
    }
    out.push('"');
    out
}

/// A message forced onto one line: dangerous characters escaped, runs of whitespace
/// (including newlines) collapsed to one space.
pub fn one_line(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut space = false;
    for c in msg.trim().chars() {
        if c == '\n' || c == '\r' || c == '\t' || c == ' ' {
            space = true;
            continue;
        }
        if space {
            out.push(' ');
            space = false;
        }
        if is_dangerous_char(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}
