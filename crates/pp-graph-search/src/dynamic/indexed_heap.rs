//! An indexed 4-ary min-heap with decrease- and increase-key: the queue of
//! [`super::GridDStarLite`] and [`super::GridLpaStar`] (see `grid_incremental`).
//!
//! ```text
//! entry   (k1, k2, node), ordered (k1, k2) as one u128, then node: a total order, so
//!         every valid heap pops the same sequence
//! pos     one u32 per node: its slot in the heap plus one, 0 when not queued (so a new
//!         heap is zeroed memory, mapped lazily); a node is in the heap at most once, with
//!         its current key (no stale entries to pop or to carry)
//! set     insert, or change the key in place and sift up or down; remove swaps the last
//!         entry into the hole and sifts it
//! ```
//! Against lazy deletion (a new entry per key change, stale ones dropped when popped) the
//! heap holds only the queued nodes: on the Dragon Age walks the lazy heap carried many
//! times more entries than were live, and its pops were 40% of the planning time.

/// A node's `pos` when it is not queued.
const NONE: u32 = 0;

/// A heap entry: the node's key `(k1, k2)` and the node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Entry {
    pub(crate) k1: u64,
    pub(crate) k2: u64,
    pub(crate) node: u32,
}

impl Entry {
    /// `true` when `self` pops before `other`.
    #[inline(always)]
    fn before(&self, other: &Entry) -> bool {
        let (a, b) =
            (u128::from(self.k1) << 64 | u128::from(self.k2), u128::from(other.k1) << 64 | u128::from(other.k2));
        a < b || (a == b && self.node < other.node)
    }
}

/// The heap over nodes `0..n`.
#[derive(Debug, Clone, Default)]
pub(crate) struct IndexedHeap {
    v: Vec<Entry>,
    pos: Vec<u32>,
}

impl IndexedHeap {
    /// An empty heap over nodes `0..n`.
    pub(crate) fn new(n: usize) -> Self {
        IndexedHeap { v: Vec::new(), pos: vec![NONE; n] }
    }

