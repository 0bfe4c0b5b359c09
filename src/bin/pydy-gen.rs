//! `pydy-gen`: derive, generate, evaluate and simulate multibody models from the command line.
fn main() {
    eprintln!("pydy-gen: not yet implemented");
    std::process::exit(2);
}
