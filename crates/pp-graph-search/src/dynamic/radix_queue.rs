//! The queue of [`super::GridDStarLite`] and [`super::GridLpaStar`] (see `grid_incremental`):
//! a radix heap on `k1` over an indexed heap for the least `k1`s, with decrease- and
//! increase-key, popping in exactly the indexed heap's `(k1, k2, node)` order.
//!
//! ```text
//! floor   `last`, the least k1 popped so far (only grows, but see below)
//! low     an IndexedHeap of every queued node with k1 ≤ last, in (k1, k2, node) order:
//!         the ties of the current k1, and the keys set below `last` between two repairs
//!         (D* Lite's re-keyed nodes near the robot; LPA*'s changed edges)
//! radix   every queued node with k1 > last, in bucket b = 64 − lzcnt(k1 ⊕ last) (1..=64):
//!         unordered vectors, O(1) insert and (swap-)remove; a bit map of the non-empty ones
//! top     low's top; when low is empty, the least non-empty bucket holds the least k1:
//!         `last` becomes it, that k1's entries go to low, the rest to lower buckets
//!         (each entry moves down at most 64 times in all)
//! ```
//! Within one repair LPA*'s and D* Lite's popped keys never decrease and every key set is
//! at least the last popped one (Koenig et al.'s monotonicity, with the lazily re-keyed
//! lower bounds popped as they are), so `low` holds little more than one `k1`'s ties and
//! most queue operations are a vector push or swap-remove. Keys below `last` are allowed
//! at any time (they go to `low`): the order is exact whatever the keys do.

use super::indexed_heap::{Entry, IndexedHeap};

/// A node's `rpos` when it is not in a bucket.
const NONE: u32 = 0;

/// Buckets 1..=64 (index 0 unused).
const BUCKETS: usize = 65;

/// The queue over nodes `0..n`.
#[derive(Debug, Clone)]
pub(crate) struct RadixQueue {
    low: IndexedHeap,
    buckets: Vec<Vec<Entry>>,
    /// Bit `b − 1` set when bucket `b` is not empty.
    nonempty: u64,
    /// Per node: its slot in its bucket plus one, 0 when not in a bucket.
    rpos: Vec<u32>,
    /// Per node: its bucket (valid when `rpos` is not 0).
    rbucket: Vec<u8>,
    last: u64,
    in_buckets: usize,
}

impl Default for RadixQueue {
    fn default() -> Self {
        RadixQueue::new(0)
    }
}

impl RadixQueue {
    /// An empty queue over nodes `0..n` (zeroed memory: mapped as it is used).
    pub(crate) fn new(n: usize) -> Self {
        RadixQueue {
            low: IndexedHeap::new(n),
            buckets: vec![Vec::new(); BUCKETS],
            nonempty: 0,
            rpos: vec![NONE; n],
            rbucket: vec![0; n],
            last: 0,
            in_buckets: 0,
        }
    }

