//! The error type of the facade.

use std::path::PathBuf;

/// What can go wrong loading a scenario or running a planner through the facade.
#[derive(Debug, thiserror::Error)]
pub enum FacadeError {
    /// A scenario file is malformed (TOML syntax, unknown key, wrong type or value).
    #[error("{}:{line}: {message}", file.display())]
    Scenario {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line (0 when not tied to a line).
        line: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A map referenced by a scenario could not be read.
    #[error(transparent)]
    Grid(#[from] pp_grid::GridError),
    /// A planner rejected its input.
    #[error(transparent)]
    Search(#[from] pp_graph_search::SearchError),
    /// A world or query is geometrically invalid.
    #[error(transparent)]
    Geometry(#[from] pp_geometry::GeometryError),
    /// A sampling planner rejected its input.
    #[error(transparent)]
    Sampling(#[from] pp_sampling::SamplingError),
    /// A replanning or chase planner rejected its input.
    #[error(transparent)]
    Dynamic(#[from] pp_graph_search::dynamic::DynamicError),
    /// A reactive planner rejected its input.
    #[error(transparent)]
    Reactive(#[from] pp_reactive::ReactiveError),
    /// No planner has this name.
    #[error("unknown algorithm `{name}`; known: {known}")]
    UnknownAlgorithm {
        /// The name asked for.
        name: String,
        /// The registered names, comma separated.
        known: String,
    },
    /// A planner parameter has the wrong name, type or value.
    #[error("{}{}: {message}", file.display(), if *line == 0 { format!(": --param {planner}.{key}") } else { format!(":{line}: parameter `{planner}.{key}`") })]
    Parameter {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of the key in the file; 0 when it came from [`crate::RunOptions`]
        /// (the command line).
        line: usize,
        /// The planner the parameter was given for.
        planner: String,
        /// The parameter.
        key: String,
        /// What was wrong.
        message: String,
    },
    /// A planner rejected its input or parameters (for example a step of zero).
    #[error("{}{}: {algorithm}: {message}", file.display(), if *line == 0 { String::new() } else { format!(":{line}") })]
    Planner {
        /// The scenario file.
        file: PathBuf,
        /// 1-based line of the planner's `[params.NAME]` table (0 when there is none: the
        /// message then names the `--param`s of the run options).
        line: usize,
        /// The planner.
        algorithm: String,
        /// The planner crate's error, with the parameters set in the run options if any.
        message: String,
    },
    /// A planner does not apply to this kind of scenario.
    #[error("algorithm `{algorithm}` does not apply to {kind} scenarios{reason} (these do: {applicable})")]
    NotApplicable {
        /// The planner.
        algorithm: String,
        /// The scenario kind ([`crate::Space::kind`]).
        kind: &'static str,
        /// Why, when the kind is right but the map is not (`": it needs …"`), else empty.
        reason: String,
        /// The planners that apply, comma separated.
        applicable: String,
    },
}
