//! The queue of [`super::GridDStarLite`] and [`super::GridLpaStar`] (see `grid_incremental`):
//! a bucket window over quantised `k1` in front of a radix heap on `k1`, with lazy deletion,
//! popping in exactly `(k1, k2, node)` order.
//!
//! ```text
//! stamp   one u32 per node: odd = queued, by the one entry that carries this stamp; even =
//!         not queued (so a new queue is zeroed memory, mapped lazily). Setting a key pushes
//!         a new entry with a new stamp, removing bumps the stamp: older entries are stale
//!         and dropped when met (no decrease-key, no positions to keep up to date)
//! window  Dial's bucket queue over quanta q = k1 >> shift: R buckets (a power of two, a
//!         multiple of 64) for the quanta base, base + 1, …, base + R − 1, fixed when the
//!         window is (re)filled; bucket i holds the entries of quantum base + i, unordered
//!         (O(1) push), as slots (rank, stamp), rank = (k1's low `shift` bits, k2, node) in
//!         128 bits, two words (24 bytes a slot); a bit map marks the non-empty ones. `cur`
//!         is the current bucket: every entry outside `below` has k1 ≥ floor =
//!         (base + cur) << shift
//! level   the current quantum's entries (k1 in [floor, floor + 2^shift)), `level[head..]`,
//!         sorted ascending, popped from the front (`head` moves up): a bucket becomes the
//!         level in place when the level is empty (its stale entries dropped, then sorted
//!         once: a few by insertion in the same pass, more by the stable sort, which merges
//!         the runs that a repair's pushes, in about the order it pops, make). An entry
//!         pushed into the current quantum goes before the head when it ranks first (D*
//!         Lite's successor at the same k1: the least k2), in place when among the first 8
//!         (those before it move down one)
//! extra   the current quantum's pushes ranking after the level's first 8, in a binary heap
//!         on (rank, stamp); the quantum's top is the lesser of the two tops (thousands of
//!         ties of k1 on orz900d made insertion in place quadratic)
//! far     entries with k1 beyond the window's last quantum, in the radix heap on k1: by
//!         base-256 digits (bytes), in bucket (j, v) where j is the highest byte in which k1
//!         differs from `last` (a lower bound of them) and v is k1's byte there (256 · j + v,
//!         2048 buckets, in k1 order): unordered vectors, O(1) push; a bit map of the
//!         non-empty ones. When the window is empty, `last` becomes the least live far k1
//!         and the window is refilled from there: base = last >> shift, every far entry
//!         within the new window moves into its bucket (the radix buckets below the window's
//!         end, in k1 order, and the first that reaches past it split), the rest stays
//!         (an entry moves at most 8 times within the radix part, then once to the window)
//! below   entries pushed with k1 < floor (D* Lite's re-keyed nodes near the robot between
//!         two repairs, and the repair's wave from them until it passes the floor) in a
//!         binary heap on (k1, k2, node): they pop first
//! top     below's top when live (stale ones are popped); else the quantum's top (the
//!         level's first, or extra's top) when live (stale ones are popped); else the next
//!         non-empty bucket of the window becomes the level (found through the bit map);
//!         else the window is refilled from far. Inlined where `below` and `extra` are
//!         empty and the level's first is live, the rest out of line
//! compact when the entries outnumber twice the queued nodes (plus a slack), the stale ones
//!         are dropped everywhere: memory stays O(queued), and no stale entry lives long
//!         enough for its node's stamp to wrap around to its own. A push or a remove only
//!         counts down the room left (`room`); the entries are counted when it runs out
//! ```
//! Within one repair D* Lite's popped keys rise and a pushed key lands at most a step's cost
//! plus the heuristic's change above the popped one (`grid_incremental` chooses `shift` and
//! `R` so that the window spans many such rises): most entries are pushed into a bucket and
//! popped from a level in O(1), and only the pushes past the window's end, and keys re-keyed
//! far up, go through the radix heap. The window's parameters change no pop: the order is
//! exactly (k1, k2, node) for any `shift` and `R` (the tests use tiny windows).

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

/// Bits per digit of the radix buckets.
const DIGIT: u32 = 8;
/// Values of a digit.
const VALUES: usize = 1 << DIGIT;
/// Buckets: 8 digits of 256 values.
const BUCKETS: usize = 64 / DIGIT as usize * VALUES;
/// Words of the non-empty buckets' bit map.
const WORDS: usize = BUCKETS / 64;

/// Largest `shift` of the window (a level entry's rank keeps `k1`'s low `shift` bits, see
/// [`Slot`]).
pub(crate) const MAX_SHIFT: u32 = 32;

/// An entry of one quantum of `2^shift` (their `k1` differ in the low `shift ≤ 32` bits
/// only), in a window bucket or the level: its rank, (k1's low bits, k2, node) as 128 bits
/// in two words (`hi` = k1's low bits and k2's high half, `lo` = k2's low half and the
/// node), and its stamp: 24 bytes (a `u128` rank, aligned to 16, made it 32).
#[derive(Debug, Clone, Copy)]
struct Slot {
    hi: u64,
    lo: u64,
    stamp: u32,
}

