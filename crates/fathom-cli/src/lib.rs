//! The `fathom` command line's shared part: the seed paper's tables (`docs/PAPER.md`), which
//! the binary's figures, the `paper_tables` example and the tests use. The commands
//! themselves are the `fathom` binary (`src/main.rs`).

pub mod paper;