    /// Queued nodes.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.v.len()
    }

    /// The key of `node` when queued.
    #[inline(always)]
    pub(crate) fn key(&self, node: usize) -> Option<(u64, u64)> {
        let p = self.pos[node];
        (p != NONE).then(|| {
            let e = &self.v[p as usize - 1];
            (e.k1, e.k2)
        })
    }

    /// The entry of least key.
    #[inline(always)]
    pub(crate) fn top(&self) -> Option<Entry> {
        self.v.first().copied()
    }

    /// Queues `node` with key `(k1, k2)`, or changes its key.
    #[inline]
    pub(crate) fn set(&mut self, node: usize, k1: u64, k2: u64) {
        let e = Entry { k1, k2, node: node as u32 };
        let p = self.pos[node];
        if p == NONE {
            let i = self.v.len();
            self.v.push(e);
            self.sift_up(i, e);
        } else {
            let i = p as usize - 1;
            let old = self.v[i];
            if e.before(&old) {
                self.sift_up(i, e);
            } else {
                self.sift_down(i, e);
            }
        }
    }

    /// Removes `node` when queued.
    #[inline]
    pub(crate) fn remove(&mut self, node: usize) {
        let p = self.pos[node];
        if p == NONE {
            return;
        }
        self.pos[node] = NONE;
        let last = self.v.pop().expect("a queued node is in the heap");
        let i = p as usize - 1;
        if i < self.v.len() {
            if last.before(&self.v[i]) {
                self.sift_up(i, last);
            } else {
                self.sift_down(i, last);
            }
        }
    }

    /// Removes and returns the entry of least key.
    #[cfg(test)]
    pub(crate) fn pop(&mut self) -> Option<Entry> {
        let top = self.top()?;
        self.remove(top.node as usize);
        Some(top)
    }

    /// Empties the heap.
    pub(crate) fn clear(&mut self) {
        for e in &self.v {
            self.pos[e.node as usize] = NONE;
        }
        self.v.clear();
    }

    /// Appends entries in any order; [`IndexedHeap::heapify`] must follow before any other
    /// call. `node` must not be queued.
    #[inline]
    pub(crate) fn push_unordered(&mut self, node: usize, k1: u64, k2: u64) {
        debug_assert_eq!(self.pos[node], NONE);
        self.v.push(Entry { k1, k2, node: node as u32 });
        self.pos[node] = self.v.len() as u32;
    }

    /// Restores the heap order over all entries (Floyd's O(n) construction).
    pub(crate) fn heapify(&mut self) {
        let n = self.v.len();
        if n < 2 {
            return;
        }
        for i in (0..=(n - 2) / 4).rev() {
            let e = self.v[i];
            self.sift_down(i, e);
        }
    }

    /// Puts `e` at hole `i` or above.
    #[inline(always)]
    fn sift_up(&mut self, mut i: usize, e: Entry) {
        while 0 < i {
            let parent = (i - 1) / 4;
            let p = self.v[parent];
            if !e.before(&p) {
                break;
            }
            self.v[i] = p;
            self.pos[p.node as usize] = i as u32 + 1;
            i = parent;
        }
        self.v[i] = e;
        self.pos[e.node as usize] = i as u32 + 1;
    }

    /// Puts `e` at hole `i` or below.
    #[inline(always)]
    fn sift_down(&mut self, mut i: usize, e: Entry) {
        let n = self.v.len();
        loop {
            let first = 4 * i + 1;
            if n <= first {
                break;
            }
            let mut least = first;
            let end = (first + 4).min(n);
            for c in first + 1..end {
                if self.v[c].before(&self.v[least]) {
                    least = c;
                }
            }
            let l = self.v[least];
            if !l.before(&e) {
                break;
            }
            self.v[i] = l;
            self.pos[l.node as usize] = i as u32 + 1;
            i = least;
        }
        self.v[i] = e;
        self.pos[e.node as usize] = i as u32 + 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeMap;

    #[derive(Debug, Clone)]
    enum Op {
        Set(usize, u64, u64),
        Remove(usize),
        Pop,
        Bulk(Vec<(usize, u64, u64)>),
        Clear,
    }

    fn op() -> impl Strategy<Value = Op> {
        // Small key ranges: many ties on k1 and on (k1, k2), broken by node.
        prop_oneof![
            6 => (0usize..40, 0u64..6, 0u64..4).prop_map(|(n, a, b)| Op::Set(n, a, b)),
            2 => (0usize..40).prop_map(Op::Remove),
            4 => Just(Op::Pop),
            1 => proptest::collection::vec((0usize..40, 0u64..6, 0u64..4), 0..12).prop_map(Op::Bulk),
            1 => Just(Op::Clear),
        ]
    }

    proptest! {
        /// Against a brute-force map of node → key: the same membership, keys and length
        /// after every operation, and pops in (k1, k2, node) order.
        #[test]
        fn matches_a_brute_force_queue(ops in proptest::collection::vec(op(), 1..200)) {
            let mut h = IndexedHeap::new(40);
            let mut want: BTreeMap<usize, (u64, u64)> = BTreeMap::new();
            for op in ops {
                match op {
                    Op::Set(n, a, b) => {
                        h.set(n, a, b);
                        want.insert(n, (a, b));
                    }
                    Op::Remove(n) => {
                        h.remove(n);
                        want.remove(&n);
                    }
                    Op::Pop => {
                        let least = want.iter().map(|(&n, &(a, b))| (a, b, n)).min();
                        let got = h.pop().map(|e| (e.k1, e.k2, e.node as usize));
                        prop_assert_eq!(got, least);
                        if let Some((_, _, n)) = least {
                            want.remove(&n);
                        }
                    }
                    Op::Bulk(items) => {
                        for (n, a, b) in items {
                            if let std::collections::btree_map::Entry::Vacant(v) = want.entry(n) {
                                h.push_unordered(n, a, b);
                                v.insert((a, b));
                            }
                        }
                        h.heapify();
                    }
                    Op::Clear => {
                        h.clear();
                        want.clear();
                    }
                }
                prop_assert_eq!(h.len(), want.len());
                for n in 0..40 {
                    prop_assert_eq!(h.key(n), want.get(&n).copied());
                }
                let least = want.iter().map(|(&n, &(a, b))| (a, b, n)).min();
                prop_assert_eq!(h.top().map(|e| (e.k1, e.k2, e.node as usize)), least);
            }
            // Draining pops everything in order.
            let mut rest: Vec<_> = want.iter().map(|(&n, &(a, b))| (a, b, n)).collect();
            rest.sort_unstable();
            let drained: Vec<_> = std::iter::from_fn(|| h.pop().map(|e| (e.k1, e.k2, e.node as usize))).collect();
            prop_assert_eq!(drained, rest);
        }
    }
}