impl Slot {
    /// The rank, (k1's low bits, k2, node), as one number.
    #[inline(always)]
    fn rank(&self) -> u128 {
        u128::from(self.hi) << 64 | u128::from(self.lo)
    }

    /// The node.
    #[inline(always)]
    fn node(&self) -> usize {
        self.lo as u32 as usize
    }
}

/// `e`'s slot in a quantum of `2^shift`.
#[inline(always)]
fn slot(shift: u32, e: &Entry) -> Slot {
    let hi = (e.k1 & ((1u64 << shift) - 1)) << 32 | e.k2 >> 32;
    Slot { hi, lo: e.k2 << 32 | u64::from(e.node), stamp: e.stamp }
}

/// The entry of slot `s` of the quantum at `floor` (the inverse of [`slot`]).
#[inline(always)]
fn unslot(floor: u64, s: Slot) -> Entry {
    Entry { k1: floor | s.hi >> 32, k2: s.hi << 32 | s.lo >> 32, node: s.lo as u32, stamp: s.stamp }
}

/// Keeps the live entries of `v` (by `stamp`) and sorts them by rank, ascending (live
/// entries have distinct ranks): a few in one pass, by insertion, more by `retain` and the
/// stable sort, which finds and merges the runs a repair's pushes make (the unstable sort
/// finds none: 54 M instructions in it on sc1, every 400th row, against 24 M).
#[inline(always)]
fn keep_sorted(v: &mut Vec<Slot>, stamp: &[u32]) {
    if v.len() <= 8 {
        let mut kept = 0;
        for j in 0..v.len() {
            let s = v[j];
            if stamp[s.node()] == s.stamp {
                // `v[..kept]` is sorted, and `kept ≤ j`: the insertion overwrites only
                // entries already read.
                let mut k = kept;
                while 0 < k && s.rank() < v[k - 1].rank() {
                    v[k] = v[k - 1];
                    k -= 1;
                }
                v[k] = s;
                kept += 1;
            }
        }
        v.truncate(kept);
    } else {
        v.retain(|s| stamp[s.node()] == s.stamp);
        v.sort_by_key(Slot::rank);
    }
}

/// Keeps the entries of each bucket whose bit is set in `bits` that `keep` accepts, and
/// clears the bits of the buckets left empty.
fn retain_marked<T>(buckets: &mut [Vec<T>], bits: &mut [u64], keep: impl Fn(&T) -> bool) {
    for (w, word) in bits.iter_mut().enumerate() {
        let mut rest = *word;
        while rest != 0 {
            let i = w * 64 + rest.trailing_zeros() as usize;
            rest &= rest - 1;
            buckets[i].retain(&keep);
            if buckets[i].is_empty() {
                *word &= !(1 << (i % 64));
            }
        }
    }
}

/// Stale entries tolerated beyond twice the queued nodes before a compaction.
const SLACK: usize = 4096;

/// The queue over nodes `0..n`.
#[derive(Debug, Clone)]
pub(crate) struct LazyRadix {
    stamp: Vec<u32>,
    /// Queued nodes (live entries).
    live: usize,
    /// Entries held (live and stale), in the level, the window, the radix buckets and
    /// `below`, at the last count (see [`LazyRadix::held`]).
    held: usize,
    /// Entries dropped since that count.
    dropped: usize,
    /// Removes since that count.
    removes: usize,
    /// Pushes since the last compaction (bounded below 2³¹, so stamps cannot wrap around
    /// to a stale entry's), at the last count.
    pushes: usize,
    /// The countdown to the next count: a push takes one, a remove two (how much each can
    /// raise `held − 2 · live`); below zero, the entries are counted and compacted when
    /// too many, and the countdown starts again from the room left (see
    /// [`LazyRadix::check`]), so a push does one subtraction and one test.
    room: isize,
    /// `room` at the last count.
    room0: isize,
    /// Bits of `k1` below its quantum.
    shift: u32,
    /// The window's first quantum.
    base: u64,
    /// The current bucket (the level's quantum is `base + cur`).
    cur: usize,
    /// `(base + cur) << shift`: every held entry's `k1` is at least this (`below`'s
    /// excepted).
    floor: u64,
    /// The current quantum's largest `k1`: `floor + 2^shift − 1`.
    level_max: u64,
    /// The window's largest `k1` (its last quantum's last value): larger ones go to the
    /// radix buckets.
    window_max: u64,
    /// The current quantum's entries, `level[head..]`, by rank ascending (the first is
    /// popped next: `head` moves up).
    level: Vec<Slot>,
    head: usize,
    /// The current quantum's entries pushed since it was loaded that rank after the
    /// level's first 8, as `Reverse((rank, stamp))`: the least rank first.
    extra: BinaryHeap<Reverse<(u128, u32)>>,
    /// The window: `ring[i]` holds the entries of quantum `base + i`, as slots.
    ring: Vec<Vec<Slot>>,
    /// Bit `i % 64` of word `i / 64` set exactly when `ring[i]` holds entries.
    ring_bits: Vec<u64>,
    /// The radix part's lower bound: every entry in `buckets` has a larger `k1`.
    last: u64,
    buckets: Vec<Vec<Entry>>,
    /// Bit `b % 64` of word `b / 64` set when bucket `b` may be non-empty.
    nonempty: [u64; WORDS],
    /// Entries pushed with `k1 < floor`, by `(k1, k2, node)`.
    below: BinaryHeap<Reverse<(u64, u64, u32, u32)>>,
    scratch: Vec<Entry>,
}

