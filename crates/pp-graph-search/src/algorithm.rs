//! Names for the command line: the [`Algorithm`] and [`HeuristicKind`] registries.

use crate::SearchError;
use pp_grid::{Connectivity2, Connectivity3, Movement2, Movement3};
use std::fmt;
use std::str::FromStr;

/// The graph-search algorithms of this crate, by their kebab-case command-line names.
///
/// New planners of this crate (JPS, Theta*, ...) join this list; match with a wildcard arm.
///
/// ```
/// use pp_graph_search::Algorithm;
/// assert_eq!(Algorithm::WeightedAstar.name(), "weighted-astar");
/// assert_eq!("bidirectional-astar".parse::<Algorithm>(), Ok(Algorithm::BidirectionalAstar));
/// assert!("a-star".parse::<Algorithm>().is_err());
/// assert!(Algorithm::Dijkstra.is_optimal() && !Algorithm::Greedy.is_optimal());
/// assert_eq!(Algorithm::ALL.len(), 7);
/// assert_eq!("jps-block".parse::<Algorithm>(), Ok(Algorithm::JpsBlock));
/// assert_eq!("nbs".parse::<Algorithm>(), Ok(Algorithm::Nbs));
/// assert!(Algorithm::Jps.is_optimal() && Algorithm::ThetaStar.needs_unit_grid2());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Algorithm {
    /// Breadth-first search ([`crate::bfs()`]): fewest edges.
    Bfs,
    /// Depth-first search ([`crate::dfs()`]): some path.
    Dfs,
    /// Dijkstra's algorithm ([`crate::dijkstra()`]): cheapest path.
    Dijkstra,
    /// A* ([`crate::astar()`]): cheapest path with an admissible heuristic.
    Astar,
    /// Weighted A* ([`crate::weighted_astar()`]): at most `w` times the cheapest cost.
    WeightedAstar,
    /// Bidirectional A* ([`crate::bidirectional_astar()`]): cheapest path.
    BidirectionalAstar,
    /// NBS ([`crate::nbs()`]): bidirectional, cheapest path, at most twice the expansions of
    /// A*'s necessary set. Not in [`Algorithm::ALL`] (named by `nbs`).
    Nbs,
    /// Greedy best-first search ([`crate::greedy()`]): fast, not optimal.
    Greedy,
    /// Jump Point Search ([`crate::jps()`]): cheapest path, expands jump points only. 2D
    /// unit-cost grids, 8-connected without corner cutting (see [`Algorithm::UNIT_GRID2`]).
    Jps,
    /// Block-based JPS ([`crate::jps_block()`]): JPS with 64-cell bit-parallel scans.
    JpsBlock,
    /// JPS+ ([`crate::jps_plus()`]): JPS over precomputed jump distances.
    JpsPlus,
    /// Pruned block JPS ([`crate::jps2()`], JPS (B+P)): no diagonal jump point enters the
    /// open list.
    Jps2,
    /// Pruned JPS+ ([`crate::jps2_plus()`], JPS+ (P)): [`Algorithm::Jps2`] over precomputed
    /// jump distances.
    Jps2Plus,
    /// Theta* ([`crate::theta_star()`]): any-angle, at most the grid-optimal length.
    ThetaStar,
    /// Lazy Theta* ([`crate::lazy_theta_star()`]): any-angle, fewer line-of-sight checks.
    LazyThetaStar,
}

impl Algorithm {
    /// The algorithms that run on every graph and movement model of [`crate::search_grid2`]
    /// and [`crate::search_grid3`], in declaration order (see also [`Algorithm::UNIT_GRID2`]).
    pub const ALL: [Algorithm; 7] = [
        Algorithm::Bfs,
        Algorithm::Dfs,
        Algorithm::Dijkstra,
        Algorithm::Astar,
        Algorithm::WeightedAstar,
        Algorithm::BidirectionalAstar,
        Algorithm::Greedy,
    ];

