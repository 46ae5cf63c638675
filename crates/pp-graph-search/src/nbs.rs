//! NBS: near-optimal bidirectional search (Chen, Holte, Zilles and Sturtevant, IJCAI 2017).

use crate::bidirectional_astar::{Backward, Direction, Forward, Meeting};
use crate::{NodeHeuristic, NodePath, ReverseGraph, SearchStats, Trace};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// NBS (Chen et al., "Front-to-End Bidirectional Heuristic Search with Near-Optimal Node
/// Expansions", IJCAI 2017): a bidirectional search that expands nodes in *pairs*, one
/// forward from `start` and one backward from the goals, always a pair of least lower bound
///
/// ```text
/// lb(u, v) = max(f_F(u), f_B(v), g_F(u) + g_B(v))          f_F = g_F + h_F, f_B = g_B + h_B
/// C        = min lb over open pairs (never decreases)
/// waiting  open nodes with f > C (a heap on f); ready: open nodes with f ≤ C
/// step     promote waiting nodes with f ≤ C; if min g_F(ready) + min g_B(ready) ≤ C,
///          expand one ready node per side whose g's sum to ≤ C; else raise C to the least of
///          the waiting f's and that sum
/// stop     when the best meeting cost U ≤ C (or a side runs out of open nodes)
/// ```
/// f, C and the sums compared with C are rounded down to 2⁻³² relative, so the returned
/// cost is optimal to 2⁻³² relative (as the open lists of [`crate::SearchState`]).
///
/// **The guarantee.** Every expansion happens at some `C ≤ C*` (the optimal cost), each node
/// is expanded at most once per side, and a backward node is expanded only together with a
/// forward one whose g's sum to at most C: those pairs are disjoint, so they form a matching
/// in the graph of pairs with `lb ≤ C`, and a matching is no larger than any vertex cover.
/// Forward A*'s necessary expansions (the nodes with `d(start, u) + h_F(u) < C*`) cover the
/// pairs with `lb < C*`, and every forward node expanded has `d + h_F ≤ C`. Hence
///
/// ```text
/// expansions while C < C*  ≤ 2 · |{u : d(start, u) + h_F(u) < C*}|     (A*'s necessary set)
/// all expansions           ≤ 2 · |{u : d(start, u) + h_F(u) ≤ C*}|     (A*'s set with every tie)
/// ```
/// [`NbsState::expansions_below`] gives the first count; the proptests check both.
///
/// **Ties.** Within a layer (one C) any pair whose g's sum to at most C has `lb = C`; which
/// one is taken decides how many nodes of the last layer (`C = C*`, where on octile maps a
/// whole parallelogram of cells ties) are expanded before the frontiers meet: the paper's
/// choice (least g on each side) expands about half of it. [`NbsTies`] picks the rule; the
/// default ([`NbsTies::ForwardDive`]) takes the forward ready node of least f (ties toward
/// larger g: A*'s order, which dives along a tied layer) when it pairs with the backward
/// least g, and expands it alone when its f is C (a tie, as A* expands it); the backward side
/// expands its least-g node only in pairs, so the matching argument above still holds. A node
/// taken by least f or by least g has an optimal g: a node with a non-optimal g has an
/// optimal-path ancestor that is ready with a strictly smaller f and a smaller g. So no node
/// is reopened.
///
/// Input contract: edge costs finite and ≥ 0; `to_goal` consistent toward the goals,
/// `to_start` consistent toward `start` on reversed edges; both finite and ≥ 0 (as
/// [`crate::bidirectional_astar()`]). With several goals the backward search starts from all.
///
/// Memory: an [`NbsState`], reused across queries: 2 × 16 bytes per node and the heaps.
///
/// # Complexity
/// O((V + E) log V).
///
/// # Panics
/// If `start` or a goal is `>= graph.n_nodes()`, the graph yields an index out of range, or
/// the graph has more than `u32::MAX` nodes.
///
/// # Examples
/// ```
/// use pp_graph_search::{nbs, GridGraph2, GridHeuristic, NbsState, NoTrace, Octile};
/// use pp_grid::{Cell2, Grid2, Movement2};
/// let grid = Grid2::from_ascii("\
/// .....
/// .###.
/// .....
/// ").unwrap();
/// let g = GridGraph2::new(&grid, Movement2::EIGHT);
/// let (start, goal) = (Cell2::new(0, 1), Cell2::new(4, 1));
/// let to_goal = GridHeuristic::new(&g, Octile, std::slice::from_ref(&goal));
/// let to_start = GridHeuristic::new(&g, Octile, std::slice::from_ref(&start));
/// let mut state = NbsState::new();
/// let (path, stats) = nbs(&g, grid.index(start), &[grid.index(goal)], &to_goal, &to_start, &mut state, &mut NoTrace);
/// let path = path.unwrap();
/// assert_eq!(path.cost, 6.0); // around the wall, no corner cutting
/// assert_eq!(path.nodes.first(), Some(&grid.index(start)));
/// assert_eq!(path.nodes.last(), Some(&grid.index(goal)));
/// assert!(state.expansions_below(path.cost) <= stats.expanded);
/// ```
pub fn nbs<G, HF, HB, T>(
    graph: &G,
    start: usize,
    goals: &[usize],
    to_goal: &HF,
    to_start: &HB,
    state: &mut NbsState,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: ReverseGraph + ?Sized,
    HF: NodeHeuristic + ?Sized,
    HB: NodeHeuristic + ?Sized,
    T: Trace,
{
    let n = graph.n_nodes();
    assert!(start < n, "start node {start} is out of range for a graph of {n} nodes");
    assert!(u32::try_from(n).is_ok(), "NBS indexes nodes with u32: {n} nodes");
    let NbsState { fwd, bwd, layers, ties } = state;
    let ties = *ties;
    fwd.begin(n);
    bwd.begin(n);
    layers.clear();
    let mut stats = SearchStats::default();
    let mut best = Meeting { cost: f64::INFINITY, node: usize::MAX };

    // C starts at 0, below every bound; the first rounds raise it to the least lb.
    let mut c = 0.0;
    fwd.offer(start, 0.0, to_goal.estimate(start), None, c);
    stats.generated += 1;
    trace.generated(start);
    for &t in goals {
        assert!(t < n, "goal node {t} is out of range for a graph of {n} nodes");
        if !bwd.is_reached(t) {
            bwd.offer(t, 0.0, to_start.estimate(t), None, c);
            stats.generated += 1;
            trace.generated(t);
        }
    }
    if bwd.is_reached(start) {
        best = Meeting { cost: 0.0, node: start };
    }
    let mut layer_expanded = 0usize;
    let mut max_open = fwd.open + bwd.open;
    while q(best.cost) > c {
        fwd.promote(c);
        bwd.promote(c);
        let pair = match (fwd.least_g(), bwd.least_g()) {
            (Some(a), Some(b)) if q(a.0 + b.0) <= c => Some((a, b)),
            _ => None,
        };
        let Some(((ga, a), (gb, b))) = pair else {
            // No pair at C: raise it to the next lower bound (each candidate is above C).
            let mut next = f64::INFINITY;
            for side in [&mut *fwd, &mut *bwd] {
                if let Some(f) = side.least_waiting_f() {
                    next = next.min(f);
                }
            }
            if let (Some(a), Some(b)) = (fwd.least_g(), bwd.least_g()) {
                next = next.min(q(a.0 + b.0));
            }
            let exhausted = fwd.open == 0 || bwd.open == 0;
            if exhausted || !next.is_finite() {
                break;
            }
            layers.push((c, layer_expanded));
            layer_expanded = 0;
            c = next;
            continue;
        };
        // The side's ready node of least f (ties toward larger g) when it pairs, else its
        // ready node of least g (see the docs and `NbsTies`).
        let mut single = false;
        let u = match fwd.best_ready() {
            Some((gu, u)) if ties != NbsTies::LeastG && q(gu + gb) <= c => {
                single = ties == NbsTies::ForwardDive && c <= q(gu + to_goal.estimate(u));
                u
            }
            _ => a,
        };
        let gu = fwd.g[u];
        let v = match bwd.best_ready() {
            Some((gv, v)) if ties == NbsTies::Dive && q(gu + gv) <= c => v,
            _ => b,
        };
        debug_assert!(q(gu + bwd.g[v]) <= c && ga <= gu);
        stats.generated += expand::<Forward, _, _, _>(graph, fwd, bwd, u, to_goal, c, &mut best, trace);
        stats.expanded += 1;
        layer_expanded += 1;
        if !single && q(best.cost) > c {
            stats.generated += expand::<Backward, _, _, _>(graph, bwd, fwd, v, to_start, c, &mut best, trace);
            stats.expanded += 1;
            layer_expanded += 1;
        }
        max_open = max_open.max(fwd.open + bwd.open);
    }
    layers.push((c, layer_expanded));
    stats.max_open = max_open;

    let path = best.cost.is_finite().then(|| best.path(fwd.path_to(best.node), |v| bwd.parent_of(v)));
    stats.path_nodes = path.as_ref().map_or(0, NodePath::len);
    (path, stats)
}

/// Reusable state of [`nbs`]: per side 16 bytes per node (g, parent, a generation-stamped
/// status) reset in O(1) per query, three heaps per side, and the expansions per layer of
/// the last query.
///
/// ```
/// let state = pp_graph_search::NbsState::new();
/// assert_eq!(state.expansions_below(f64::INFINITY), 0);
/// ```
#[derive(Debug, Clone, Default)]
pub struct NbsState {
    fwd: Side,
    bwd: Side,
    /// `(C, expansions at that C)` of the last query, C increasing.
    layers: Vec<(f64, usize)>,
    ties: NbsTies,
}

/// Which node each side of [`nbs`] takes within a layer (one lower bound C): every choice
/// keeps the guarantee and returns the same cost; they differ in the expansions of tied
/// layers. Measured on Moving AI maps in `docs/benchmarks.md` ("Bidirectional search").
///
/// ```
/// assert_eq!(pp_graph_search::nbs::NbsTies::default(), pp_graph_search::nbs::NbsTies::ForwardDive);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum NbsTies {
    /// The paper's choice: each side's ready node of least g.
    LeastG,
    /// Each side's ready node of least f, ties toward larger g, when it pairs (else least g).
    Dive,
    /// As `Dive` on the forward side, and a forward node whose f equals C is expanded alone
    /// (A*'s own tie expansions); the backward side takes its least g and expands only in
    /// pairs. The default: no more expansions than A* on every sampled Moving AI row.
    #[default]
    ForwardDive,
}