impl Default for LazyRadix {
    fn default() -> Self {
        LazyRadix::new(0)
    }
}

impl LazyRadix {
    /// An empty queue over nodes `0..n` (zeroed memory: mapped as it is used), with a window
    /// of 64 quanta of one (see [`LazyRadix::set_window`]).
    pub(crate) fn new(n: usize) -> Self {
        let mut q = LazyRadix {
            stamp: vec![0; n],
            live: 0,
            held: 0,
            dropped: 0,
            removes: 0,
            pushes: 0,
            room: 0,
            room0: 0,
            shift: 0,
            base: 0,
            cur: 0,
            floor: 0,
            level_max: 0,
            window_max: 0,
            level: Vec::new(),
            head: 0,
            extra: BinaryHeap::new(),
            ring: vec![Vec::new(); 64],
            ring_bits: vec![0; 1],
            last: 0,
            buckets: vec![Vec::new(); BUCKETS],
            nonempty: [0; WORDS],
            below: BinaryHeap::new(),
            scratch: Vec::new(),
        };
        q.reset_window(0);
        q.rearm();
        q
    }

    /// Sets the window to `ring` quanta (a power of two, at least 64) of `2^shift` values of
    /// `k1` each (`shift ≤` [`MAX_SHIFT`]), re-filing the held entries when it changes: the
    /// pop order is the same whatever the window.
    pub(crate) fn set_window(&mut self, shift: u32, ring: usize) {
        assert!(shift <= MAX_SHIFT && ring.is_power_of_two() && 64 <= ring, "bad window {shift}, {ring}");
        if shift == self.shift && ring == self.ring.len() {
            return;
        }
        let mut all = self.drain_all();
        let stamp = &self.stamp;
        all.retain(|e| stamp[e.node as usize] == e.stamp);
        self.shift = shift;
        self.ring.resize_with(ring, Vec::new);
        self.ring_bits = vec![0; ring / 64];
        self.reset_window(0);
        // Entries keep their stamps: a node taken out by `pop_top` stays queued without one.
        self.held = all.len();
        for e in all.drain(..) {
            self.file(e);
        }
        self.scratch = all;
        self.rearm();
    }

