//! The `pp` command's library: what `pp plan`, `pp compare` and `pp planners` do, and the
//! one record schema every output format writes. `cargo xtask compare` shares this code.

pub mod ompl_log;