impl NbsState {
    /// An empty state with the default [`NbsTies`]; arrays grow on the first query.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty state whose searches take nodes by `ties`.
    ///
    /// ```
    /// use pp_graph_search::{nbs::NbsTies, NbsState};
    /// assert_eq!(NbsState::with_ties(NbsTies::LeastG).ties(), NbsTies::LeastG);
    /// ```
    #[must_use]
    pub fn with_ties(ties: NbsTies) -> Self {
        NbsState { ties, ..Self::default() }
    }

    /// The tie rule of this state.
    #[must_use]
    pub fn ties(&self) -> NbsTies {
        self.ties
    }

    /// Expansions of the last query made while the lower bound `C` was below `bound`: with
    /// `bound` = the optimal cost, the expansions the guarantee of [`nbs`] counts against A*'s
    /// necessary set.
    #[must_use]
    pub fn expansions_below(&self, bound: f64) -> usize {
        self.layers.iter().filter(|&&(c, _)| c < bound).map(|&(_, e)| e).sum()
    }
}

const UNSEEN: u32 = 0;
const WAITING: u32 = 1;
const READY: u32 = 2;
const CLOSED: u32 = 3;
const NO_PARENT: u32 = u32::MAX;

/// Heap entry: `(key, tie, node)`, least first (`Reverse`).
type Entry = Reverse<(u64, u64, u32)>;