    /// The planners for 2D grids without per-cell costs under [`Movement2::EIGHT`] (8-connected,
    /// no corner cutting) and one goal: JPS, block JPS, JPS+, their pruned forms, Theta*,
    /// Lazy Theta*.
    /// [`crate::search_grid2`] refuses other inputs for them with a typed error and
    /// [`crate::search_grid3`] refuses them.
    ///
    /// ```
    /// use pp_graph_search::Algorithm;
    /// let names: Vec<_> = Algorithm::UNIT_GRID2.iter().map(|a| a.name()).collect();
    /// assert_eq!(names, ["jps", "jps-block", "jps-plus", "jps2", "jps2-plus", "theta-star", "lazy-theta-star"]);
    /// ```
    pub const UNIT_GRID2: [Algorithm; 7] = [
        Algorithm::Jps,
        Algorithm::JpsBlock,
        Algorithm::JpsPlus,
        Algorithm::Jps2,
        Algorithm::Jps2Plus,
        Algorithm::ThetaStar,
        Algorithm::LazyThetaStar,
    ];

    /// Whether the algorithm is one of [`Algorithm::UNIT_GRID2`].
    ///
    /// ```
    /// assert!(!pp_graph_search::Algorithm::Astar.needs_unit_grid2());
    /// ```
    #[must_use]
    pub const fn needs_unit_grid2(self) -> bool {
        matches!(
            self,
            Algorithm::Jps
                | Algorithm::JpsBlock
                | Algorithm::JpsPlus
                | Algorithm::Jps2
                | Algorithm::Jps2Plus
                | Algorithm::ThetaStar
                | Algorithm::LazyThetaStar
        )
    }

    /// The kebab-case name used on the command line.
    ///
    /// ```
    /// assert_eq!(pp_graph_search::Algorithm::Bfs.name(), "bfs");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Algorithm::Bfs => "bfs",
            Algorithm::Dfs => "dfs",
            Algorithm::Dijkstra => "dijkstra",
            Algorithm::Astar => "astar",
            Algorithm::WeightedAstar => "weighted-astar",
            Algorithm::BidirectionalAstar => "bidirectional-astar",
            Algorithm::Nbs => "nbs",
            Algorithm::Greedy => "greedy",
            Algorithm::Jps => "jps",
            Algorithm::JpsBlock => "jps-block",
            Algorithm::JpsPlus => "jps-plus",
            Algorithm::Jps2 => "jps2",
            Algorithm::Jps2Plus => "jps2-plus",
            Algorithm::ThetaStar => "theta-star",
            Algorithm::LazyThetaStar => "lazy-theta-star",
        }
    }

    /// Whether the algorithm always returns a cheapest path (given an admissible heuristic
    /// for the heuristic ones). BFS is optimal only for uniform edge costs, so `false`.
    ///
    /// ```
    /// use pp_graph_search::Algorithm;
    /// let optimal: Vec<_> = Algorithm::ALL.iter().filter(|a| a.is_optimal()).map(|a| a.name()).collect();
    /// assert_eq!(optimal, ["dijkstra", "astar", "bidirectional-astar"]);
    /// ```
    #[must_use]
    pub const fn is_optimal(self) -> bool {
        matches!(
            self,
            Algorithm::Dijkstra
                | Algorithm::Astar
                | Algorithm::BidirectionalAstar
                | Algorithm::Nbs
                | Algorithm::Jps
                | Algorithm::JpsBlock
                | Algorithm::JpsPlus
                | Algorithm::Jps2
                | Algorithm::Jps2Plus
        )
    }

    /// Whether the algorithm uses [`GridSearchParams::heuristic`](crate::GridSearchParams).
    ///
    /// ```
    /// assert!(pp_graph_search::Algorithm::Greedy.uses_heuristic());
    /// ```
    #[must_use]
    pub const fn uses_heuristic(self) -> bool {
        matches!(
            self,
            Algorithm::Astar
                | Algorithm::WeightedAstar
                | Algorithm::BidirectionalAstar
                | Algorithm::Nbs
                | Algorithm::Greedy
        )
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = SearchError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let known = || Algorithm::ALL.into_iter().chain([Algorithm::Nbs]).chain(Algorithm::UNIT_GRID2);
        known().find(|a| a.name() == s).ok_or_else(|| SearchError::UnknownName {
            what: "algorithm",
            name: s.to_string(),
            expected: known().map(Algorithm::name).collect::<Vec<_>>().join(", "),
        })
    }
}

