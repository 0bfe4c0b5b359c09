//! `Build::model(FILE)` — the build-script route for model files — reads, validates, derives
//! and writes `<name>.rs`; a bad or hostile file is a one-line located error and writes
//! nothing; an unchanged model does not touch the file.

mod support;

use std::fs;

#[test]
fn build_api_accepts_model_files() {
    let tmp = tempfile::tempdir().unwrap();
    let model = tmp.path().join("m.toml");
    fs::write(
        &model,
        "name = \"from_file\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 2\n\
         [parameters]\nm = [1.0, 0.5, 0.25]\nl = 0.5\n",
    )
    .unwrap();
    let out = tmp.path().join("out");
    let write = || {
        pydy_codegen::Build::new()
            .model(&model)
            .out_dir(&out)
            .cargo_metadata(false)
            .write()
    };
    let paths = write().unwrap();
    assert_eq!(paths, vec![out.join("from_file.rs")]);
    let code = fs::read_to_string(&paths[0]).unwrap();
    syn::parse_file(&code).unwrap();
    assert!(code.contains("pub const NAME: &str = \"from_file\";"));
    let defaults: String = code
        .split("DEFAULT_PARAMETERS: [f64; NP] = [")
        .nth(1)
        .unwrap()
        .split(']')
        .next()
        .unwrap()
        .split_whitespace()
        .collect();
    assert_eq!(defaults, "9.81f64,1f64,0.5f64,0.5f64,0.5f64,0.25f64,");
    let t0 = support::backdate(&paths[0]);
    write().unwrap();
    assert_eq!(fs::metadata(&paths[0]).unwrap().modified().unwrap(), t0);

    // A hostile name: a one-line error naming file:line:column, nothing new written.
    fs::write(
        &model,
        "name = \"x\\\"; fn evil() {} //\"\n[system]\nkind = \"cart_pendulum\"\nlinks = 1\n",
    )
    .unwrap();
    let e = write().unwrap_err().to_string();
    assert!(e.contains("m.toml:1:8: name "), "{e}");
    assert!(!e.contains('\n'));
    assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
    // A missing file.
    let e = pydy_codegen::Build::new()
        .model(tmp.path().join("nope.toml"))
        .out_dir(&out)
        .cargo_metadata(false)
        .write()
        .unwrap_err()
        .to_string();
    assert!(e.contains("nope.toml: cannot read"), "{e}");
}