/// One side of the search.
#[derive(Debug, Clone, Default)]
struct Side {
    g: Vec<f64>,
    parent: Vec<u32>,
    /// `generation << 2 | status`; an older generation reads as unseen.
    mark: Vec<u32>,
    generation: u32,
    /// Open nodes (waiting or ready).
    open: usize,
    /// Waiting nodes by (f, larger g first).
    waiting: BinaryHeap<Entry>,
    /// Ready nodes by g (then node).
    ready_g: BinaryHeap<Entry>,
    /// Ready nodes by (f, larger g first).
    ready_f: BinaryHeap<Entry>,
}

/// `x ≥ 0` rounded down to 32 significant bits (2⁻³² relative): lower bounds stay lower
/// bounds, and sums of the same steps in different orders (1 + √2 against √2 + 1) tie
/// exactly, as they do in exact arithmetic; without it the tied last layer splits into
/// rounding-level layers.
#[inline]
fn q(x: f64) -> f64 {
    f64::from_bits(x.to_bits() & !((1u64 << 20) - 1))
}

/// Order-preserving bits of a finite `f64 ≥ 0` (and +∞).
#[inline]
fn bits(x: f64) -> u64 {
    debug_assert!(x >= 0.0, "negative key {x}");
    // -0.0 would sort above everything: fold it to 0.
    (x + 0.0).to_bits()
}

