//! The seed's 2-link pendulum written out as a general model file (the public example
//! `cart_pendulum_2_general`) and the `[system]` shorthand are the same model: the same
//! parameters in the same order and the same operating point. (Their equations against
//! SymPy: `shipped_models.rs`.)

use pydy_codegen::model::Model;
use std::path::Path;

#[test]
fn written_out_pendulum_equals_the_shorthand() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/cart_pendulum_2_general.toml");
    let general = Model::from_file(path).unwrap();
    let short = pydy_codegen::systems::cart_pendulum::model(2);
    assert_eq!(general.parameter_names(), short.parameter_names());
    assert_eq!(general.parameters(), short.parameters());
    assert_eq!(general.operating_point(), short.operating_point());
}