    /// Queued nodes.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.live
    }

    /// `true` when `node` is queued.
    #[cfg(test)]
    pub(crate) fn contains(&self, node: usize) -> bool {
        self.stamp[node] & 1 == 1
    }

    /// Places the (empty) window at the quantum of `k1` with that quantum current.
    fn reset_window(&mut self, k1: u64) {
        self.base = k1 >> self.shift;
        self.cur = 0;
        self.floor = self.base << self.shift;
        self.level_max = self.floor | ((1u64 << self.shift) - 1);
        // The window's last quantum, capped at the last one of u64.
        let last_q = self.base.saturating_add(self.ring.len() as u64 - 1).min(u64::MAX >> self.shift);
        self.window_max = last_q << self.shift | ((1u64 << self.shift) - 1);
    }

    /// The radix bucket of `k1 > last` (see the module doc).
    #[inline(always)]
    fn bucket_of(&self, k1: u64) -> usize {
        let j = (63 - (k1 ^ self.last).leading_zeros()) / DIGIT;
        j as usize * VALUES + ((k1 >> (j * DIGIT)) as usize & (VALUES - 1))
    }

    /// The least `k1` radix bucket `b` can hold (given `last`).
    fn bucket_floor(&self, b: usize) -> u64 {
        let (j, v) = ((b / VALUES) as u32, (b % VALUES) as u64);
        let above = (j + 1) * DIGIT;
        let high = if above < 64 { self.last >> above << above } else { 0 };
        high | v << (j * DIGIT)
    }

    #[inline(always)]
    fn mark(&mut self, b: usize) {
        self.nonempty[b / 64] |= 1 << (b % 64);
    }

    /// The least radix bucket that may be non-empty, its bit cleared.
    #[inline(always)]
    fn take_least(&mut self) -> Option<usize> {
        let w = self.nonempty.iter().position(|&w| w != 0)?;
        let b = self.nonempty[w].trailing_zeros() as usize;
        self.nonempty[w] &= self.nonempty[w] - 1;
        Some(w * 64 + b)
    }

    /// Files `e`, above the level, in its window bucket or beyond the window in its radix
    /// bucket.
    #[inline(always)]
    fn file_above(&mut self, e: Entry) {
        if e.k1 <= self.window_max {
            self.ring_push(e);
        } else {
            let b = self.bucket_of(e.k1);
            self.buckets[b].push(e);
            self.mark(b);
        }
    }

    /// Puts `e` (`floor + 2^shift ≤ k1 ≤ window_max`, or any quantum of the window when
    /// the level is empty) in its window bucket.
    #[inline(always)]
    fn ring_push(&mut self, e: Entry) {
        let i = ((e.k1 >> self.shift) - self.base) as usize;
        let s = slot(self.shift, &e);
        let bucket = &mut self.ring[i];
        if bucket.is_empty() {
            self.ring_bits[i / 64] |= 1 << (i % 64);
        }
        bucket.push(s);
    }

    /// Inserts `e` (of the current quantum) in the sorted level: on top in O(1) when it
    /// ranks first (D* Lite's successor at the same `k1`: the largest rhs) and the level
    /// has room before its head, in place when it ranks among the first 8 (the ones before
    /// it moved down into that room, or without room the ones after it moved up when they
    /// are at most 8), else into `extra` (a level of thousands of ties of `k1`, as on
    /// orz900d, made that insertion quadratic).
    #[inline(always)]
    fn level_insert(&mut self, e: Entry) {
        let s = slot(self.shift, &e);
        let (h, n) = (self.head, self.level.len());
        let r = s.rank();
        let mut i = h;
        while i < n && i < h + 8 && self.level[i].rank() < r {
            i += 1;
        }
        if i < n && self.level[i].rank() < r {
            self.extra.push(Reverse((r, s.stamp)));
        } else if 0 < h {
            self.level.copy_within(h..i, h - 1);
            self.level[i - 1] = s;
            self.head = h - 1;
        } else if n - i <= 8 {
            self.level.insert(i, s);
        } else {
            self.extra.push(Reverse((r, s.stamp)));
        }
    }

    /// The entry of level slot `s`.
    #[inline(always)]
    fn entry(&self, s: Slot) -> Entry {
        unslot(self.floor, s)
    }

    /// Files `e` in `below`, the level, the window or the radix buckets, by its `k1`.
    #[inline(always)]
    fn file(&mut self, e: Entry) {
        // Most pushes go to the window.
        if self.level_max < e.k1 {
            self.file_above(e);
        } else if self.floor <= e.k1 {
            self.level_insert(e);
        } else {
            self.below.push(Reverse((e.k1, e.k2, e.node, e.stamp)));
        }
    }

    /// Queues `node` with key `(k1, k2)`, or changes its key (inlined: the repair's hot
    /// loop calls it for every lowered rhs); `true` when `node` was not queued.
    #[inline(always)]
    pub(crate) fn set(&mut self, node: usize, k1: u64, k2: u64) -> bool {
        let s = self.stamp[node];
        // Odd after: +2 from a queued (odd) stamp, +1 from an unqueued (even) one.
        let stamp = s.wrapping_add(1 + (s & 1));
        self.stamp[node] = stamp;
        self.live += usize::from(s & 1 == 0);
        self.file(Entry { k1, k2, node: node as u32, stamp });
        self.room -= 1;
        if self.room < 0 {
            self.check();
        }
        s & 1 == 0
    }

    /// Entries held, live and stale.
    #[inline]
    fn held(&self) -> usize {
        self.held + self.pushed() - self.dropped
    }

    /// Pushes since the last count (the countdown's steps less the removes').
    #[inline]
    fn pushed(&self) -> usize {
        (self.room0 - self.room) as usize - 2 * self.removes
    }

    /// Counts the entries held and the pushes since the last compaction, compacts when
    /// either is too many, and starts the countdown again.
    #[cold]
    #[inline(never)]
    fn check(&mut self) {
        self.pushes += self.pushed();
        self.held = self.held();
        if 2 * self.live + SLACK < self.held || 1 << 31 <= self.pushes {
            self.compact();
        }
        self.rearm();
    }

    /// Starts the countdown from the room left (`held` counted, no drop nor remove since).
    fn rearm(&mut self) {
        self.dropped = 0;
        self.removes = 0;
        let room = (2 * self.live + SLACK).saturating_sub(self.held).min((1 << 31) - 1 - self.pushes);
        self.room = room as isize;
        self.room0 = self.room;
    }

    /// Removes `node` when queued.
    #[inline]
    pub(crate) fn remove(&mut self, node: usize) {
        let s = self.stamp[node];
        if s & 1 == 1 {
            self.stamp[node] = s.wrapping_add(1);
            self.live -= 1;
            self.removes += 1;
            self.room -= 2;
            if self.room < 0 {
                self.check();
            }
        }
    }

    /// The live entry of least key (drops stale entries and moves entries between buckets,
    /// hence `&mut`). Inlined where the level's first is the top (`below` and `extra`
    /// empty, the first live), the rest in [`LazyRadix::top_slow`].
    #[inline(always)]
    pub(crate) fn top(&mut self) -> Option<Entry> {
        if self.below.len() | self.extra.len() == 0
            && let Some(&s) = self.level.get(self.head)
            && self.stamp[s.node()] == s.stamp
        {
            return Some(self.entry(s));
        }
        self.top_slow()
    }

    /// [`LazyRadix::top`] past its first test.
    #[inline(never)]
    fn top_slow(&mut self) -> Option<Entry> {
        // `below`'s keys are under the floor, so under every other entry's.
        while let Some(&Reverse((k1, k2, node, stamp))) = self.below.peek() {
            if self.stamp[node as usize] == stamp {
                return Some(Entry { k1, k2, node, stamp });
            }
            self.below.pop();
            self.dropped += 1;
        }
        loop {
            while let Some((s, in_extra)) = self.level_top() {
                if self.stamp[s.node()] == s.stamp {
                    return Some(self.entry(s));
                }
                self.pop_level(in_extra);
                self.dropped += 1;
            }
            if !self.next_level() {
                return None;
            }
        }
    }

    /// Takes out of the queue the entry [`LazyRadix::top`] just returned, its node left
    /// queued without an entry (its stamp unchanged): the caller then gives it a key with
    /// [`LazyRadix::set`] or removes it, before any `clear` or `rekey`. Only `set` calls
    /// (of other nodes, with keys above it) may come between that `top` and this call: the
    /// entry is still the top of `below` when `below` is non-empty (its top is live), else
    /// the level's first (an entry inserted before it ranks below it). The repair takes each
    /// entry it expands or re-keys out this way rather than leaving it to be dropped as
    /// stale by a later `top`.
    #[inline(always)]
    pub(crate) fn pop_top(&mut self) {
        if !self.below.is_empty() {
            self.below.pop();
        } else if self.extra.is_empty() {
            self.head += 1;
        } else if let Some((_, in_extra)) = self.level_top() {
            self.pop_level(in_extra);
        }
        self.dropped += 1;
    }

    /// The current quantum's least-ranked slot: the level's first or `extra`'s top (never
    /// equal: stamps differ, and so do ranks of live entries), and whether it is `extra`'s.
    #[inline]
    fn level_top(&self) -> Option<(Slot, bool)> {
        let e =
            self.extra.peek().map(|&Reverse((rank, stamp))| Slot { hi: (rank >> 64) as u64, lo: rank as u64, stamp });
        match (self.level.get(self.head), e) {
            (Some(&a), Some(b)) => Some(if b.rank() < a.rank() || (b.rank() == a.rank() && b.stamp < a.stamp) {
                (b, true)
            } else {
                (a, false)
            }),
            (Some(&a), None) => Some((a, false)),
            (None, Some(b)) => Some((b, true)),
            (None, None) => None,
        }
    }

    /// Drops the current quantum's least-ranked slot (see [`LazyRadix::level_top`]).
    #[inline]
    fn pop_level(&mut self, in_extra: bool) {
        if in_extra {
            self.extra.pop();
        } else {
            self.head += 1;
        }
    }

    /// Makes the next non-empty window bucket the (empty) level, or refills the window from
    /// the radix buckets when it is empty; `false` when no entry is left there.
    #[inline]
    fn next_level(&mut self) -> bool {
        let Some(i) = self.next_bucket(self.cur + 1) else { return self.refill() };
        self.load(i);
        true
    }

    /// The first non-empty window bucket at `from` or after.
    #[inline(always)]
    fn next_bucket(&self, from: usize) -> Option<usize> {
        let mut w = from / 64;
        let mut word = *self.ring_bits.get(w)? & (!0u64 << (from % 64));
        while word == 0 {
            w += 1;
            word = *self.ring_bits.get(w)?;
        }
        Some(w * 64 + word.trailing_zeros() as usize)
    }

    /// Makes window bucket `i` (after the current one, or any when the window was just
    /// refilled) the current quantum and its live entries the (empty) level, sorted: the
    /// bucket becomes the level in place, the level's storage the bucket's.
    #[inline]
    fn load(&mut self, i: usize) {
        self.cur = i;
        self.floor = (self.base + i as u64) << self.shift;
        self.level_max = self.floor | ((1u64 << self.shift) - 1);
        self.ring_bits[i / 64] &= !(1 << (i % 64));
        let mut old = std::mem::take(&mut self.level);
        old.clear();
        let mut v = std::mem::replace(&mut self.ring[i], old);
        let before = v.len();
        keep_sorted(&mut v, &self.stamp);
        self.dropped += before - v.len();
        self.level = v;
        self.head = 0;
    }

    /// Moves the window (empty, as the level) to the least live radix `k1`'s quantum and
    /// every radix entry within it into its buckets, the least's bucket the level; `false`
    /// when no live entry is left in the radix buckets.
    #[cold]
    fn refill(&mut self) -> bool {
        // The least radix bucket with a live entry, and the least live k1 in it.
        let (b, mut v, least) = loop {
            let Some(b) = self.take_least() else { return false };
            let mut v = std::mem::take(&mut self.buckets[b]);
            let before = v.len();
            let stamp = &self.stamp;
            v.retain(|e| stamp[e.node as usize] == e.stamp);
            self.dropped += before - v.len();
            if let Some(least) = v.iter().map(|e| e.k1).min() {
                break (b, v, least);
            }
            // Keep the emptied bucket's allocation.
            self.buckets[b] = v;
        };
        self.last = least;
        self.reset_window(least);
        for e in v.drain(..) {
            // Beyond the window, below the bucket taken: it shares its digits with the new last.
            self.file_above(e);
        }
        self.buckets[b] = v;
        // The next radix buckets, in k1 order, while they may hold k1 within the window.
        while let Some(b) = self.take_least() {
            if self.window_max < self.bucket_floor(b) {
                self.mark(b);
                break;
            }
            let mut v = std::mem::take(&mut self.buckets[b]);
            let window_max = self.window_max;
            let mut kept = 0;
            for i in 0..v.len() {
                let e = v[i];
                if self.stamp[e.node as usize] != e.stamp {
                    self.dropped += 1;
                } else if e.k1 <= window_max {
                    self.ring_push(e);
                } else {
                    v[kept] = e;
                    kept += 1;
                }
            }
            v.truncate(kept);
            self.buckets[b] = v;
            if kept != 0 {
                // This bucket reaches past the window: so do all later ones.
                self.mark(b);
                break;
            }
        }
        // The least k1's quantum is the window's first.
        self.load(0);
        true
    }

    /// Drops every stale entry.
    #[cold]
    fn compact(&mut self) {
        let stamp = &self.stamp;
        let live = |e: &Entry| stamp[e.node as usize] == e.stamp;
        // `retain` keeps the sorted order.
        self.level.drain(..self.head);
        self.head = 0;
        self.level.retain(|s| stamp[s.node()] == s.stamp);
        self.extra.retain(|&Reverse((rank, s))| stamp[rank as u32 as usize] == s);
        self.below.retain(|&Reverse((_, _, node, s))| stamp[node as usize] == s);
        retain_marked(&mut self.ring, &mut self.ring_bits, |s: &Slot| stamp[s.node()] == s.stamp);
        retain_marked(&mut self.buckets, &mut self.nonempty, live);
        // Not `live`: a node taken out by `pop_top` is queued without an entry.
        self.dropped = 0;
        self.removes = 0;
        self.room0 = self.room;
        self.held = self.level.len()
            + self.extra.len()
            + self.below.len()
            + self.ring.iter().map(Vec::len).sum::<usize>()
            + self.buckets.iter().map(Vec::len).sum::<usize>();
        self.pushes = 0;
    }

    /// Takes every held entry out, stale ones included, and places the empty window at 0.
    fn drain_all(&mut self) -> Vec<Entry> {
        let mut all = std::mem::take(&mut self.scratch);
        let floor = self.floor;
        let extra =
            self.extra.drain().map(|Reverse((rank, stamp))| Slot { hi: (rank >> 64) as u64, lo: rank as u64, stamp });
        all.extend(self.level.drain(self.head..).chain(extra).map(|s| unslot(floor, s)));
        self.level.clear();
        self.head = 0;
        all.extend(self.below.drain().map(|Reverse((k1, k2, node, stamp))| Entry { k1, k2, node, stamp }));
        for w in 0..self.ring_bits.len() {
            while self.ring_bits[w] != 0 {
                let i = w * 64 + self.ring_bits[w].trailing_zeros() as usize;
                self.ring_bits[w] &= self.ring_bits[w] - 1;
                let q = (self.base + i as u64) << self.shift;
                all.extend(self.ring[i].drain(..).map(|s| unslot(q, s)));
            }
        }
        while let Some(b) = self.take_least() {
            all.append(&mut self.buckets[b]);
        }
        self.held = 0;
        self.dropped = 0;
        self.removes = 0;
        self.room0 = self.room;
        self.pushes = 0;
        self.last = 0;
        self.reset_window(0);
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
        self.rearm();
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
        self.rearm();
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
    use std::collections::{BTreeMap, BTreeSet};

    #[derive(Debug, Clone)]
    enum Op {
        Set(usize, u64, u64),
        /// Set at the last popped `k1` plus an offset (D* Lite's pushes a step above).
        SetAbove(usize, u64, u64),
        Remove(usize),
        Pop,
        Top,
        TakeTopSet(u64, u64),
        /// Take the top and set it again at its `k1` plus an offset (a re-key upward).
        TakeTopSetAbove(u64, u64),
        TakeTopRemove,
        Rekey(u64),
        Clear,
        Window(u32, usize),
    }

    /// A key's `k1`: near each other (ties and many quanta of the window), beyond the tests'
    /// windows (up to thousands of quanta), near 2⁶² (the engine's range) and 2⁶⁴ (the last
    /// quanta of `u64`), and anywhere.
    fn k1() -> impl Strategy<Value = u64> {
        prop_oneof![
            0u64..40,
            0u64..3000,
            (1u64 << 62) - 200..(1u64 << 62) + 200,
            u64::MAX - 300..=u64::MAX,
            any::<u64>(),
        ]
    }

    fn op() -> impl Strategy<Value = Op> {
        let k2 = || prop_oneof![0u64..4, any::<u64>()];
        let above = || prop_oneof![0u64..3, 0u64..300];
        prop_oneof![
            6 => (0usize..40, k1(), k2()).prop_map(|(n, a, b)| Op::Set(n, a, b)),
            6 => (0usize..40, above(), k2()).prop_map(|(n, a, b)| Op::SetAbove(n, a, b)),
            2 => (0usize..40).prop_map(Op::Remove),
            4 => Just(Op::Pop),
            1 => Just(Op::Top),
            2 => (k1(), k2()).prop_map(|(a, b)| Op::TakeTopSet(a, b)),
            3 => (above(), k2()).prop_map(|(a, b)| Op::TakeTopSetAbove(a, b)),
            1 => Just(Op::TakeTopRemove),
            1 => (0u64..5).prop_map(Op::Rekey),
            1 => Just(Op::Clear),
            1 => (0u32..5, prop_oneof![Just(64usize), Just(128)]).prop_map(|(s, r)| Op::Window(s, r)),
        ]
    }

    /// The brute-force queue: the queued `(k1, k2, node)` in order, and each node's key.
    #[derive(Default)]
    struct Reference {
        order: BTreeSet<(u64, u64, usize)>,
        key: BTreeMap<usize, (u64, u64)>,
    }

    impl Reference {
        fn set(&mut self, n: usize, k: (u64, u64)) {
            self.remove(n);
            self.order.insert((k.0, k.1, n));
            self.key.insert(n, k);
        }
        fn remove(&mut self, n: usize) {
            if let Some((a, b)) = self.key.remove(&n) {
                self.order.remove(&(a, b, n));
            }
        }
        fn least(&self) -> Option<(u64, u64, usize)> {
            self.order.first().copied()
        }
    }

    fn key_of(e: Entry) -> (u64, u64, usize) {
        (e.k1, e.k2, e.node as usize)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]
        /// Against a brute-force ordered set (with a map of node → key): the same membership
        /// and length after every operation, and pops in (k1, k2, node) order, whatever the
        /// keys and the window do (keys below the floor, beyond the window, ties on k1 and
        /// on (k1, k2), windows changed with entries held included).
        #[test]
        fn matches_a_brute_force_queue(
            window in (0u32..5, prop_oneof![Just(64usize), Just(128)]),
            ops in proptest::collection::vec(op(), 1..400),
        ) {
            let mut h = LazyRadix::new(40);
            h.set_window(window.0, window.1);
            let mut want = Reference::default();
            let mut popped = 0u64;
            for op in ops {
                match op {
                    Op::Set(n, a, b) => {
                        prop_assert_eq!(h.set(n, a, b), !want.key.contains_key(&n));
                        want.set(n, (a, b));
                    }
                    Op::SetAbove(n, d, b) => {
                        let a = popped.saturating_add(d);
                        prop_assert_eq!(h.set(n, a, b), !want.key.contains_key(&n));
                        want.set(n, (a, b));
                    }
                    Op::Remove(n) => {
                        h.remove(n);
                        want.remove(n);
                    }
                    Op::Pop => {
                        let l = want.least();
                        prop_assert_eq!(h.pop().map(key_of), l);
                        if let Some((a, _, n)) = l {
                            want.remove(n);
                            popped = a;
                        }
                    }
                    Op::Top => {
                        prop_assert_eq!(h.top().map(key_of), want.least());
                    }
                    Op::TakeTopSet(a, b) | Op::TakeTopSetAbove(a, b) => {
                        let l = want.least();
                        prop_assert_eq!(h.top().map(key_of), l);
                        if let Some((k1, _, n)) = l {
                            h.pop_top();
                            prop_assert!(h.contains(n));
                            let a = if matches!(op, Op::TakeTopSet(..)) { a } else { k1.saturating_add(a) };
                            // Taken out by `pop_top`, still queued.
                            prop_assert!(!h.set(n, a, b));
                            want.set(n, (a, b));
                            popped = k1;
                        }
                    }
                    Op::TakeTopRemove => {
                        let l = want.least();
                        prop_assert_eq!(h.top().map(key_of), l);
                        if let Some((k1, _, n)) = l {
                            h.pop_top();
                            h.remove(n);
                            want.remove(n);
                            popped = k1;
                        }
                    }
                    Op::Rekey(m) => {
                        let f = |n: usize| (popped.saturating_add((n as u64 * 7) % (m + 1)), n as u64 % 3);
                        h.rekey(f);
                        let nodes: Vec<usize> = want.key.keys().copied().collect();
                        for n in nodes {
                            want.set(n, f(n));
                        }
                    }
                    Op::Clear => {
                        h.clear();
                        want = Reference::default();
                    }
                    Op::Window(s, r) => h.set_window(s, r),
                }
                prop_assert_eq!(h.len(), want.key.len());
                prop_assert!(h.held() <= 2 * h.live + SLACK);
                for n in 0..40 {
                    prop_assert_eq!(h.contains(n), want.key.contains_key(&n));
                }
            }
            let rest: Vec<_> = want.order.iter().copied().collect();
            let drained: Vec<_> = std::iter::from_fn(|| h.pop().map(key_of)).collect();
            prop_assert_eq!(drained, rest);
        }

        /// Compaction keeps the order: many re-keys of few nodes (far more stale entries
        /// than the slack) between pops, across quanta of the window and beyond it.
        #[test]
        fn compaction_keeps_the_order(
            shift in 0u32..4,
            keys in proptest::collection::vec((0usize..8, 0u64..1000, 0u64..3), 1..20),
        ) {
            let mut h = LazyRadix::new(8);
            h.set_window(shift, 64);
            let mut want = Reference::default();
            for round in 0..(3 * SLACK) {
                let (n, a, b) = keys[round % keys.len()];
                let k = (a + round as u64 % 7, b);
                h.set(n, k.0, k.1);
                want.set(n, k);
                prop_assert!(h.held() <= 2 * h.live + SLACK);
                if round % 97 == 0 {
                    let l = want.least();
                    prop_assert_eq!(h.pop().map(key_of), l);
                    if let Some((_, _, n)) = l {
                        want.remove(n);
                    }
                }
            }
        }
    }

    /// Thousands of entries in one quantum, most of them ties of `k1`, with pushes ranking
    /// among them (into `extra`, past the level's first 8) between the pops: popped in order.
    #[test]
    fn big_levels_with_pushes_among_them_pop_in_order() {
        let n = 4000;
        let mut h = LazyRadix::new(n);
        h.set_window(6, 64);
        let mut want = Reference::default();
        for u in 0..3000 {
            let k = (1000 + u as u64 % 3, (u as u64 * 7919) % 5000);
            h.set(u, k.0, k.1);
            want.set(u, k);
        }
        let mut next = 3000;
        while let Some(l) = want.least() {
            assert_eq!(h.top().map(key_of), Some(l));
            h.pop_top();
            h.remove(l.2);
            want.remove(l.2);
            if next < n {
                let k = (l.0 + next as u64 % 2, l.1 + (next as u64 * 31) % 3000);
                h.set(next, k.0, k.1);
                want.set(next, k);
                next += 1;
            }
        }
        assert_eq!(h.top(), None);
        assert_eq!(h.len(), 0);
    }

    /// A repair's pattern on a real-sized window: keys popped in order while each pop pushes
    /// successors a bounded step above it (some past the window's end, some below the floor
    /// between rounds), against a sort.
    #[test]
    fn monotone_waves_pop_in_order() {
        let n = 5000;
        let mut h = LazyRadix::new(n);
        h.set_window(4, 1024);
        let mut want = Reference::default();
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            rng
        };
        for round in 0..20u64 {
            // Between repairs: a few keys below everything popped so far.
            for _ in 0..10 {
                let (u, k1, k2) = ((next() % n as u64) as usize, round * 1000 + next() % 500, next() % 4);
                h.set(u, k1, k2);
                want.set(u, (k1, k2));
            }
            for _ in 0..3000 {
                let Some(l) = want.least() else { break };
                assert_eq!(h.top().map(key_of), Some(l));
                h.pop_top();
                h.remove(l.2);
                want.remove(l.2);
                for _ in 0..next() % 4 {
                    let u = (next() % n as u64) as usize;
                    // Mostly within a step of 64 above, now and then far above.
                    let d = if next() % 50 == 0 { next() % 100_000 } else { next() % 64 };
                    let k = (l.0 + d, next() % 8);
                    h.set(u, k.0, k.1);
                    want.set(u, k);
                }
            }
        }
        let rest: Vec<_> = want.order.iter().copied().collect();
        let drained: Vec<_> = std::iter::from_fn(|| h.pop().map(key_of)).collect();
        assert_eq!(drained, rest);
    }
}