impl Side {
    fn begin(&mut self, n: usize) {
        if self.g.len() < n {
            self.g.resize(n, f64::INFINITY);
            self.parent.resize(n, NO_PARENT);
            self.mark.resize(n, 0);
        }
        if self.generation >= (u32::MAX >> 2) - 1 {
            self.mark.fill(0);
            self.generation = 0;
        }
        self.generation += 1;
        self.open = 0;
        self.waiting.clear();
        self.ready_g.clear();
        self.ready_f.clear();
    }

    #[inline]
    fn status(&self, v: usize) -> u32 {
        let m = self.mark[v];
        if m >> 2 == self.generation { m & 3 } else { UNSEEN }
    }

    #[inline]
    fn set_status(&mut self, v: usize, s: u32) {
        self.mark[v] = self.generation << 2 | s;
    }

    fn is_reached(&self, v: usize) -> bool {
        self.status(v) != UNSEEN
    }

    /// g of `v` this query (∞ when unseen).
    #[inline]
    fn g_of(&self, v: usize) -> f64 {
        if self.status(v) == UNSEEN { f64::INFINITY } else { self.g[v] }
    }

    fn parent_of(&self, v: usize) -> Option<usize> {
        let p = self.parent[v];
        (self.is_reached(v) && p != NO_PARENT).then_some(p as usize)
    }

    /// Opens (or lowers) `v` at cost `g` with estimate `h`: ready when `g + h ≤ c`.
    #[inline]
    fn offer(&mut self, v: usize, g: f64, h: f64, parent: Option<usize>, c: f64) {
        if matches!(self.status(v), UNSEEN | CLOSED) {
            self.open += 1;
        }
        self.g[v] = g;
        self.parent[v] = parent.map_or(NO_PARENT, |p| p as u32);
        let f = q(g + h);
        let e = Reverse((bits(f), !bits(g), v as u32));
        if f <= c {
            self.set_status(v, READY);
            self.ready_f.push(e);
            self.ready_g.push(Reverse((bits(g), 0, v as u32)));
        } else {
            self.set_status(v, WAITING);
            self.waiting.push(e);
        }
    }

    /// Whether a `(·, !g, v)` or `(g, ·, v)` entry still describes `v` in `status`.
    #[inline]
    fn live(&self, v: u32, g_bits: u64, status: u32) -> bool {
        let v = v as usize;
        self.status(v) == status && self.g[v].to_bits() == g_bits
    }

