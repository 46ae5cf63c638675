//! pp's fuzz target bodies (see `bodies`), compiled into the cargo-fuzz binaries.

pub mod bodies;
