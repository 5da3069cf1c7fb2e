//! The `tetherplan` command-line tool.
fn main() {}
