//! The build-script API: generate model modules into `OUT_DIR`, the way `prost-build` and
//! `bindgen` do.
//!
//! ```no_run
//! // build.rs
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     pydy_codegen::Build::new()
//!         .model("models/pendulum.toml")
//!         // a model built in code: here the seed's 5-link cart pendulum
//!         .add_model(pydy_codegen::systems::cart_pendulum::model(5))
//!         .write_to_out_dir()?;
//!     Ok(())
//! }
//! // src/lib.rs:
//! // pub mod cart_pendulum_5 { include!(concat!(env!("OUT_DIR"), "/cart_pendulum_5.rs")); }
//! ```
//! Each model becomes `<out_dir>/<name>.rs`, written atomically and only when its content
//! changed ([`crate::targets::write::write_if_changed`]); for model files `cargo:rerun-if-changed`
//! lines are printed when running under cargo.

use crate::compile::{FnKind, compile_only, compile_subset};
use crate::emit::{EmitOptions, RuntimeImpl, emit};
use crate::error::CodegenError;
use crate::expr::Context;
use crate::mechanics::EquationsOfMotion;
use crate::targets::write::write_if_changed;
use std::path::{Path, PathBuf};

enum Source {
    File(PathBuf),
    Model(Box<crate::model::Model>),
    Equations(Box<(Context, EquationsOfMotion)>),
}

/// A set of models to generate (see the module docs).
#[derive(Default)]
pub struct Build {
    sources: Vec<Source>,
    out_dir: Option<PathBuf>,
    options: EmitOptions,
    cargo: Option<bool>,
    index: Option<String>,
    functions: Option<Vec<String>>,
}

/// Whether [`from_model_file`] reads model files in this build (build scripts may check it
/// to fall back to built-in systems).
pub const MODEL_FILES_SUPPORTED: bool = true;

/// Read and validate a model file ([`crate::model::Model::from_file`]) and derive its
/// equations of motion (name and default parameters from the file).
pub fn from_model_file(path: &Path) -> Result<(Context, EquationsOfMotion), CodegenError> {
    let model =
        crate::model::Model::from_file(path).map_err(|e| CodegenError::Model(e.to_string()))?;
    let mut ctx = Context::new();
    let eom = model.derive(&mut ctx)?;
    Ok((ctx, eom))
}

impl Build {
    /// No models yet; the output goes to `OUT_DIR` unless [`Build::out_dir`] is set.
    pub fn new() -> Build {
        Build::default()
    }

    /// Add a model file (TOML).
    pub fn model(mut self, path: impl AsRef<Path>) -> Build {
        self.sources.push(Source::File(path.as_ref().to_path_buf()));
        self
    }

    /// Add a validated model (read from a file, written as a shorthand, or built in code:
    /// [`crate::systems`], [`crate::model::builder`]), derived with its current parameter
    /// values as defaults.
    pub fn add_model(mut self, model: crate::model::Model) -> Build {
        self.sources.push(Source::Model(Box::new(model)));
        self
    }

    /// Add equations of motion built in Rust (with the context that owns them).
    pub fn equations(mut self, ctx: Context, eom: EquationsOfMotion) -> Build {
        self.sources.push(Source::Equations(Box::new((ctx, eom))));
        self
    }

    /// Where to write (default: the `OUT_DIR` environment variable).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Build {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Emit an `impl pydy_runtime::System` (when the crate depends on pydy-runtime).
    pub fn runtime(mut self, runtime: RuntimeImpl) -> Build {
        self.options.runtime = runtime;
        self
    }

    /// `#![no_std]`-ready modules: math through `libm` (the including crate depends on
    /// `libm`), no allocation. Refused together with a runtime impl, which needs std.
    pub fn no_std(mut self, on: bool) -> Build {
        self.options.no_std = on;
        self
    }

    /// Statements per emitted function before it is split (default 1000).
    pub fn chunk_statements(mut self, n: usize) -> Build {
        self.options.chunk_statements = n.max(1);
        self
    }

