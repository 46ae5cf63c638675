//! The queue of [`super::GridDStarLite`] and [`super::GridLpaStar`] (see `grid_incremental`):
//! a radix heap on `k1` with lazy deletion, the current `k1`'s ties in a binary heap on
//! `(k2, node)`, popping in exactly `(k1, k2, node)` order.
//!
//! ```text
//! stamp   one u32 per node: odd = queued, by the one entry that carries this stamp; even =
//!         not queued (so a new queue is zeroed memory, mapped lazily). Setting a key pushes
//!         a new entry with a new stamp, removing bumps the stamp: older entries are stale
//!         and dropped when met (no decrease-key, no positions to keep up to date)
//! floor   `last`, a lower bound of every held k1 (the least k1 refilled)
//! level   the entries with k1 = last as !(k2, node, stamp) in a u128, the largest first:
//!         those a refill brought in a vector sorted once (popped from its end), those
//!         pushed since in a binary max-heap (`extra`); the top is the larger of the two
//!         tops (sorting the refilled ones costs about half of heapifying them and popping
//!         them one by one through the heap)
//! radix   the entries with k1 > last, by base-256 digits (bytes): in bucket (j, v) where j
//!         is the highest byte in which k1 differs from last and v is k1's byte there
//!         (256 · j + v, 2048 buckets, in k1 order): unordered vectors, O(1) push; a bit map
//!         of the non-empty ones. Refilling from bucket (j, v) leaves every other bucket's
//!         entries where they are (the new last still has byte v at j) and files the
//!         bucket's own at bytes below j: an entry moves at most 8 times, not 64 (the
//!         binary radix heap's 1 to 2 bits per move on D* Lite's keys were most of the
//!         refills' instructions)
//! below   entries pushed with k1 < last (D* Lite's re-keyed nodes near the robot between
//!         two repairs, and the repair's wave from them until it passes `last`) in a binary
//!         heap on (k1, k2, node): they pop first. (Lowering `last` to them instead re-filed
//!         the open frontier near the floor at every replan: 1–10% more instructions.)
//! top     the level's top when live (stale ones are popped); else the least non-empty
//!         bucket holds the least k1s: `last` becomes the least live one, its entries go to
//!         the level (sorted at once), the rest to lower buckets, stale ones are dropped
//! compact when the entries outnumber twice the queued nodes (plus a slack), the stale ones
//!         are dropped everywhere: memory stays O(queued), and no stale entry lives long
//!         enough for its node's stamp to wrap around to its own
//! ```
//! Against the radix heap over an indexed 4-ary heap it replaces (same pop order): a key
//! change is one push instead of a removal from a bucket vector or the heap (with the
//! positions of the entries moved) plus an insertion.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A queue entry: the node's key `(k1, k2)`, the node, and the stamp it was queued with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Entry {
    pub(crate) k1: u64,
    pub(crate) k2: u64,
    pub(crate) node: u32,
    stamp: u32,
}

/// A level entry (the current `k1`'s): `!(k2, node, stamp)` as one `u128`, so the largest
/// (popped first by the max-heap) is the least `(k2, node)`.
#[inline(always)]
fn tie(e: &Entry) -> u128 {
    !(u128::from(e.k2) << 64 | u128::from(e.node) << 32 | u128::from(e.stamp))
}

/// Bits per digit of the radix buckets.
const DIGIT: u32 = 8;
/// Values of a digit.
const VALUES: usize = 1 << DIGIT;
/// Buckets: 8 digits of 256 values.
const BUCKETS: usize = 64 / DIGIT as usize * VALUES;
/// Words of the non-empty buckets' bit map.
const WORDS: usize = BUCKETS / 64;

/// Stale entries tolerated beyond twice the queued nodes before a compaction.
const SLACK: usize = 4096;

/// The queue over nodes `0..n`.
#[derive(Debug, Clone)]
pub(crate) struct LazyRadix {
    stamp: Vec<u32>,
    /// Queued nodes (live entries).
    live: usize,
    /// Entries held (live and stale), in the level, the buckets and `below`.
    held: usize,
    /// Pushes since the last compaction (bounded below 2³¹, so stamps cannot wrap around
    /// to a stale entry's).
    pushes: usize,
    /// The floor: every held entry's `k1` is at least this (`below`'s excepted).
    last: u64,
    /// The entries with `k1 = last`, by [`tie`].
    level: Vec<u128>,
    /// The entries with `k1 = last` pushed since the last refill, by [`tie`].
    extra: BinaryHeap<u128>,
    buckets: Vec<Vec<Entry>>,
    /// Bit `b % 64` of word `b / 64` set when bucket `b` may be non-empty.
    nonempty: [u64; WORDS],
    /// Entries pushed with `k1 < last`, by `(k1, k2, node)`.
    below: BinaryHeap<Reverse<(u64, u64, u32, u32)>>,
    scratch: Vec<Entry>,
}

