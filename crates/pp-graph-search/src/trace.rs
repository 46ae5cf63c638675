//! Observers of a search, for animation and debugging.
//!
//! Searches are generic over `T: Trace`, so with [`NoTrace`] every call is an empty inline
//! function and the hot loop pays nothing.

/// Receives the events of a search in order. Every method defaults to doing nothing.
///
/// ```
/// use pp_graph_search::Trace;
/// struct Count(usize);
/// impl Trace for Count {
///     fn expanded(&mut self, _node: usize) { self.0 += 1; }
/// }
/// let mut c = Count(0);
/// c.expanded(3);
/// c.generated(4);
/// assert_eq!(c.0, 1);
/// ```
pub trait Trace {
    /// A node was expanded (taken from the open list of a forward search).
    #[inline]
    fn expanded(&mut self, node: usize) {
        let _ = node;
    }

    /// A node was expanded by the backward half of a bidirectional search. Defaults to
    /// [`Trace::expanded`].
    #[inline]
    fn expanded_backward(&mut self, node: usize) {
        self.expanded(node);
    }

    /// A node was generated (inserted into the open list, or re-inserted with a lower cost).
    #[inline]
    fn generated(&mut self, node: usize) {
        let _ = node;
    }
}

/// The observer that records nothing (zero cost).
///
/// ```
/// use pp_graph_search::{NoTrace, Trace};
/// let mut t = NoTrace;
/// t.expanded(1);
/// assert_eq!(std::mem::size_of::<NoTrace>(), 0);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoTrace;

impl Trace for NoTrace {}

/// Records every expansion (and generation) in order, for animation.
///
/// Backward expansions of a bidirectional search go to `expanded` too (so its length equals
/// [`crate::SearchStats::expanded`]) and are also listed in `expanded_backward`.
///
/// ```
/// use pp_graph_search::{RecordTrace, Trace};
/// let mut t = RecordTrace::default();
/// t.expanded(5);
/// t.expanded_backward(7);
/// t.generated(6);
/// assert_eq!(t.expanded, vec![5, 7]);
/// assert_eq!(t.expanded_backward, vec![7]);
/// assert_eq!(t.generated, vec![6]);
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RecordTrace {
    /// Expanded nodes in the order of expansion (both directions).
    pub expanded: Vec<usize>,
    /// The subset of `expanded` done by a backward search, in order.
    pub expanded_backward: Vec<usize>,
    /// Generated nodes in order (with repeats when a node is re-inserted).
    pub generated: Vec<usize>,
}

impl Trace for RecordTrace {
    fn expanded(&mut self, node: usize) {
        self.expanded.push(node);
    }

    fn expanded_backward(&mut self, node: usize) {
        self.expanded.push(node);
        self.expanded_backward.push(node);
    }

    fn generated(&mut self, node: usize) {
        self.generated.push(node);
    }
}

impl<T: Trace + ?Sized> Trace for &mut T {
    #[inline]
    fn expanded(&mut self, node: usize) {
        (**self).expanded(node);
    }

    #[inline]
    fn expanded_backward(&mut self, node: usize) {
        (**self).expanded_backward(node);
    }

    #[inline]
    fn generated(&mut self, node: usize) {
        (**self).generated(node);
    }
}