    /// Print `cargo:rerun-if-changed` lines (default: when `OUT_DIR` is set, i.e. under
    /// cargo).
    pub fn cargo_metadata(mut self, on: bool) -> Build {
        self.cargo = Some(on);
        self
    }

    /// Also write `<out_dir>/<file>`, an index of every generated model as
    /// `pub mod <name> { include!(concat!(env!("OUT_DIR"), "/<name>.rs")); }`, so that a crate
    /// can `include!` all of them at once (`pub mod models { include!(…/models.rs) }`).
    pub fn index(mut self, file: &str) -> Build {
        self.index = Some(file.to_string());
        self
    }

    /// Generate only these contract functions (by name, as in generated code: `"rhs"`,
    /// `"forcing_full_jacobian_x"`, …) and those they call (`crate::contract::subset`), for every
    /// model; the module's header says which. The default is the whole contract. An unknown
    /// name is an error of [`Build::write`] that names it and lists the valid ones; so is
    /// a function a model does not have, and a runtime impl without the `System` methods
    /// (`rhs`, `mass_matrix_full`, `forcing_full` and the three Jacobians).
    pub fn functions<S: AsRef<str>>(mut self, names: &[S]) -> Build {
        self.functions = Some(names.iter().map(|s| s.as_ref().to_string()).collect());
        self
    }

    /// Generate every model; returns the written (or unchanged) paths, one per model (and
    /// the index last, if asked for).
    pub fn write(self) -> Result<Vec<PathBuf>, CodegenError> {
        let out_dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or_else(|| {
                    CodegenError::Model(
                        "OUT_DIR is not set: call out_dir() outside build scripts".into(),
                    )
                })?,
        };
        let cargo = self.cargo.unwrap_or(std::env::var_os("OUT_DIR").is_some());
        let subset = self
            .functions
            .as_deref()
            .map(crate::contract::subset::functions_named)
            .transpose()?;
        // Everything is derived and emitted before anything is written: an error in any
        // model writes nothing.
        let mut files: Vec<(PathBuf, String)> = Vec::new();
        let mut names: Vec<(String, String)> = Vec::new();
        for src in self.sources {
            let (mut ctx, eom) = match src {
                Source::File(path) => {
                    if cargo {
                        println!("cargo:rerun-if-changed={}", path.display());
                    }
                    from_model_file(&path)?
                }
                Source::Model(model) => {
                    let mut ctx = Context::new();
                    let eom = model.derive(&mut ctx)?;
                    (ctx, eom)
                }
                Source::Equations(b) => *b,
            };
            let model = match &subset {
                Some(kinds) => compile_subset(&mut ctx, &eom, kinds)?,
                None => compile_only(&mut ctx, &eom, &FnKind::default_set())?,
            };
            if names.iter().any(|(n, _)| *n == model.name) {
                return Err(CodegenError::Model(format!(
                    "two models are named `{}`",
                    model.name
                )));
            }
            let code = emit(&model, &self.options)?;
            files.push((out_dir.join(format!("{}.rs", model.name)), code));
            names.push((
                model.name.clone(),
                format!(
                    " The model `{}` ({} coordinates, {} speeds, {} inputs, {} parameters), generated by pydy-codegen.",
                    model.name,
                    model.nq(),
                    model.nu(),
                    model.nr(),
                    model.np()
                ),
            ));
        }
        if let Some(file) = &self.index {
            files.push((out_dir.join(file), crate::emit::index(&names)?));
        }
        std::fs::create_dir_all(&out_dir).map_err(|e| CodegenError::io(&out_dir, e))?;
        let mut written = Vec::with_capacity(files.len());
        for (path, code) in files {
            write_if_changed(&path, code.as_bytes())?;
            written.push(path);
        }
        Ok(written)
    }

    /// [`Build::write`] into `OUT_DIR`, ignoring any [`Build::out_dir`].
    pub fn write_to_out_dir(mut self) -> Result<Vec<PathBuf>, CodegenError> {
        self.out_dir = None;
        self.write()
    }
}
