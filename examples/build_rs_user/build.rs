//! Generates `$OUT_DIR/cart_pendulum_5.rs` (rewritten only when its content changes).
fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cargo:rerun-if-changed=build.rs");
    pydy_codegen::Build::new().cart_pendulum(5).write_to_out_dir()?;
    Ok(())
}
