//! A monotone priority queue for searches whose popped priorities never decrease and whose
//! open priorities span a bounded window (A* with a consistent heuristic or Dijkstra on a grid,
//! with exact integer priorities): Dial's bucket queue (1969) over quantised priorities
//! `q = f >> shift` on a ring, plus a sorted stack for the current quantum.
//!
//! ```text
//! ring       R buckets (a power of two); bucket q mod R holds the entries of quantum q. Every
//!            open priority lies in [f_min, f_min + span], and R quanta cover span, so a
//!            bucket never mixes quanta. A bit map marks the non-empty buckets.
//! entry      one u128, greatest popped first (within a quantum the high bits of f agree):
//!              bits 127..96  !(f mod 2^shift)    smaller f first
//!              bits  95..32  g                   then larger g
//!              bits  31..0   node                then larger node index
//! level      entries of the current quantum, sorted ascending (the top is popped next); a
//!            successor of the popped node usually goes on top in O(1) (same f with a larger
//!            g, or a larger f), else by insertion
//! push       q == current → into the level; else → its bucket, O(1)
//! pop        the level's top; when the level is empty, the next non-empty bucket (found
//!            through the bit map) is swapped in as the level, entries the caller reports
//!            dead (stale duplicates, see `pop_live`) are dropped, and it is sorted once
//! ```
//! Ties on `f` are so broken toward larger `g` exactly (then larger node index), as a binary
//! heap on `(f, −g)` would, and each entry is moved once. With quanta of 1/64 of a step,
//! distinct exact priorities rarely share a quantum, so levels are short (about four entries
//! on the Dragon Age maps).

/// Largest `shift` (the low bits of `f` kept in an entry).
pub(crate) const MAX_SHIFT: u32 = 32;

/// The queue of `(f, g, node)` entries; `g < 2⁶⁴`, `node < 2³²`.
#[derive(Debug, Clone, Default)]
pub(crate) struct BucketQueue {
    /// The ring: `buckets[q & mask]`.
    buckets: Vec<Vec<u128>>,
    /// Bit `i % 64` of word `i / 64` set when `buckets[i]` is not empty.
    nonempty: Vec<u64>,
    /// Entries of the current quantum, sorted ascending: the last is popped next.
    level: Vec<u128>,
    /// The current quantum.
    current: u64,
    /// Priority bits dropped to form the quantum (≤ [`MAX_SHIFT`]).
    shift: u32,
    /// `R − 1`.
    mask: u64,
}

impl BucketQueue {
    /// Empties the queue for priorities grouped into quanta of `2^shift` (`shift` is capped
    /// at [`MAX_SHIFT`]), whose open values span at most `span` above the least (a ring of
    /// `⌈span / 2^shift⌉ + 2` buckets, rounded up to a power of two, at least 64). `start` is
    /// a lower bound of every priority to come (the first one pushed).
    pub(crate) fn clear(&mut self, shift: u32, span: u64, start: u64) {
        let shift = shift.min(MAX_SHIFT);
        let ring = ((span >> shift) + 2).next_power_of_two().max(64) as usize;
        for (w, word) in self.nonempty.iter_mut().enumerate() {
            while *word != 0 {
                self.buckets[w * 64 + word.trailing_zeros() as usize].clear();
                *word &= *word - 1;
            }
        }
        if self.buckets.len() != ring {
            self.buckets.resize_with(ring, Vec::new);
            self.nonempty = vec![0; ring / 64];
        }
        self.level.clear();
        self.current = start >> shift;
        self.shift = shift;
        self.mask = ring as u64 - 1;
    }