/// Which heuristic a grid search uses, chosen at run time (the unit types of
/// [`crate::heuristic`] are the compile-time form).
///
/// ```
/// use pp_graph_search::HeuristicKind;
/// use pp_grid::Movement2;
/// assert_eq!(HeuristicKind::default(), HeuristicKind::Auto);
/// assert_eq!(HeuristicKind::Auto.resolve2(Movement2::FOUR), HeuristicKind::Manhattan);
/// assert_eq!(HeuristicKind::Auto.resolve2(Movement2::EIGHT), HeuristicKind::Octile);
/// assert_eq!("chebyshev".parse::<HeuristicKind>(), Ok(HeuristicKind::Chebyshev));
/// assert!(!HeuristicKind::Manhattan.is_admissible2(Movement2::EIGHT));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum HeuristicKind {
    /// The tightest admissible built-in for the movement model: Manhattan for 4- and
    /// 6-connected, Octile otherwise (the default).
    #[default]
    Auto,
    /// [`crate::Manhattan`].
    Manhattan,
    /// [`crate::Euclidean`].
    Euclidean,
    /// [`crate::Octile`].
    Octile,
    /// [`crate::Chebyshev`].
    Chebyshev,
    /// [`crate::Zero`].
    Zero,
}

impl HeuristicKind {
    /// Every kind.
    pub const ALL: [HeuristicKind; 6] = [
        HeuristicKind::Auto,
        HeuristicKind::Manhattan,
        HeuristicKind::Euclidean,
        HeuristicKind::Octile,
        HeuristicKind::Chebyshev,
        HeuristicKind::Zero,
    ];

    /// The kebab-case name.
    ///
    /// ```
    /// assert_eq!(pp_graph_search::HeuristicKind::Octile.name(), "octile");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            HeuristicKind::Auto => "auto",
            HeuristicKind::Manhattan => "manhattan",
            HeuristicKind::Euclidean => "euclidean",
            HeuristicKind::Octile => "octile",
            HeuristicKind::Chebyshev => "chebyshev",
            HeuristicKind::Zero => "zero",
        }
    }

    /// Replaces [`HeuristicKind::Auto`] by its choice for a 2D movement model.
    #[must_use]
    pub fn resolve2(self, movement: Movement2) -> HeuristicKind {
        match (self, movement.connectivity) {
            (HeuristicKind::Auto, Connectivity2::Four) => HeuristicKind::Manhattan,
            (HeuristicKind::Auto, Connectivity2::Eight) => HeuristicKind::Octile,
            (k, _) => k,
        }
    }

    /// Replaces [`HeuristicKind::Auto`] by its choice for a 3D movement model.
    ///
    /// ```
    /// use pp_graph_search::HeuristicKind;
    /// use pp_grid::Movement3;
    /// assert_eq!(HeuristicKind::Auto.resolve3(Movement3::SIX), HeuristicKind::Manhattan);
    /// assert_eq!(HeuristicKind::Auto.resolve3(Movement3::TWENTY_SIX), HeuristicKind::Octile);
    /// ```
    #[must_use]
    pub fn resolve3(self, movement: Movement3) -> HeuristicKind {
        match (self, movement.connectivity) {
            (HeuristicKind::Auto, Connectivity3::Six) => HeuristicKind::Manhattan,
            (HeuristicKind::Auto, _) => HeuristicKind::Octile,
            (k, _) => k,
        }
    }

    /// Whether the heuristic is admissible (so A* and bidirectional A* stay optimal) under a
    /// 2D movement model: all but Manhattan with diagonal moves.
    #[must_use]
    pub fn is_admissible2(self, movement: Movement2) -> bool {
        !(self.resolve2(movement) == HeuristicKind::Manhattan && movement.connectivity != Connectivity2::Four)
    }

    /// Whether the heuristic is admissible under a 3D movement model: all but Manhattan
    /// beyond 6-connected.
    ///
    /// ```
    /// use pp_graph_search::HeuristicKind;
    /// use pp_grid::Movement3;
    /// assert!(!HeuristicKind::Manhattan.is_admissible3(Movement3::EIGHTEEN));
    /// assert!(HeuristicKind::Octile.is_admissible3(Movement3::EIGHTEEN));
    /// ```
    #[must_use]
    pub fn is_admissible3(self, movement: Movement3) -> bool {
        !(self.resolve3(movement) == HeuristicKind::Manhattan && movement.connectivity != Connectivity3::Six)
    }
}

impl fmt::Display for HeuristicKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for HeuristicKind {
    type Err = SearchError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        HeuristicKind::ALL.iter().copied().find(|k| k.name() == s).ok_or_else(|| SearchError::UnknownName {
            what: "heuristic",
            name: s.to_string(),
            expected: HeuristicKind::ALL.map(HeuristicKind::name).join(", "),
        })
    }
}
