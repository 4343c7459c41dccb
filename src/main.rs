//! The `fathom` command-line interface.
fn main() {}