    /// Moves the waiting nodes with `f ≤ c` to ready.
    fn promote(&mut self, c: f64) {
        while let Some(&Reverse((f, not_g, v))) = self.waiting.peek() {
            if !self.live(v, !not_g, WAITING) {
                self.waiting.pop();
                continue;
            }
            if c < f64::from_bits(f) {
                break;
            }
            self.waiting.pop();
            self.set_status(v as usize, READY);
            self.ready_f.push(Reverse((f, not_g, v)));
            self.ready_g.push(Reverse((!not_g, 0, v)));
        }
    }

    fn least_waiting_f(&mut self) -> Option<f64> {
        while let Some(&Reverse((f, not_g, v))) = self.waiting.peek() {
            if self.live(v, !not_g, WAITING) {
                return Some(f64::from_bits(f));
            }
            self.waiting.pop();
        }
        None
    }

    /// The ready node of least g, as `(g, node)`.
    fn least_g(&mut self) -> Option<(f64, usize)> {
        while let Some(&Reverse((g, _, v))) = self.ready_g.peek() {
            if self.live(v, g, READY) {
                return Some((f64::from_bits(g), v as usize));
            }
            self.ready_g.pop();
        }
        None
    }

    /// The ready node of least f, ties toward larger g, as `(g, node)`.
    fn best_ready(&mut self) -> Option<(f64, usize)> {
        while let Some(&Reverse((_, not_g, v))) = self.ready_f.peek() {
            if self.live(v, !not_g, READY) {
                return Some((f64::from_bits(!not_g), v as usize));
            }
            self.ready_f.pop();
        }
        None
    }

    fn path_to(&self, mut v: usize) -> Vec<usize> {
        let mut nodes = vec![v];
        while let Some(p) = self.parent_of(v) {
            nodes.push(p);
            v = p;
        }
        nodes.reverse();
        nodes
    }
}

/// Closes ready node `u` of `this` side and relaxes its edges; returns the nodes generated.
#[allow(clippy::too_many_arguments)]
#[inline]
fn expand<D, G, H, T>(
    graph: &G,
    this: &mut Side,
    other: &Side,
    u: usize,
    h: &H,
    c: f64,
    best: &mut Meeting,
    trace: &mut T,
) -> usize
where
    D: Direction,
    G: ReverseGraph + ?Sized,
    H: NodeHeuristic + ?Sized,
    T: Trace,
{
    debug_assert_eq!(this.status(u), READY);
    this.set_status(u, CLOSED);
    this.open -= 1;
    D::report(trace, u);
    let gu = this.g[u];
    let mut generated = 0;
    D::each_edge(graph, u, |v, cost| {
        // Closed nodes hold optimal g (see the docs of `nbs`): never reopened.
        if this.status(v) == CLOSED {
            return;
        }
        let gv = gu + cost;
        if gv < this.g_of(v) {
            this.offer(v, gv, h.estimate(v), Some(u), c);
            generated += 1;
            trace.generated(v);
            let through = gv + other.g_of(v);
            if through < best.cost {
                *best = Meeting { cost: through, node: v };
            }
        }
    });
    generated
}

thread_local! {
    /// The state [`crate::search_grid2`] and [`crate::search_grid3`] run NBS with on this thread.
    static STATE: std::cell::RefCell<NbsState> = std::cell::RefCell::default();
}

/// [`nbs`] on this thread's reused [`NbsState`] (the one-call grid entry points keep only a
/// [`crate::SearchState`]).
pub(crate) fn search_cached<G, HF, HB, T>(
    graph: &G,
    start: usize,
    goals: &[usize],
    to_goal: &HF,
    to_start: &HB,
    trace: &mut T,
) -> (Option<NodePath>, SearchStats)
where
    G: ReverseGraph + ?Sized,
    HF: NodeHeuristic + ?Sized,
    HB: NodeHeuristic + ?Sized,
    T: Trace,
{
    STATE.with_borrow_mut(|state| nbs(graph, start, goals, to_goal, to_start, state, trace))
}