    /// Queued nodes.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.low.len() + self.in_buckets
    }

    /// The key of `node` when queued.
    #[inline(always)]
    pub(crate) fn key(&self, node: usize) -> Option<(u64, u64)> {
        let p = self.rpos[node];
        if p != NONE {
            let e = &self.buckets[usize::from(self.rbucket[node])][p as usize - 1];
            return Some((e.k1, e.k2));
        }
        self.low.key(node)
    }

    #[inline(always)]
    fn bucket_of(&self, k1: u64) -> usize {
        64 - (k1 ^ self.last).leading_zeros() as usize
    }

    /// Appends `e` (k1 > last) to its bucket.
    #[inline(always)]
    fn bucket_push(&mut self, e: Entry) {
        let b = self.bucket_of(e.k1);
        let v = &mut self.buckets[b];
        v.push(e);
        self.rpos[e.node as usize] = v.len() as u32;
        self.rbucket[e.node as usize] = b as u8;
        self.nonempty |= 1 << (b - 1);
        self.in_buckets += 1;
    }

    /// Takes `node` out of its bucket when it is in one; `true` when it was.
    #[inline(always)]
    fn bucket_remove(&mut self, node: usize) -> bool {
        let p = self.rpos[node];
        if p == NONE {
            return false;
        }
        self.rpos[node] = NONE;
        let b = usize::from(self.rbucket[node]);
        let v = &mut self.buckets[b];
        let i = p as usize - 1;
        v.swap_remove(i);
        if i < v.len() {
            self.rpos[v[i].node as usize] = p;
        } else if v.is_empty() {
            self.nonempty &= !(1 << (b - 1));
        }
        self.in_buckets -= 1;
        true
    }

    /// Queues `node` with key `(k1, k2)`, or changes its key.
    #[inline]
    pub(crate) fn set(&mut self, node: usize, k1: u64, k2: u64) {
        if k1 <= self.last {
            self.bucket_remove(node);
            self.low.set(node, k1, k2);
        } else {
            if !self.bucket_remove(node) {
                self.low.remove(node);
            }
            self.bucket_push(Entry { k1, k2, node: node as u32 });
        }
    }

    /// Removes `node` when queued.
    #[inline]
    pub(crate) fn remove(&mut self, node: usize) {
        if !self.bucket_remove(node) {
            self.low.remove(node);
        }
    }

    /// The entry of least key (moves entries between buckets, hence `&mut`).
    #[inline]
    pub(crate) fn top(&mut self) -> Option<Entry> {
        if self.low.len() == 0 {
            self.refill();
        }
        self.low.top()
    }

    /// Moves the least `k1`'s entries into `low` (empty), raising `last` to that `k1`.
    #[cold]
    fn refill(&mut self) {
        if self.nonempty == 0 {
            return;
        }
        let b = self.nonempty.trailing_zeros() as usize + 1;
        let mut v = std::mem::take(&mut self.buckets[b]);
        self.nonempty &= !(1 << (b - 1));
        self.in_buckets -= v.len();
        self.last = v.iter().map(|e| e.k1).min().expect("a non-empty bucket");
        for e in v.drain(..) {
            self.rpos[e.node as usize] = NONE;
            if e.k1 == self.last {
                self.low.push_unordered(e.node as usize, e.k1, e.k2);
            } else {
                self.bucket_push(e);
            }
        }
        self.low.heapify();
        // Keep the emptied bucket's allocation.
        self.buckets[b] = v;
    }

    /// Empties the queue.
    pub(crate) fn clear(&mut self) {
        self.low.clear();
        while self.nonempty != 0 {
            let b = self.nonempty.trailing_zeros() as usize + 1;
            self.nonempty &= self.nonempty - 1;
            for e in self.buckets[b].drain(..) {
                self.rpos[e.node as usize] = NONE;
            }
        }
        self.in_buckets = 0;
        self.last = 0;
    }

    /// Recomputes every queued node's key by `key(node)`.
    pub(crate) fn rekey(&mut self, mut key: impl FnMut(usize) -> (u64, u64)) {
        let mut all = Vec::with_capacity(self.len());
        while let Some(e) = self.top() {
            self.remove(e.node as usize);
            all.push(e.node as usize);
        }
        self.clear();
        for u in all {
            let (k1, k2) = key(u);
            self.set(u, k1, k2);
        }
    }

    /// Removes and returns the entry of least key.
    #[cfg(test)]
    pub(crate) fn pop(&mut self) -> Option<Entry> {
        let top = self.top()?;
        self.remove(top.node as usize);
        Some(top)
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
        Top,
        Rekey(u64),
        Clear,
    }

    fn op() -> impl Strategy<Value = Op> {
        // Keys near each other (many k1 ties, many buckets) and far apart (high buckets).
        let k1 = prop_oneof![0u64..40, any::<u64>()];
        prop_oneof![
            6 => (0usize..40, k1, 0u64..4).prop_map(|(n, a, b)| Op::Set(n, a, b)),
            2 => (0usize..40).prop_map(Op::Remove),
            4 => Just(Op::Pop),
            1 => Just(Op::Top),
            1 => (0u64..5).prop_map(Op::Rekey),
            1 => Just(Op::Clear),
        ]
    }

    proptest! {
        /// Against a brute-force map of node → key: the same membership, keys and length
        /// after every operation, and pops in (k1, k2, node) order, whatever the keys do
        /// (below the last popped one included).
        #[test]
        fn matches_a_brute_force_queue(ops in proptest::collection::vec(op(), 1..300)) {
            let mut h = RadixQueue::new(40);
            let mut want: BTreeMap<usize, (u64, u64)> = BTreeMap::new();
            for op in ops {
                let least = || want.iter().map(|(&n, &(a, b))| (a, b, n)).min();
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
                        let l = least();
                        let got = h.pop().map(|e| (e.k1, e.k2, e.node as usize));
                        prop_assert_eq!(got, l);
                        if let Some((_, _, n)) = l {
                            want.remove(&n);
                        }
                    }
                    Op::Top => {
                        let l = least();
                        prop_assert_eq!(h.top().map(|e| (e.k1, e.k2, e.node as usize)), l);
                    }
                    Op::Rekey(m) => {
                        let f = |n: usize| ((n as u64 * 7) % (m + 1), n as u64 % 3);
                        h.rekey(f);
                        for (&n, k) in &mut want {
                            *k = f(n);
                        }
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
            }
            let mut rest: Vec<_> = want.iter().map(|(&n, &(a, b))| (a, b, n)).collect();
            rest.sort_unstable();
            let drained: Vec<_> = std::iter::from_fn(|| h.pop().map(|e| (e.k1, e.k2, e.node as usize))).collect();
            prop_assert_eq!(drained, rest);
        }
    }
}
