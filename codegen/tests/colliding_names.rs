//! Valid model names that collide with what the generated module defines (`NQ`, `NAME`,
//! `PARAMETERS`, …) or uses from the prelude (`Option`, `Some`, `Ok`, `TryInto`, …) still give
//! code that compiles, with the `pydy_runtime::System` impl. Before the fix, a model named
//! `NQ` emitted `pub struct NQ;` next to `pub const NQ` (E0428).
//!
//! All names are emitted as modules of one temporary crate, built once offline. The runtime
//! impl is compiled against a dependency-free stand-in crate `pydy-runtime` whose source is the
//! real `runtime/src/system.rs` (the trait the impl must satisfy), so no numeric library is
//! built.

use pydy_codegen::expr::Context;
use pydy_codegen::{EmitOptions, RuntimeImpl, compile, emit};
use std::path::Path;
use std::process::Command;

const NAMES: &[&str] = &[
    "NQ",
    "NU",
    "NR",
    "NP",
    "NX",
    "NAME",
    "PARAMETERS",
    "COORDINATES",
    "SPEEDS",
    "INPUTS",
    "DEFAULT_PARAMETERS",
    "Option",
    "Some",
    "None",
    "Ok",
    "Err",
    "Result",
    "TryInto",
    "try_into",
    "Vec",
    "Box",
    "String",
    "Default",
    "Clone",
    "Copy",
    "Debug",
    "PartialEq",
    "Eq",
    "Sized",
    "Send",
    "Into",
    "From",
    "Iterator",
    "System",
    "Model",
    "model",
    "arr",
    "rhs",
    "mass_matrix",
    "forcing_full",
    "p",
    "x",
    "t",
    "F64",
    "Self_",
];

#[test]
fn colliding_model_names_compile_with_the_runtime_impl() {
    let tmp = tempfile::tempdir().unwrap();
    // The stand-in runtime: the real trait, without its crate-level docs.
    let rt = tmp.path().join("pydy-runtime");
    std::fs::create_dir_all(rt.join("src")).unwrap();
    let system = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../runtime/src/system.rs"),
    )
    .unwrap();
    let system: String = system
        .lines()
        .filter(|l| !l.starts_with("//!"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(rt.join("src/lib.rs"), system).unwrap();
    std::fs::write(
        rt.join("Cargo.toml"),
        "[package]\nname = \"pydy-runtime\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n[workspace]\n",
    )
    .unwrap();

    let root = tmp.path().join("names");
    std::fs::create_dir_all(root.join("src")).unwrap();
    std::fs::write(
        root.join("Cargo.toml"),
        format!(
            "[package]\nname = \"names\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n\
             [dependencies]\npydy-runtime = {{ path = {:?} }}\n\n[workspace]\n",
            rt.display().to_string()
        ),
    )
    .unwrap();
    let mut lib = String::from("#![forbid(unsafe_code)]\n");
    for name in NAMES {
        assert!(pydy_codegen::model::is_valid_identifier(name), "{name}");
        let mut ctx = Context::new();
        let mut eom = pydy_codegen::systems::cart_pendulum(&mut ctx, 1).unwrap();
        eom.name = name.to_string();
        let c = compile(&mut ctx, &eom).unwrap();
        let code = emit(
            &c,
            &EmitOptions {
                runtime: RuntimeImpl::Always,
                ..EmitOptions::default()
            },
        )
        .unwrap();
        std::fs::write(root.join(format!("src/{name}.rs")), code).unwrap();
        lib.push_str(&format!(
            "#[allow(non_snake_case)]\npub mod {name};\n\
             const _: () = {{ fn check<S: ::pydy_runtime::System + ::core::default::Default>() {{}} \
             fn use_it() {{ check::<crate::{name}::Model>(); }} }};\n"
        ));
    }
    std::fs::write(root.join("src/lib.rs"), lib).unwrap();
    let out = Command::new(env!("CARGO"))
        .args(["build", "--offline", "--quiet"])
        .current_dir(&root)
        .env("CARGO_TARGET_DIR", tmp.path().join("target"))
        .env("RUSTFLAGS", "-D warnings -A dead_code")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "generated code for colliding names does not compile:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