    /// Bytes of heap memory held.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.buckets.iter().map(|b| b.capacity() * 16).sum::<usize>()
            + self.buckets.capacity() * size_of::<Vec<u128>>()
            + self.nonempty.capacity() * 8
            + self.level.capacity() * 16
    }

    /// Inserts `node` with priority `f` reached at cost `g`.
    ///
    /// Contract: `f` is at least the priority of the last popped entry (monotone) and at
    /// most the least open priority plus the span given to [`BucketQueue::clear`]; debug
    /// builds assert both.
    #[inline(always)]
    pub(crate) fn push(&mut self, f: u64, g: u64, node: u32) {
        let q = f >> self.shift;
        debug_assert!(self.current <= q, "priority {f} below the current quantum {}", self.current);
        debug_assert!(q - self.current <= self.mask, "priority {f} beyond the ring");
        let low = !(f & ((1u64 << self.shift) - 1)) as u32;
        let e = u128::from(low) << 96 | u128::from(g) << 32 | u128::from(node);
        if q <= self.current {
            let mut i = self.level.len();
            self.level.push(e);
            while 0 < i && e < self.level[i - 1] {
                self.level[i] = self.level[i - 1];
                i -= 1;
            }
            self.level[i] = e;
        } else {
            let b = (q & self.mask) as usize;
            let bucket = &mut self.buckets[b];
            // A bucket's bit is set exactly while it holds entries: only its first entry sets
            // it (a predicted branch and a length already loaded for the push, against a
            // read-modify-write of the bit map on every push: about 1.04x on every family).
            if bucket.is_empty() {
                self.nonempty[b / 64] |= 1 << (b % 64);
            }
            bucket.push(e);
        }
    }

    /// [`BucketQueue::pop_live`] keeping every entry (the tests' plain queue).
    #[cfg(test)]
    pub(crate) fn pop(&mut self) -> Option<(u32, u64)> {
        self.pop_live(|_| true)
    }

    /// Removes the entry of least priority (largest `g` among equal priorities) and returns
    /// its node and `g`; `None` when empty. Entries for which `live(node)` is false when
    /// their quantum becomes current are dropped before it is sorted (stale duplicates: fewer
    /// to sort and pop). Entries that go stale later, and entries pushed into the current
    /// quantum, are still returned: the caller checks what it pops as before.
    #[inline(always)]
    pub(crate) fn pop_live(&mut self, live: impl Fn(u32) -> bool) -> Option<(u32, u64)> {
        while self.level.is_empty() {
            self.next_level(&live)?;
        }
        self.level.pop().map(|e| (e as u32, (e >> 32) as u64))
    }

    /// Swaps the next non-empty bucket (cyclically after the current quantum) in as the level,
    /// keeping its `live` entries. Inlined into the search loop: with `inline(never)` the
    /// search ran 6% more instructions (cachegrind, dao every 200th row).
    #[inline(always)]
    fn next_level(&mut self, live: &impl Fn(u32) -> bool) -> Option<()> {
        let words = self.nonempty.len();
        let from = ((self.current + 1) & self.mask) as usize;
        // Scan the bit map from `from`, wrapping once.
        let mut w = from / 64;
        let mut word = self.nonempty[w] & (!0u64 << (from % 64));
        let mut scanned = 0;
        while word == 0 {
            scanned += 1;
            if words < scanned {
                return None;
            }
            w = (w + 1) % words;
            word = self.nonempty[w];
        }
        let b = w * 64 + word.trailing_zeros() as usize;
        self.nonempty[w] &= !(1 << (b % 64));
        // Every held quantum lies in (current, current + R): the bucket's is the first one
        // congruent to b.
        self.current += (b as u64).wrapping_sub(self.current) & self.mask;
        // The level is empty: swap the bucket's vector in, no copy.
        std::mem::swap(&mut self.level, &mut self.buckets[b]);
        let level = self.level.as_mut_slice();
        if level.len() <= 8 {
            // Most levels hold a few entries: one pass keeps the live ones and insertion-sorts
            // them (a dead entry is written past the kept ones and not moved), which beats a
            // call up to about 8 (measured against 4, 6, 16 and 32 by instruction counts on
            // the Dragon Age maps).
            let mut kept = 0;
            for i in 0..level.len() {
                let e = level[i];
                let alive = live(e as u32);
                let mut j = kept;
                while alive && 0 < j && e < level[j - 1] {
                    level[j] = level[j - 1];
                    j -= 1;
                }
                level[j] = e;
                kept += usize::from(alive);
            }
            self.level.truncate(kept);
        } else {
            // Compact the live entries to the front without a branch on each, then sort.
            let mut kept = 0;
            for i in 0..level.len() {
                let e = level[i];
                level[kept] = e;
                kept += usize::from(live(e as u32));
            }
            self.level.truncate(kept);
            self.level.sort_unstable();
        }
        Some(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pops in (f ascending, g descending, node descending) order against a sort, for
    /// monotone pushes interleaved with pops.
    #[test]
    fn pops_in_priority_order_against_a_sort() {
        let mut q = BucketQueue::default();
        let mut rng = 12345u64;
        let mut next = || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            rng
        };
        for round in 0..40 {
            let base = if round % 2 == 1 { 1u64 << 50 } else { 0 };
            q.clear(round % 8, 64, base);
            let mut held: Vec<(u64, u64, u32)> = Vec::new();
            let mut popped = Vec::new();
            let mut node = 0u32;
            let mut last_f = base;
            for round in 0..3000 {
                if round % 3 != 2 || held.is_empty() {
                    let f = last_f + next() % 50;
                    let gv = next() % 1000;
                    q.push(f, gv, node);
                    held.push((f, gv, node));
                    node += 1;
                } else {
                    let (n, _) = q.pop().unwrap();
                    held.sort_by_key(|&(f, g, n)| (f, std::cmp::Reverse(g), std::cmp::Reverse(n)));
                    let want = held.remove(0);
                    assert_eq!(n, want.2, "popped {n}, expected {want:?}");
                    last_f = want.0;
                    popped.push(n);
                }
            }
            held.sort_by_key(|&(f, g, n)| (f, std::cmp::Reverse(g), std::cmp::Reverse(n)));
            for want in held {
                assert_eq!(q.pop(), Some((want.2, want.1)));
            }
            assert_eq!(q.pop(), None);
        }
    }

    /// Big levels (sorted by `sort_unstable`, not by insertion), in random and in nearly
    /// sorted order, come out by larger g first.
    #[test]
    fn big_levels_pop_by_larger_g() {
        let mut q = BucketQueue::default();
        for nearly_sorted in [false, true] {
            q.clear(4, 1 << 10, 0);
            let gs: Vec<u64> =
                (0..2000u64).map(|i| if nearly_sorted { i * 10 + (i % 3) * 17 } else { (i * 7919) % 2003 }).collect();
            for (node, &g) in gs.iter().enumerate() {
                q.push(100, g, node as u32);
            }
            let mut want: Vec<(u64, u32)> = gs.iter().enumerate().map(|(n, &g)| (g, n as u32)).collect();
            want.sort_unstable_by(|a, b| b.cmp(a));
            for (g, node) in want {
                assert_eq!(q.pop(), Some((node, g)));
            }
            assert_eq!(q.pop(), None);
        }
    }

    /// `pop_live` drops the entries reported dead when their quantum becomes current, keeps
    /// the order of the rest, and skips quanta left empty by the filter: for small levels
    /// (filtered while insertion-sorted) and big ones (compacted, then sorted).
    #[test]
    fn pop_live_drops_dead_entries_in_order() {
        for per_quantum in [2u32, 5, 8, 9, 16] {
            let mut q = BucketQueue::default();
            q.clear(4, 1 << 12, 0);
            let mut want = Vec::new();
            for node in 0..37 * per_quantum {
                // Nothing in the current quantum 0 (f < 16), whose entries go straight to the
                // level. Each quantum gets `per_quantum` entries, in no order of g.
                let (f, g) = (16 + u64::from(node % 37) * 40, u64::from((node * 7) % 11));
                q.push(f, g, node);
                // Quantum 1 holds nodes with node % 37 == 0: all of them dead.
                if !node.is_multiple_of(3) && !node.is_multiple_of(37) {
                    want.push((f, g, node));
                }
            }
            want.sort_by_key(|&(f, g, n)| (f, std::cmp::Reverse(g), std::cmp::Reverse(n)));
            let live = |n: u32| !n.is_multiple_of(3) && !n.is_multiple_of(37);
            let got: Vec<u32> = std::iter::from_fn(|| q.pop_live(live).map(|(n, _)| n)).collect();
            assert_eq!(got, want.iter().map(|w| w.2).collect::<Vec<_>>(), "{per_quantum} per quantum");
        }
    }

    #[test]
    fn empty_and_clear() {
        let mut q = BucketQueue::default();
        q.clear(38, 1 << 41, 0);
        assert_eq!(q.pop(), None);
        q.push(5, 1, 1);
        q.push(1 << 40, 1, 2);
        q.clear(38, 1 << 41, 3);
        assert_eq!(q.pop(), None);
        q.push(3, 0, 7);
        q.push(3, 2, 8);
        // Equal priority: larger g first.
        assert_eq!(q.pop(), Some((8, 2)));
        assert_eq!(q.pop(), Some((7, 0)));
    }
}
