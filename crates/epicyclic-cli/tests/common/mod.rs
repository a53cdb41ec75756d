//! Helpers shared by the end-to-end tests of the `epicyclic` binary.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the binary built for these tests with `args`.
pub fn epicyclic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_epicyclic")).args(args).output().expect("the binary runs")
}

/// Standard output as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch directory under the system temp folder, removed (with its contents) when dropped.
pub fn scratch_dir(prefix: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(prefix).tempdir().expect("a temp dir")
}
