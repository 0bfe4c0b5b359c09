//! Reading a model: a file or its text, general or a `[system]` shorthand (handed to the
//! shorthand its kind names, [`super::shorthand`]), checked by the one validator
//! ([`super::validate`]).

use super::api::keys;
use super::error::{ModelError, ModelErrorKind, schema_error};
use super::schema::Doc;
use super::shorthand::{self, Shorthand, ShorthandFile};
use super::source::Src;
use super::validate::validate_doc;
use super::{Limits, MAX_FILE_BYTES, Model};
use std::path::Path;

impl Model {
    /// Read and validate a model file; a `[system]` shorthand goes to the one of
    /// `shorthands` its kind names.
    pub(crate) fn read_file(
        path: &Path,
        limits: &Limits,
        shorthands: &[&dyn Shorthand],
    ) -> Result<Model, ModelError> {
        let shown = path.display().to_string();
        let io = |what: &str, e: std::io::Error| {
            ModelError::whole_file(&shown, ModelErrorKind::Io, format!("cannot {what}: {e}"))
        };
        let meta = std::fs::metadata(path).map_err(|e| io("read the model file", e))?;
        if meta.is_dir() {
            return Err(ModelError::whole_file(
                &shown,
                ModelErrorKind::Io,
                "is a directory, not a model file",
            ));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(ModelError::whole_file(
                &shown,
                ModelErrorKind::Limit,
                format!(
                    "is {} bytes; model files are limited to {MAX_FILE_BYTES} bytes",
                    meta.len()
                ),
            ));
        }
        let bytes = std::fs::read(path).map_err(|e| io("read the model file", e))?;
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let at = e.utf8_error().valid_up_to();
                let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
                return Err(ModelError::at(
                    &shown,
                    &text,
                    at,
                    ModelErrorKind::Syntax,
                    "the file is not valid UTF-8",
                ));
            }
        };
        Model::read_str(&text, &shown, limits, shorthands)
    }

    /// Parse and validate model text (general or a shorthand of `shorthands`); `path`
    /// names the file in messages.
    pub(crate) fn read_str(
        text: &str,
        path: &str,
        limits: &Limits,
        shorthands: &[&dyn Shorthand],
    ) -> Result<Model, ModelError> {
        let table = toml::from_str::<toml::Table>(text).map_err(|e| {
            let at = e.span().map_or(0, |s| s.start);
            ModelError::at(
                path,
                text,
                at,
                ModelErrorKind::Syntax,
                format!("invalid TOML: {}", e.message()),
            )
        })?;
        if table.contains_key("system") {
            let kinds: Vec<&'static str> = shorthands.iter().map(|s| s.kind()).collect();
            let file = ShorthandFile {
                path,
                text,
                kinds: &kinds,
            };
            return match shorthand::reader(&table, shorthands) {
                Some(s) => s.read(&file, limits),
                None => Err(ModelError::at(
                    path,
                    text,
                    0,
                    ModelErrorKind::Value,
                    "a [system] shorthand, but no shorthand is on offer here; write the \
                     general model (frames, points, bodies)",
                )),
            };
        }
        Model::general(text.to_string(), path, limits)
    }

    /// Read a general document.
    fn general(text: String, path: &str, limits: &Limits) -> Result<Model, ModelError> {
        let src = Src { path, text: &text };
        let doc: Doc = toml::from_str(&text).map_err(|e| schema_error(&src, &e))?;
        Model::from_doc(doc, text, path, limits)
    }

    /// A model of the general document `doc`, read from `text` (empty for a document built
    /// in code: its errors then name no position), validated.
    pub(crate) fn from_doc(
        doc: Doc,
        text: String,
        path: &str,
        limits: &Limits,
    ) -> Result<Model, ModelError> {
        let src = Src { path, text: &text };
        let doc = super::joints::expand(&src, doc)?;
        limits.check(&src, &doc)?;
        let values: Vec<f64> = doc.parameters.as_ref().map_or(vec![], |p| {
            p.get_ref().0.iter().map(|(_, v)| *v.get_ref()).collect()
        });
        let v = validate_doc(&src, &doc, &values)?;
        let (names, defs, controller, simulation, visual) =
            (v.names, v.defs, v.controller, v.simulation, v.visual);
        let sweep = super::report::sweep(&src, &doc, &keys(&doc.parameters))?;
        Ok(Model {
            warnings: v.warnings,
            rates_consistent: v.rates_consistent,
            name: doc.name.get_ref().clone(),
            shorthand: None,
            controller,
            simulation,
            doc,
            path: path.to_string(),
            text,
            values,
            names,
            defs,
            visual,
            sweep,
        })
    }

    /// Check the model (as [`Model::to_toml_string`] writes it, so edits of the public
    /// fields count) with the same validator as a file, under `limits`.
    pub fn validate(&self, limits: &Limits) -> Result<(), ModelError> {
        Model::general(self.to_toml_string(), &self.name, limits).map(|_| ())
    }
}
