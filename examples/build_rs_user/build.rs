//! Generates `$OUT_DIR/cart_pendulum_5.rs` from `models/cart_pendulum_5.toml` (rewritten only
//! when its content changes; cargo reruns this when the model file changes).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=build.rs");
    pydy_codegen::Build::new()
        .model("models/cart_pendulum_5.toml")
        .write_to_out_dir()?;
    Ok(())
}
