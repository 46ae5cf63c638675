//! The `pp` command's library: what `pp plan`, `pp compare` and `pp planners` do, and the
//! one record schema every output format writes. `cargo xtask compare` and `cargo xtask
//! plan` share this code.
//!
//! | module | what |
//! |---|---|
//! | [`record`] | the [`record::Record`] schema (runs and summaries), table / jsonl / csv writers |
//! | [`compare`] | running planners over a scenario's queries with repeats and seeds, reference optima |
//! | [`images`] | the pictures, animations and `index.html` of a comparison |
//! | [`input`] | a map or scenario file plus command-line flags into a scenario |
//! | [`cli`] | the `pp` command line and its exit codes |
//! | [`ompl_log`] | OMPL's benchmark log format |
//! | [`bench`] | the timing harness of `cargo xtask bench`: planners against a peer, in rounds |
//! | [`replan_input`] | the planners and one map's start/goal pairs `cargo xtask replan` runs, checked |
//! | [`replan_report`] | pictures and peer ratios of `cargo xtask replan`'s replanning walks |
//! | [`replan_table`] | the summary table (or JSON lines) of `cargo xtask replan` and its target lines |
//! | [`flags`] | value parsers for flags `cargo xtask replan` and `chase` share |
//! | [`chase_report`] | trajectory files, target positions and animations of `cargo xtask chase` |
//!
//! ```
//! let map = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/scenarios/maze.txt");
//! let (code, out) = pp_cli::cli::run_to_string(["pp", "plan", map, "--from", "0,0", "--to", "19,10", "--format", "jsonl"]);
//! assert_eq!(code, 0);
//! let record: pp_cli::record::Record = serde_json::from_str(out.lines().next().unwrap()).unwrap();
//! assert_eq!((record.algorithm.as_str(), record.solved), ("astar", Some(true)));
//! ```

pub mod bench;
pub mod chase_report;
pub mod cli;
pub mod compare;
pub mod flags;
pub mod images;
pub mod input;
pub mod ompl_log;
pub mod record;
pub mod replan_input;
pub mod replan_report;
pub mod replan_table;
