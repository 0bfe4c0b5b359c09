//! `pydy::bundled`: the CLI runs a model on compiled code exactly when this build bundles
//! code of the same structure, whatever its parameter values or operating point.

use pydy::codegen::model::Model;

/// Every shipped model file finds its own bundled module, under its own name.
#[test]
fn every_shipped_model_finds_its_code() {
    let mut n = 0;
    for e in std::fs::read_dir("models").unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let m = Model::from_file(&path).unwrap();
        let sys = pydy::bundled(&m).unwrap_or_else(|| panic!("{}: not bundled", path.display()));
        assert_eq!(sys.nq(), m.nq(), "{}", path.display());
        assert_eq!(sys.parameter_names(), m.parameter_names());
        n += 1;
    }
    assert!(n >= 14, "only {n} model files");
}

/// Other parameter values and another operating point keep the structure; another
/// parameter or another body does not.
#[test]
fn structure_decides() {
    let text = std::fs::read_to_string("models/whipple_bicycle.toml").unwrap();
    let mut m = Model::from_str(&text, "bike.toml").unwrap();
    m.set_parameter("v", 7.5).unwrap();
    let sys = pydy::bundled(&m).expect("the bicycle at 7.5 m/s is still the bicycle");
    assert_eq!(sys.name(), "whipple_bicycle");
    let extra = text.replacen("[parameters]\n", "[parameters]\nunused_k = 1.0\n", 1);
    assert_ne!(extra, text, "the bicycle file has a [parameters] table");
    let m = Model::from_str(&extra, "bike.toml").unwrap();
    assert!(
        pydy::bundled(&m).is_none(),
        "a 29th parameter changes the code"
    );
    assert!(
        pydy::bundled(&pydy::codegen::systems::cart_pendulum::model(9)).is_none(),
        "n = 9 is not bundled"
    );
    let five = pydy::bundled(&pydy::codegen::systems::cart_pendulum::model(5)).unwrap();
    assert_eq!(five.nq(), 6);
}