impl Default for LazyRadix {
    fn default() -> Self {
        LazyRadix::new(0)
    }
}

impl LazyRadix {
    /// An empty queue over nodes `0..n` (zeroed memory: mapped as it is used).
    pub(crate) fn new(n: usize) -> Self {
        LazyRadix {
            stamp: vec![0; n],
            live: 0,
            held: 0,
            pushes: 0,
            last: 0,
            level: Vec::new(),
            extra: BinaryHeap::new(),
            buckets: vec![Vec::new(); BUCKETS],
            nonempty: [0; WORDS],
            below: BinaryHeap::new(),
            scratch: Vec::new(),
        }
    }

    /// Queued nodes.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.live
    }

    /// `true` when `node` is queued.
    #[inline(always)]
    pub(crate) fn contains(&self, node: usize) -> bool {
        self.stamp[node] & 1 == 1
    }

    /// The bucket of `k1 > last` (see the module doc).
    #[inline(always)]
    fn bucket_of(&self, k1: u64) -> usize {
        let j = (63 - (k1 ^ self.last).leading_zeros()) / DIGIT;
        j as usize * VALUES + ((k1 >> (j * DIGIT)) as usize & (VALUES - 1))
    }

    #[inline(always)]
    fn mark(&mut self, b: usize) {
        self.nonempty[b / 64] |= 1 << (b % 64);
    }

    /// The least bucket that may be non-empty, its bit cleared.
    #[inline(always)]
    fn take_least(&mut self) -> Option<usize> {
        let w = self.nonempty.iter().position(|&w| w != 0)?;
        let b = self.nonempty[w].trailing_zeros() as usize;
        self.nonempty[w] &= self.nonempty[w] - 1;
        Some(w * 64 + b)
    }

    /// Files `e` (`k1 ≥ last`) in the level or its bucket.
    #[inline(always)]
    fn file(&mut self, e: Entry) {
        if e.k1 == self.last {
            self.extra.push(tie(&e));
        } else {
            let b = self.bucket_of(e.k1);
            self.buckets[b].push(e);
            self.mark(b);
        }
    }

    /// Queues `node` with key `(k1, k2)`, or changes its key (inlined: the repair's hot
    /// loop calls it for every lowered rhs).
    #[inline(always)]
    pub(crate) fn set(&mut self, node: usize, k1: u64, k2: u64) {
        let s = self.stamp[node];
        // Odd after: +2 from a queued (odd) stamp, +1 from an unqueued (even) one.
        let stamp = s.wrapping_add(1 + (s & 1));
        self.stamp[node] = stamp;
        self.live += usize::from(s & 1 == 0);
        let e = Entry { k1, k2, node: node as u32, stamp };
        if k1 < self.last {
            self.below.push(Reverse((k1, k2, e.node, stamp)));
        } else {
            self.file(e);
        }
        self.held += 1;
        self.pushes += 1;
        if 2 * self.live + SLACK < self.held || 1 << 31 <= self.pushes {
            self.compact();
        }
    }

    /// Removes `node` when queued.
    #[inline]
    pub(crate) fn remove(&mut self, node: usize) {
        let s = self.stamp[node];
        if s & 1 == 1 {
            self.stamp[node] = s.wrapping_add(1);
            self.live -= 1;
            if 2 * self.live + SLACK < self.held {
                self.compact();
            }
        }
    }

    /// The live entry of least key (drops stale entries and moves entries between buckets,
    /// hence `&mut`).
    #[inline]
    pub(crate) fn top(&mut self) -> Option<Entry> {
        // `below`'s keys are under `last`, so under every other entry's.
        while let Some(&Reverse((k1, k2, node, stamp))) = self.below.peek() {
            if self.stamp[node as usize] == stamp {
                return Some(Entry { k1, k2, node, stamp });
            }
            self.below.pop();
            self.held -= 1;
        }
        loop {
            while let Some((t, sorted)) = self.level_top() {
                let t = !t;
                let (node, stamp) = ((t >> 32) as u32, t as u32);
                if self.stamp[node as usize] == stamp {
                    return Some(Entry { k1: self.last, k2: (t >> 64) as u64, node, stamp });
                }
                self.pop_level(sorted);
                self.held -= 1;
            }
            if !self.refill() {
                return None;
            }
        }
    }

    /// Takes out of the queue the entry [`LazyRadix::top`] just returned, its node left
    /// queued without an entry (its stamp unchanged): the caller then gives it a key with
    /// [`LazyRadix::set`] or removes it, before any `clear` or `rekey`. Only `set` calls
    /// (of other nodes, with keys above it) may come between that `top` and this call: the
    /// entry is still the top of `below` when `below` is non-empty (its top is live), else
    /// the larger of the level's two tops. The repair takes each entry it expands or
    /// re-keys out this way rather than leaving it to be dropped as stale by a later `top`.
    #[inline(always)]
    pub(crate) fn pop_top(&mut self) {
        if self.below.pop().is_none()
            && let Some((_, sorted)) = self.level_top()
        {
            self.pop_level(sorted);
        }
        self.held -= 1;
    }

    /// The level's top tie: the larger of the sorted vector's last and `extra`'s top (never
    /// equal: stamps differ), and whether it is the sorted vector's.
    #[inline(always)]
    fn level_top(&self) -> Option<(u128, bool)> {
        match (self.level.last(), self.extra.peek()) {
            (Some(&a), Some(&b)) => Some((a.max(b), b < a)),
            (Some(&a), None) => Some((a, true)),
            (None, Some(&b)) => Some((b, false)),
            (None, None) => None,
        }
    }

    /// Drops the level's top tie, from the sorted vector or from `extra` (see
    /// [`LazyRadix::level_top`]).
    #[inline(always)]
    fn pop_level(&mut self, sorted: bool) {
        if sorted {
            self.level.pop();
        } else {
            self.extra.pop();
        }
    }

    /// Moves the least live `k1`'s entries into the (empty) level, raising `last` to that
    /// `k1`; `false` when no live entry is left.
    #[cold]
    fn refill(&mut self) -> bool {
        while let Some(b) = self.take_least() {
            let mut v = std::mem::take(&mut self.buckets[b]);
            let before = v.len();
            let stamp = &self.stamp;
            v.retain(|e| stamp[e.node as usize] == e.stamp);
            self.held -= before - v.len();
            if let Some(least) = v.iter().map(|e| e.k1).min() {
                self.last = least;
                let mut level = std::mem::take(&mut self.level);
                for e in v.drain(..) {
                    if e.k1 == least {
                        level.push(tie(&e));
                    } else {
                        // Below `b`: the entry shares b's digits with the new last.
                        let b = self.bucket_of(e.k1);
                        self.buckets[b].push(e);
                        self.mark(b);
                    }
                }
                level.sort_unstable();
                self.level = level;
            }
            // Keep the emptied bucket's allocation.
            self.buckets[b] = v;
            if !self.level.is_empty() {
                return true;
            }
        }
        false
    }

    /// Drops every stale entry.
    #[cold]
    fn compact(&mut self) {
        let stamp = &self.stamp;
        let live = |e: &Entry| stamp[e.node as usize] == e.stamp;
        let tie_live = |&t: &u128| {
            let t = !t;
            stamp[(t >> 32) as u32 as usize] == t as u32
        };
        // `retain` keeps the sorted order.
        self.level.retain(tie_live);
        self.extra.retain(tie_live);
        self.below.retain(|&Reverse((_, _, node, s))| stamp[node as usize] == s);
        for w in 0..WORDS {
            let mut bits = self.nonempty[w];
            while bits != 0 {
                let b = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                self.buckets[b].retain(live);
                if self.buckets[b].is_empty() {
                    self.nonempty[w] &= !(1 << (b % 64));
                }
            }
        }
        // Not `live`: a node taken out by `pop_top` is queued without an entry.
        self.held =
            self.level.len() + self.extra.len() + self.below.len() + self.buckets.iter().map(Vec::len).sum::<usize>();
        self.pushes = 0;
    }

    /// Takes every held entry out, stale ones included.
    fn drain_all(&mut self) -> Vec<Entry> {
        let mut all = std::mem::take(&mut self.scratch);
        let last = self.last;
        all.extend(self.level.drain(..).chain(self.extra.drain()).map(|t| {
            let t = !t;
            Entry { k1: last, k2: (t >> 64) as u64, node: (t >> 32) as u32, stamp: t as u32 }
        }));
        all.extend(self.below.drain().map(|Reverse((k1, k2, node, stamp))| Entry { k1, k2, node, stamp }));
        while let Some(b) = self.take_least() {
            all.append(&mut self.buckets[b]);
        }
        all
    }

    /// Empties the queue.
    pub(crate) fn clear(&mut self) {
        let mut all = self.drain_all();
        for e in all.drain(..) {
            if self.stamp[e.node as usize] == e.stamp {
                self.stamp[e.node as usize] = e.stamp.wrapping_add(1);
            }
        }
        self.scratch = all;
        self.live = 0;
        self.held = 0;
        self.pushes = 0;
        self.last = 0;
    }

    /// Recomputes every queued node's key by `key(node)`.
    pub(crate) fn rekey(&mut self, mut key: impl FnMut(usize) -> (u64, u64)) {
        let mut all = self.drain_all();
        let stamp = &self.stamp;
        all.retain(|e| stamp[e.node as usize] == e.stamp);
        for e in &all {
            self.stamp[e.node as usize] = e.stamp.wrapping_add(1);
        }
        self.live = 0;
        self.held = 0;
        self.pushes = 0;
        self.last = 0;
        for e in &all {
            let (k1, k2) = key(e.node as usize);
            self.set(e.node as usize, k1, k2);
        }
        all.clear();
        self.scratch = all;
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
        TakeTopSet(u64, u64),
        TakeTopRemove,
        Rekey(u64),
        Clear,
    }

    fn op() -> impl Strategy<Value = Op> {
        // Keys near each other (many k1 and k2 ties, many buckets) and far apart (high
        // buckets of both halves).
        let k1 = prop_oneof![0u64..40, any::<u64>()];
        let k2 = prop_oneof![0u64..4, any::<u64>()];
        prop_oneof![
            6 => (0usize..40, k1.clone(), k2.clone()).prop_map(|(n, a, b)| Op::Set(n, a, b)),
            2 => (0usize..40).prop_map(Op::Remove),
            4 => Just(Op::Pop),
            1 => Just(Op::Top),
            2 => (k1, k2).prop_map(|(a, b)| Op::TakeTopSet(a, b)),
            1 => Just(Op::TakeTopRemove),
            1 => (0u64..5).prop_map(Op::Rekey),
            1 => Just(Op::Clear),
        ]
    }

    proptest! {
        /// Against a brute-force map of node → key: the same membership and length after
        /// every operation, and pops in (k1, k2, node) order, whatever the keys do (below
        /// the last popped one included).
        #[test]
        fn matches_a_brute_force_queue(ops in proptest::collection::vec(op(), 1..300)) {
            let mut h = LazyRadix::new(40);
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
                    Op::TakeTopSet(a, b) => {
                        let l = least();
                        let got = h.top().map(|e| (e.k1, e.k2, e.node as usize));
                        prop_assert_eq!(got, l);
                        if let Some((_, _, n)) = l {
                            h.pop_top();
                            prop_assert!(h.contains(n));
                            h.set(n, a, b);
                            want.insert(n, (a, b));
                        }
                    }
                    Op::TakeTopRemove => {
                        let l = least();
                        let got = h.top().map(|e| (e.k1, e.k2, e.node as usize));
                        prop_assert_eq!(got, l);
                        if let Some((_, _, n)) = l {
                            h.pop_top();
                            h.remove(n);
                            want.remove(&n);
                        }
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
                prop_assert!(h.held <= 2 * h.live + SLACK);
                for n in 0..40 {
                    prop_assert_eq!(h.contains(n), want.contains_key(&n));
                }
            }
            let mut rest: Vec<_> = want.iter().map(|(&n, &(a, b))| (a, b, n)).collect();
            rest.sort_unstable();
            let drained: Vec<_> = std::iter::from_fn(|| h.pop().map(|e| (e.k1, e.k2, e.node as usize))).collect();
            prop_assert_eq!(drained, rest);
        }

        /// Compaction keeps the order: many re-keys of few nodes (far more stale entries
        /// than the slack) between pops.
        #[test]
        fn compaction_keeps_the_order(keys in proptest::collection::vec((0usize..8, 0u64..1000, 0u64..3), 1..20)) {
            let mut h = LazyRadix::new(8);
            let mut want: BTreeMap<usize, (u64, u64)> = BTreeMap::new();
            for round in 0..(3 * SLACK) {
                let (n, a, b) = keys[round % keys.len()];
                let k = (a + round as u64 % 7, b);
                h.set(n, k.0, k.1);
                want.insert(n, k);
                prop_assert!(h.held <= 2 * h.live + SLACK);
                if round % 97 == 0 {
                    let l = want.iter().map(|(&n, &(a, b))| (a, b, n)).min();
                    let got = h.pop().map(|e| (e.k1, e.k2, e.node as usize));
                    prop_assert_eq!(got, l);
                    if let Some((_, _, n)) = l {
                        want.remove(&n);
                    }
                }
            }
        }
    }
}
