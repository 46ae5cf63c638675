//! Certified motion of a [`PlanarArm`] along a straight joint-space segment: every pose of the
//! segment is proven collision-free, none is sampled (Schwarzer, Saha and Latombe, "Adaptive
//! dynamic collision checking for single and multiple articulated robots in complex
//! environments", IEEE T-RO 21(3), 2005).
//!
//! # Bounds
//! The segment is `q(t) = qa + t (qb − qa)`, `t ∈ [0, 1]`, with `Δ_j = |qb_j − qa_j|`. Write
//! `S(j, i) = L_j + … + L_i` for the summed lengths of links `j..=i`.
//! ```text
//! link i versus obstacles:  Λ_i  = Σ_{j ≤ i}        Δ_j · S(j, i)
//! links i < j (i + 2 ≤ j):  Λ_ij = Σ_{i < k ≤ j}    Δ_k · min(S(k, j), S(i, k − 1))
//! ```
//! Turning joint `j` alone by `dθ` moves every point of link `i ≥ j` by at most
//! `|dθ| · S(j, i)` (that point is at most `S(j, i)` from joint `j`, whatever the pose), and the
//! distance from the link to an obstacle is 1-Lipschitz in the link's points. Changing one
//! joint at a time, the clearance `c_i(t)` (link distance to the nearest obstacle minus the link
//! radius) therefore changes by at most `|t − t'| · Λ_i` between `t` and `t'`. For two links only
//! the joints between them change their relative pose; joint `k` turns link `j` about it
//! relative to link `i` (points of link `j` are within `S(k, j)` of joint `k`), or equally link `i`
//! relative to link `j` (within `S(i, k − 1)`), so the smaller arm bounds the change of their
//! distance, and `c_ij` (segment distance minus twice the radius) changes by at most
//! `|t − t'| · Λ_ij`.
//!
//! # Speed bounds
//! `Λ_i` adds the joints' contributions as if they never cancelled. Where a pose's link
//! directions `u_m` are known, the links' actual speeds bound them more tightly. Along the
//! segment each link direction turns at the constant rate `D_m = Σ_{j ≤ m} (qb_j − qa_j)`,
//! so joint `i + 1` (the far end of link `i`) moves with velocity `Σ_{m ≤ i} L_m D_m u_m⊥`, and
//! a rigid link's velocity field is affine along it, so its fastest point is an end:
//! ```text
//! V_i(t) = max(|W_{i−1}|, |W_i|),   W_i = Σ_{m ≤ i} L_m D_m u_m(t),   W_{−1} = 0
//! A_i    = Σ_{m ≤ i} L_m D_m²        (|dW_i/dt| ≤ A_i: u_m⊥ turns at the rate D_m)
//! on a piece [t0, t1] of length h whose end poses have speeds V(t0), V(t1):
//!     B_i = min(Λ_i, min(V_i(t0), V_i(t1)) + h A_i)
//! ```
//! Every point of link `i` then moves at most `B_i` per unit of `t` on the piece, so `B_i`
//! replaces `Λ_i` in the test below (an end without known directions has `V = ∞`, so
//! `B = Λ`). The computed `V_i` adds a slack (`speed_slack`) that covers the directions' error
//! (at most 1e-5, or the sin/cos bound `E0` for huge angles) and the rounding of `D`, the
//! products and the sums. For four equal links and random joint changes of π/25, the tip
//! link's `B` is about 0.4 of its `Λ` on average; pairs keep `Λ_ij`. On the link-only path
//! (at most 8 joints) only a motion that `Λ` alone does not certify from its ends computes
//! speeds: the ends' directions are then at hand, and each midpoint's are computed anyway;
//! the general path computes them with every pose's directions.
//!
//! # Test and bisection
//! ```text
//! a sub-segment [t0, t1] is certified for an item (link or link pair) when
//!     c(t0) + c(t1) > (t1 − t0) · B
//! because c(t) ≥ max(c(t0) − (t − t0) B, c(t1) − (t1 − t) B) ≥ (c(t0) + c(t1) − (t1 − t0) B) / 2 > 0,
//! with B the item's bound on the piece (links: `B_i` above; pairs: `Λ_ij`).
//! ```
//! Both ends are evaluated first, the far end `qb` before `qa` (a clearance ≤ 0 there is a
//! collision; a planner's new state is where most motions collide). For an arm of at most 8
//! joints without self-collision this runs on stack arrays and returns at once when the ends
//! decide the motion (a collision, or every link certified on the whole segment; links are
//! evaluated from the tip down, as the distal links sweep and collide the most); the
//! bisection below then starts only for the rest, from the ends' values, on per-pose arrays of
//! at most 8 link clearances and directions with one level's half-angle factors at a time (the
//! same pieces, queries and arithmetic as the general path, whose item lists, bitsets and
//! per-level tables serve self-collision pairs and longer arms). Sub-segments whose
//! items are not all certified are split at their midpoint, breadth first, and only the
//! uncertified items are evaluated at the midpoint (a clearance ≤ 0 there is a collision). A
//! sub-segment is never split below [`CertifiedConfig::min_step`] (its largest joint change);
//! one that is still uncertified there makes the motion invalid
//! ([`MotionVerdict::Unresolved`]): the arm passes within that bound of contact. The total
//! number of clearance queries is capped by [`CertifiedConfig::max_queries`]
//! ([`MotionVerdict::BudgetExhausted`]). Both outcomes are conservative: a motion is declared
//! valid only when every item is certified on every piece of the segment.
//!
//! Clearances are exact ([`World2::segment_distance`], closed-form segment–segment distance),
//! each query capped at what the test on the pieces still to come can use (an end's at
//! `Λ`, or for a link-only arm of at most 8 joints the near end's at `Λ − c(qb)`, given the far end's
//! value: at that cap the link is certified on the whole segment, and a link left to bisect has
//! an exact value below it; a midpoint's at `max(h B_a − c(t0), h B_b − c(t1))` for children of
//! length `h` with bounds `B_a` and `B_b` (from their own ends' speeds), since with its piece's
//! other end each child then passes; a capped value is a lower bound, so it stays
//! sound further down; a far obstacle is never visited), and every clearance is reduced by [`CertifiedConfig::margin`], which covers
//! floating-point rounding of the distances, plus a proven bound of the kinematics' error at
//! that pose (below).
//!
//! # Midpoint kinematics
//! Link `i`'s direction `u_i(t) = (cos θ_i(t), sin θ_i(t))` turns at a constant rate along the
//! segment, `θ_i(t) = θ_i(0) + t D_i` with `D_i = Σ_{j ≤ i} (qb_j − qa_j)`, so at the midpoint
//! of a piece that turns it by `φ = h D_i`
//! ```text
//! u_i(t_m) = (u_i(t_0) + u_i(t_1)) · k,   k = 1 / (2 cos(φ / 2))      (|φ| < π)
//! ```
//! Only the ends' directions come from `sin` and `cos`; a midpoint's are the bisector of its
//! piece's ends', scaled, wherever `|φ| ≤ π/2` (elsewhere, and below level 48, from `sin` and
//! `cos` of the angle). `k` depends only on the level: `cos(φ/2)` is computed directly where
//! the half turn first drops to π/4 or less and by `cos(x/2) = sqrt((1 + cos x) / 2)` below.
//!
//! Error bound (`u = 2^−53`, `a = Σ_j max(|qa_j|, |qb_j|)`, `sd = Σ_j |qb_j − qa_j|`):
//! - an end's (or a `sin`/`cos` midpoint's) directions are within
//!   `E0 = 2 ((n + 10) u a + 7.5 u)` of the exact ones (rounding of `q_j(t)` and of the
//!   running sum, and `sin` and `cos` from `sincos::sin_cos`, within 5 u each, doubled);
//! - the computed `k` is within a relative `η = (n + 4) u sd + 16 u` of the exact factor
//!   (`D_i`'s rounding moves `φ / 2` by at most `(n + 1) u sd / 2`, which `tan(φ/2) ≤ 1` passes
//!   on; `cos`, the recurrence and the division add a few `u`);
//! - with ends within `E` of the exact directions, the midpoint is within
//!   `E (1 + η)(1 + 3u) / cos(φ/2) + η + 3u` (the sum, the factor and two roundings); over the
//!   levels below a piece of turn `φ0 ≤ π/2` the factors `1 / cos(φ0 / 2^l)` multiply to at
//!   most `φ0 / sin φ0 ≤ π/2`, so after at most `d` levels every direction is within
//!   `E_mid = 2 (π/2) (E0 + d (η + 3u))` (the 2 covers `(1 + η)^d (1 + 3u)^d` while
//!   `d (η + 3u) ≤ 1e-6`; beyond that, or with `E0 > 1e-6`, the identity is not used).
//!
//! Joint `p_{i+1} = p_i + L_i u_i` then lies within `Σ L · E + 4 (n + 1) u (|base| + Σ L)` of
//! the exact one, and a clearance within twice that (a link's two ends, or a pair's two links).
//! That bound (with `E = E0` of the pose at an end, `E_mid` at a midpoint) is subtracted from
//! every clearance besides the margin: at the default margin it is far below it (about 1e-13
//! for the fixtures), so it never changes a verdict there, but it is what the proof uses.
//!
//! # Cache of end poses
//! Planners check many motions out of the same vertex (RRT-Connect's CONNECT steps each start
//! where the previous one ended, and every tree vertex was once the far end of an accepted
//! motion), so each thread remembers the item clearances of end poses (not their link
//! directions: recomputing them costs less than the room) in a direct-mapped table keyed by
//! the pose's bits (64 slots for a new arm, world or margin, growing to 256 as it fills), for
//! one arm (by an identity only its clones share), one world (by an identity no other world
//! gets) and one margin. A remembered value is used only when it is exact or a lower bound at least
//! as large as the query's cap; a remembered collision is a collision again. Remembered values
//! are not counted as queries.
//!
//! # Joint limits
//! The limits are a box (one `[lo, hi]` interval per joint) and the segment is straight in
//! joint space, so each joint moves monotonically between its two end values: the ends within
//! limits means every pose is (an interval is convex). The ends are checked exactly; interior
//! poses need no check. Limits that couple joints would need more; `PlanarArm` has none.
//!
//! # Complexity
//! With `M` items (links, plus link pairs with self-collision), a segment certified at once
//! costs `2 M` queries. Each bisection level adds at most one query per uncertified item per
//! piece; the floor bounds the depth by `log2(max_j Δ_j / min_step)`.

use std::cell::RefCell;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec2;

use crate::arm::{ArmCheckCounts, MotionCheck, MotionVerdict, PlanarArm};
use crate::primitives::segment_segment_distance;
use crate::sincos::{SINCOS_ERROR, sin_cos};
use crate::world2::World2;

/// Parameters of [`PlanarArm::motion_certified`].
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedConfig {
    /// Subtracted from every clearance before the test, in world units; covers rounding of the
    /// distances (about 1e-13 at coordinates around 100). The kinematics' rounding is bounded
    /// separately and subtracted too ([module docs](self), "Midpoint kinematics"). Must be
    /// finite and `≥ 0`. Default: 1e-9.
    pub margin: f64,
    /// Bisection floor: the smallest sub-segment, as its largest joint change in radians, that
    /// is still split. An uncertified sub-segment shorter than this makes the motion invalid.
    /// Must be finite and `> 0`. Default: 1e-6 rad.
    pub min_step: f64,
    /// Most clearance queries (link and pair) for one motion; beyond it the motion is declared
    /// invalid. Must be `> 0`. Default: 100 000.
    pub max_queries: u64,
}

impl Default for CertifiedConfig {
    fn default() -> Self {
        CertifiedConfig { margin: 1e-9, min_step: 1e-6, max_queries: 100_000 }
    }
}

/// Clearance cap slack: a stationary item (`Λ = 0`) only needs a positive clearance, so its
/// queries are capped at this, in world units.
const CAP_SLACK: f64 = 1e-9;

/// One certified item: a link against the obstacles or a pair of non-adjacent links.
#[derive(Debug, Clone, Copy)]
enum Item {
    Link(usize),
    Pair(usize, usize),
}

/// A sub-segment waiting to be tested: its end poses (indices into the clearance table), its
/// ends in `t`, and the offset of its pending-item bitset.
#[derive(Debug, Clone, Copy)]
struct Piece {
    a: usize,
    b: usize,
    t0: f64,
    t1: f64,
    /// `t1 − t0 = 2^−level`.
    level: usize,
    bits: usize,
}

/// Buffers reused between calls on one thread (a motion check allocates nothing once warm).
#[derive(Debug, Default)]
struct Scratch {
    items: Vec<Item>,
    /// Λ of each item over the whole segment.
    lambda: Vec<f64>,
    /// Clearance of item `k` at pose `p` is `clear[p * items.len() + k]` (NaN if not evaluated).
    clear: Vec<f64>,
    joints: Vec<[f64; 2]>,
    /// Link directions `(cos θ_i, sin θ_i)` of pose `p` at `dirs[p * n + i]`, valid when
    /// `has_dirs[p]` (the ends get theirs only when needed; midpoints at once).
    dirs: Vec<[f64; 2]>,
    has_dirs: Vec<bool>,
    /// `turn[i] = Σ_{j ≤ i} (qb_j − qa_j)`: how far link `i`'s direction turns over the segment.
    turn: Vec<f64>,
    /// Link `i`'s acceleration bound ([`link_accels`]).
    accel: Vec<f64>,
    /// Link speed bounds of pose `p` at `speed[p * n + i]` (infinite where the pose has no
    /// directions yet).
    speed: Vec<f64>,
    /// Per bisection level `ℓ` (pieces of length `2^−ℓ`) and link `i`: `half_cos[ℓ n + i]` is
    /// `cos(2^−ℓ turn[i] / 2)` and `half_k[ℓ n + i] = 1 / (2 half_cos)`, or NaN where the half
    /// turn exceeds π/4 (that link's midpoint direction is then taken from sin and cos).
    half_cos: Vec<f64>,
    half_k: Vec<f64>,
    delta: Vec<f64>,
    prefix: Vec<f64>,
    /// Pending-item bitsets of the queued pieces; two children share their parent's.
    bit_arena: Vec<u64>,
    pending: Vec<u64>,
    /// Breadth-first queue: pieces from `head` on are waiting (a plain vector, cleared per
    /// call, cheaper than a ring buffer here).
    queue: Vec<Piece>,
    cache: PoseCache,
    /// [`bisect_links`]'s poses (0: `qa`, 1: `qb`, then the midpoints): link clearances (only
    /// the links still pending on the pose's pieces are written) and directions.
    link_clear: Vec<[f64; ENDS_JOINTS]>,
    link_dirs: Vec<[[f64; 2]; ENDS_JOINTS]>,
    /// Their link speed bounds (infinite where unknown).
    link_speed: Vec<[f64; ENDS_JOINTS]>,
    /// [`bisect_links`]'s breadth-first queue.
    link_queue: Vec<LinkPiece>,
    /// What [`certify_by_ends`] found at the two ends (kept here so that a motion does not
    /// zero it: every value read was written by the same motion).
    ends: KnownEnds,
}

impl Scratch {
    fn clear_all(&mut self) {
        self.items.clear();
        self.lambda.clear();
        self.clear.clear();
        self.dirs.clear();
        self.has_dirs.clear();
        self.turn.clear();
        self.accel.clear();
        self.speed.clear();
        self.half_cos.clear();
        self.half_k.clear();
        self.delta.clear();
        self.prefix.clear();
        self.bit_arena.clear();
        self.pending.clear();
        self.queue.clear();
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Source of [`World2`] identities (never reused, unlike addresses).
static NEXT_WORLD_ID: AtomicU64 = AtomicU64::new(1);

pub(crate) fn next_world_id() -> u64 {
    NEXT_WORLD_ID.fetch_add(1, Ordering::Relaxed)
}

/// Poses remembered between calls on one thread, for one arm (by an identity only its clones share), one world
/// (by identity) and one margin: planners check many motions out of the same vertex, and every
/// tree vertex was once the far end of an accepted motion, so an end's clearances are often
/// known. A direct-mapped table keyed by the pose's bits: a pose evicts only the one in its slot.
///
/// The table in use starts small for each new arm, world or margin ([`CACHE_MIN_POSES`]
/// slots) and grows four-fold, keeping its poses, each time the poses stored since the start
/// reach [`CACHE_GROW_AFTER`] times its size, up to [`CACHE_MAX_POSES`]: a planner's short run
/// (a few hundred motions, the table cold in the CPU's caches) touches few lines, a long one
/// (thousands of tree vertices) keeps most of them.
#[derive(Debug, Default)]
struct PoseCache {
    /// The arm's identity ([`PlanarArm`]'s `id`: the same identity means the same fields).
    arm: u64,
    world: u64,
    margin: f64,
    /// Joints and items per slot.
    n: usize,
    m: usize,
    /// The slots, one after the other, each `[generation, capped, q (n), value (m)]` in
    /// f64s: one pose's data in one or two adjacent cache lines (a planner's short runs find
    /// the table cold, and a larger slot evicted more of the nearest-neighbour tree). A slot
    /// holds a pose of the current arm and world only if its generation is `current` (a new
    /// arm or world bumps `current` instead of clearing the table); `value` is NaN where
    /// unknown; `capped`'s bits (an f64's bits) mark the values that are only lower bounds
    /// (the query hit its cap), bit `k` for item `k` (read only where `value[k]` is finite;
    /// items from 64 on count as capped, see [`CachedPose::capped`]). No link directions:
    /// recomputing them ([`sin_cos`]) when a remembered pose needs its kinematics cost less
    /// than the slot room. Room for [`CACHE_MAX_POSES`] slots (zeroed pages, touched only
    /// when used); the first `size` are in use.
    data: Vec<f64>,
    current: u32,
    /// Slots in use (a power of two, [`CACHE_MIN_POSES`] to [`CACHE_MAX_POSES`]).
    size: usize,
    /// Poses stored since the current arm, world and margin were set.
    stored: usize,
}

/// The remembered clearances of one pose, in its slot.
struct CachedPose<'a> {
    value: &'a mut [f64],
    /// The capped bits (see [`PoseCache::data`]).
    capped: &'a mut f64,
}

impl CachedPose<'_> {
    /// Whether `value[k]` may be only a lower bound: its bit, or `k ≥ 64` (no bit; such a
    /// value is then reused only where a lower bound serves).
    #[inline(always)]
    fn capped(&self, k: usize) -> bool {
        k >= 64 || (self.capped.to_bits() >> k) & 1 == 1
    }

    /// The remembered `value[k]` when it serves a query capped at `cap`: exact, or a lower
    /// bound at least `cap` (a remembered collision is exact, so it is found again).
    #[inline(always)]
    fn serves(&self, k: usize, cap: f64) -> Option<f64> {
        let v = self.value[k];
        (v.is_finite() && (!self.capped(k) || v >= cap)).then_some(v)
    }

    /// Remembers `value[k] = c`, a lower bound only when `capped`.
    #[inline(always)]
    fn store(&mut self, k: usize, c: f64, capped: bool) {
        self.value[k] = c;
        if k < 64 {
            let bits = self.capped.to_bits() & !(1 << k) | u64::from(capped) << k;
            *self.capped = f64::from_bits(bits);
        }
    }
}

/// Slots in use when a new arm, world or margin is set. With 7 joints and 7 items a slot holds
/// 128 bytes, so 64 slots are 8 KB. A planner's run of a few hundred µs finds the table cold
/// in the CPU's caches, and each slot it touches costs a few misses: with a fixed table of
/// 1024 slots RRT-Connect's median time to a first solution on the arm bench was 10–20 %
/// longer than with 256, and with 256 longer than with 64 when the caches were cold
/// (`benches/arm_motion.rs`, `PP_ARM_FORM=rounds`).
const CACHE_MIN_POSES: usize = 64;

/// Most slots (a power of two, `CACHE_MIN_POSES` times a power of 4, at most 1024: the index
/// has 10 bits). Long runs (the arm bench's replay of 14 000–20 000 motions) find more of
/// their poses in a larger table, but a planner's run to its first solution is faster with a
/// small one that leaves the nearest-neighbour tree in the CPU's caches: with 80-byte slots,
/// RRT-Connect's certified ÷ π/100 first-solution time on narrow_slot was 0.97–0.99 with 256
/// slots (20 KB) and 1.01–1.03 with 1024 (three alternating runs each), arm5 about the same;
/// per check (the replay) narrow_slot is about at parity with either (0.95–1.05).
const CACHE_MAX_POSES: usize = 256;

/// The table grows four-fold once the poses stored since the start reach this many times its
/// size (so a run that stores fewer than 128 poses never leaves 64 slots).
const CACHE_GROW_AFTER: usize = 2;

/// A 10-bit hash of pose `q`'s coordinates' bits (multiplicative); the slot is its low bits,
/// so a pose's slot in a table of `4 s` slots is its slot in a table of `s` plus a multiple
/// of `s`.
// Truncation to 10 bits is the point.
#[allow(clippy::cast_possible_truncation)]
fn cache_hash(q: &[f64]) -> usize {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15;
    for v in q {
        h = (h ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3).rotate_left(29);
    }
    (h.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 54) as usize
}

impl PoseCache {
    /// f64s per slot: generation, capped bits, `n` angles, `m` values.
    fn stride(n: usize, m: usize) -> usize {
        2 + n + m
    }

    /// The slot for pose `q` of (`arm`, `world`, `margin`) with `m` items, found or made.
    #[cfg(test)]
    fn slot(&mut self, arm: &PlanarArm, world: &World2, margin: f64, q: &[f64], m: usize) -> CachedPose<'_> {
        self.prepare(arm, world, margin, q.len(), m);
        self.lookup(q)
    }

    /// Makes the table hold poses of (`arm`, `world`, `margin`) with `n` joints and `m` items
    /// (a new generation if any of them changed). Once per motion: [`PoseCache::lookup`] then
    /// assumes it.
    fn prepare(&mut self, arm: &PlanarArm, world: &World2, margin: f64, n: usize, m: usize) {
        if self.n != n
            || self.m != m
            || self.data.is_empty()
            || self.world != world.id
            || self.margin.to_bits() != margin.to_bits()
            || self.arm != arm.id
        {
            self.reset(arm, world, margin, n, m);
        }
    }

    /// The slot for pose `q`, found or made, in the table [`PoseCache::prepare`] set up.
    fn lookup(&mut self, q: &[f64]) -> CachedPose<'_> {
        let (n, m) = (self.n, self.m);
        debug_assert_eq!(q.len(), n);
        let stride = Self::stride(n, m);
        let current = f64::from(self.current);
        if self.stored >= CACHE_GROW_AFTER * self.size && self.size < CACHE_MAX_POSES {
            self.grow(stride, current);
        }
        let slot = &mut self.data[(cache_hash(q) & (self.size - 1)) * stride..][..stride];
        let (head, rest) = slot.split_at_mut(2);
        let (slot_q, value) = rest.split_at_mut(n);
        if head[0] != current || slot_q != q {
            self.stored += 1;
            head[0] = current;
            slot_q.copy_from_slice(q);
            // A capped bit is read only where its value is finite, and written with it.
            value.fill(f64::NAN);
        }
        CachedPose { value, capped: &mut head[1] }
    }

    /// The remembered values of pose `q`, if its slot holds it (tests; changes nothing).
    #[cfg(test)]
    fn peek(&self, q: &[f64]) -> Option<&[f64]> {
        let stride = Self::stride(self.n, self.m);
        let slot = &self.data[(cache_hash(q) & (self.size - 1)) * stride..][..stride];
        (slot[0] == f64::from(self.current) && &slot[2..2 + self.n] == q).then(|| &slot[2 + self.n..][..self.m])
    }

    /// Starts over for (`arm`, `world`, `margin`) with `n` joints and `m` items: a new table if
    /// the slot layout changed, else a new generation (the old poses no longer match).
    #[cold]
    #[inline(never)]
    fn reset(&mut self, arm: &PlanarArm, world: &World2, margin: f64, n: usize, m: usize) {
        let stride = Self::stride(n, m);
        if self.n != n || self.m != m || self.data.is_empty() {
            (self.n, self.m) = (n, m);
            // Generation 0 is never current. Zeroed memory: pages are touched only when used.
            self.data = vec![0.0; CACHE_MAX_POSES * stride];
            self.current = 0;
        }
        (self.arm, self.world, self.margin) = (arm.id, world.id, margin);
        self.current = self.current.wrapping_add(1);
        if self.current == 0 {
            for slot in self.data.chunks_exact_mut(stride) {
                slot[0] = 0.0;
            }
            self.current = 1;
        }
        (self.size, self.stored) = (CACHE_MIN_POSES, 0);
    }

    /// Quadruples the slots in use, moving each current pose to its slot in the larger table:
    /// that slot is its old one plus a multiple of the old size, so no two poses meet and the
    /// slots beyond the old size hold no current pose before the move.
    #[cold]
    #[inline(never)]
    fn grow(&mut self, stride: usize, current: f64) {
        let (old, new) = (self.size, 4 * self.size);
        for i in 0..old {
            let slot = &self.data[i * stride..][..stride];
            if slot[0] != current {
                continue;
            }
            let j = cache_hash(&slot[2..2 + self.n]) & (new - 1);
            if j != i {
                let (lo, hi) = self.data.split_at_mut(j * stride);
                hi[..stride].copy_from_slice(&lo[i * stride..][..stride]);
                lo[i * stride] = 0.0;
            }
        }
        self.size = new;
    }
}

struct Run<'a> {
    arm: &'a PlanarArm,
    world: &'a World2,
    qa: &'a [f64],
    qb: &'a [f64],
    config: &'a CertifiedConfig,
    s: &'a mut Scratch,
    counts: ArmCheckCounts,
    /// Whether midpoint directions come from the half-angle identity (false when its error
    /// bound is not small, for huge angles; every direction then comes from sin and cos).
    identity: bool,
    /// `margin` plus the kinematics bound of midpoint poses ([`mid_kinematics_error`]).
    mid_margin: f64,
    /// What each pose's link speeds add for rounding ([`speed_slack`]).
    speed_slack: f64,
}

/// `floor(log2(x))` for finite `x ≥ 1` from its exponent bits (an upper bound of
/// `log2(x) − 1`), saturated for infinity.
trait Log2Floor {
    fn log2_floor_bound(self) -> u32;
}

impl Log2Floor for f64 {
    fn log2_floor_bound(self) -> u32 {
        // Bits 52..63 of a positive f64 hold its biased exponent; 1023 is log2 = 0.
        #[allow(clippy::cast_possible_truncation)]
        let e = ((self.to_bits() >> 52) & 0x7ff) as u32;
        e.saturating_sub(1023)
    }
}

/// Deepest bisection level whose midpoints take the half-angle identity: down to it the
/// fractions `t` are multiples of `2^−ℓ` in `[0, 1]`, exact in f64, so a midpoint is exactly
/// half way (deeper midpoints, never reached with sensible floors, take sin and cos).
const IDENTITY_LEVELS: u32 = 48;

/// Unit roundoff of f64 (`2^−53`).
const U: f64 = f64::EPSILON / 2.0;

/// `Σ L_i` and `|base_x| + |base_y|`, the scale of the joint positions' rounding.
fn arm_scale(arm: &PlanarArm) -> (f64, f64) {
    (arm.links().iter().sum(), arm.base()[0].abs() + arm.base()[1].abs())
}

/// Bound on how far any computed joint position lies from the exact one when every computed
/// link direction lies within `dir_err` of the exact unit vector: the direction errors of the
/// links before it (`≤ Σ L_i · dir_err`) plus the rounding of the sums
/// `p_{i+1} = p_i + L_i u_i` (at most `2 (n + 1) u (|base| + Σ L)` per coordinate).
fn position_error(arm: &PlanarArm, dir_err: f64) -> f64 {
    let (total, base) = arm_scale(arm);
    let n = arm.n_joints() as f64;
    total * dir_err + 4.0 * (n + 1.0) * U * (base + total)
}

/// Direction error of a pose whose link directions are `sin` and `cos` of the rounded
/// cumulative angles `θ_i = q_0 + … + q_i`, with `a = Σ |q_j|` (or a bound of it over the
/// segment): each `q_j(t) = qa_j + t (qb_j − qa_j)` is within `9 u max(|qa_j|, |qb_j|)`, the
/// running sum adds at most `n u a`, a direction moves by at most its angle's error, and
/// [`sin_cos`]'s values are within [`SINCOS_ERROR`] each (`≤ √2 SINCOS_ERROR < 1.5
/// SINCOS_ERROR` together). Doubled for safety.
fn sincos_direction_error(n: usize, a: f64) -> f64 {
    2.0 * ((n as f64 + 10.0) * U * a + 1.5 * SINCOS_ERROR)
}

/// Bound on the clearance error at an end pose `q` (its directions from `sin` and `cos`):
/// twice the position error, which covers a link (both its ends move by at most that) and a
/// link pair (each of the two).
fn end_kinematics_error(arm: &PlanarArm, q: &[f64]) -> f64 {
    end_kinematics_error_bound(arm, q.iter().map(|v| v.abs()).sum::<f64>())
}

/// [`end_kinematics_error`] for any pose with `Σ |q_j| ≤ a` (midpoints taken from sin and cos
/// alone, when the identity is not used).
fn end_kinematics_error_bound(arm: &PlanarArm, a: f64) -> f64 {
    2.0 * position_error(arm, sincos_direction_error(arm.n_joints(), a))
}

/// Bound on the clearance error at a midpoint pose, whose link directions come from the
/// half-angle identity `u(t_m) = (u(t_0) + u(t_1)) / (2 cos(φ / 2))`, `φ = θ(t_1) − θ(t_0)`,
/// applied only where `|φ| ≤ π/2` (module docs, "Midpoint kinematics"), with `a = Σ_j
/// max(|qa_j|, |qb_j|)`, `sd = Σ_j |qb_j − qa_j|` and at most `depth` levels of bisection.
/// `None` when the bound is not small (the identity is then not used).
fn mid_kinematics_error(arm: &PlanarArm, a: f64, sd: f64, depth: f64) -> Option<f64> {
    let n = arm.n_joints() as f64;
    let e0 = sincos_direction_error(arm.n_joints(), a);
    // Relative error of the factor 1 / (2 cos(φ/2)).
    let eta = (n + 4.0) * U * sd + 16.0 * U;
    let per_level = eta + 3.0 * U;
    if !(depth * per_level <= 1e-6 && e0 <= 1e-6) {
        return None;
    }
    // φ / sin φ ≤ π/2 for |φ| ≤ π/2 bounds the growth over all levels; (1 + η)^depth (1 + 3u)^depth
    // ≤ 2 while depth · per_level ≤ 1/2.
    let dir = 2.0 * FRAC_PI_2 * (e0 + depth * per_level);
    Some(2.0 * position_error(arm, dir))
}

/// Link directions `(cos θ_i, sin θ_i)` of pose `q`: the running sum of
/// [`PlanarArm::forward_kinematics_into`], with [`sin_cos`] (within [`SINCOS_ERROR`] of each
/// value).
fn sincos_dirs(q: &[f64], out: &mut [[f64; 2]]) {
    let mut theta = 0.0;
    for (o, &v) in out.iter_mut().zip(q) {
        theta += v;
        let (s, c) = sin_cos(theta);
        *o = [c, s];
    }
}

/// Joint positions from the link directions: `p_0 = base`, `p_{i+1} = p_i + L_i u_i`.
/// `cos(half)` for a half turn `|half| ≤ π/4`, from the level above's `prev = cos(2 half)` by
/// `cos x = sqrt((1 + cos 2x) / 2)` when known (not NaN), else directly.
fn half_cos(prev: f64, half: f64) -> f64 {
    if prev.is_finite() { (0.5 * (1.0 + prev)).sqrt() } else { half.cos() }
}

/// The midpoint direction from the ends' `ua`, `ub` and `k = 1 / (2 cos(φ/2))`.
fn bisect_dir(ua: [f64; 2], ub: [f64; 2], k: f64) -> [f64; 2] {
    [(ua[0] + ub[0]) * k, (ua[1] + ub[1]) * k]
}

/// Link `i`'s direction at `q(t)` of the piece whose ends' directions are `ua`, `ub`: their
/// bisector when the piece's half-angle factor `k` is finite, else sin and cos of `θ_i(t)`,
/// the same running sum (the same rounding) as `sincos_dirs` of `q(t)`. The general and the
/// link-only bisections both take their midpoints here, so they give the same directions.
#[inline(always)]
fn mid_dir(ua: [f64; 2], ub: [f64; 2], k: f64, qa: &[f64], qb: &[f64], t: f64, i: usize) -> [f64; 2] {
    if k.is_finite() {
        bisect_dir(ua, ub, k)
    } else {
        let theta = (0..=i).fold(0.0, |th, j| th + (qa[j] + t * (qb[j] - qa[j])));
        let (sn, cs) = sin_cos(theta);
        [cs, sn]
    }
}

/// `out` holds `n + 1` points.
fn joints_from_dirs(arm: &PlanarArm, dirs: &[[f64; 2]], out: &mut [[f64; 2]]) {
    let mut p = arm.base();
    out[0] = p;
    for ((&l, u), o) in arm.links().iter().zip(dirs).zip(&mut out[1..]) {
        p = [p[0] + l * u[0], p[1] + l * u[1]];
        *o = p;
    }
}

/// Link `i`'s accelerations bound `accel[i] = Σ_{m ≤ i} L_m D_m²` (module docs, "Speed
/// bounds"), `D_m = turn[m]`.
fn link_accels(links: &[f64], turn: &[f64], out: &mut [f64]) {
    let mut acc = 0.0;
    for ((o, &l), &d) in out.iter_mut().zip(links).zip(turn) {
        acc += l * d * d;
        *o = acc;
    }
}

/// What a pose's computed link speeds add to cover rounding (module docs, "Speed bounds"):
/// `2 Σ L sd (E + 2 (n + 4) u) + 2 (n + 4) u Σ L sd²`, with `E = max(1e-5, E0(a))` bounding
/// the direction error of every pose of the motion (ends and midpoints alike), `a = Σ_j
/// max(|qa_j|, |qb_j|)` and `sd = Σ_j |qb_j − qa_j|`.
fn speed_slack(arm: &PlanarArm, a: f64, sd: f64) -> f64 {
    let n = arm.n_joints() as f64;
    let total: f64 = arm.links().iter().sum();
    let e = sincos_direction_error(arm.n_joints(), a).max(1e-5);
    let r = 2.0 * (n + 4.0) * U;
    2.0 * total * sd * (e + r) + r * total * sd * sd
}

/// The speed bounds `V_i = max(|W_{i−1}|, |W_i|) + slack` of a pose's links from its link
/// directions, `W_i = Σ_{m ≤ i} L_m D_m u_m` (the velocity of joint `i + 1`, turned by a
/// right angle), for the links of `dirs`.
fn pose_speeds(links: &[f64], turn: &[f64], dirs: &[[f64; 2]], slack: f64, out: &mut [f64]) {
    let (mut w, mut prev) = ([0.0f64; 2], 0.0f64);
    for (((o, &l), &d), u) in out.iter_mut().zip(links).zip(turn).zip(dirs) {
        let ld = l * d;
        w = [w[0] + ld * u[0], w[1] + ld * u[1]];
        let here = (w[0] * w[0] + w[1] * w[1]).sqrt();
        // NaN (never for finite poses) would make `max` drop it: unknown instead.
        *o = if here.is_nan() { f64::INFINITY } else { prev.max(here) + slack };
        prev = here;
    }
}

/// The bound on how fast link points move over a piece of length `h` whose end poses have
/// link speeds `va` and `vb` (infinite where unknown): `min(Λ, min(va, vb) + h A)`.
#[inline(always)]
fn link_bound(lambda: f64, va: f64, vb: f64, h: f64, accel: f64) -> f64 {
    lambda.min(va.min(vb) + h * accel)
}

impl Run<'_> {
    /// Makes sure pose `p` has its link directions (midpoints always do; an end, 0: `qa` or
    /// 1: `qb`, may not yet).
    #[inline]
    fn end_dirs(&mut self, p: usize) {
        if !self.s.has_dirs[p] {
            self.fill_end_dirs(p);
        }
    }

    /// The link directions of end `p` from sin and cos.
    #[cold]
    #[inline(never)]
    fn fill_end_dirs(&mut self, p: usize) {
        let s = &mut *self.s;
        let n = self.qa.len();
        sincos_dirs(if p == 0 { self.qa } else { self.qb }, &mut s.dirs[p * n..][..n]);
        pose_speeds(self.arm.links(), &s.turn, &s.dirs[p * n..][..n], self.speed_slack, &mut s.speed[p * n..][..n]);
        s.has_dirs[p] = true;
    }

    /// The half-angle factors of level `level` (pieces of length `2^−level`), made if new:
    /// the cosine of the half turn directly where it first drops to π/4 or less, and from the
    /// level above by `cos(x/2) = sqrt((1 + cos x) / 2)` below that.
    #[inline(never)]
    fn half_factors(&mut self, level: usize) {
        let s = &mut *self.s;
        let n = self.qa.len();
        while s.half_cos.len() < (level + 1) * n {
            let l = s.half_cos.len() / n;
            // Exact: a power of two (levels stay far below the exponent range).
            let hl = 0.5f64.powi(i32::try_from(l).unwrap_or(i32::MAX));
            for i in 0..n {
                let half = 0.5 * hl * s.turn[i];
                let c = if !self.identity || half.abs() > FRAC_PI_4 || l > IDENTITY_LEVELS as usize {
                    f64::NAN
                } else {
                    half_cos(if l > 0 { s.half_cos[(l - 1) * n + i] } else { f64::NAN }, half)
                };
                s.half_cos.push(c);
                s.half_k.push(0.5 / c);
            }
        }
    }

    /// Checks the budget for the items pending in `s.pending`.
    fn budget(&self) -> Result<(), MotionVerdict> {
        let wanted = self.s.pending.iter().map(|w| u64::from(w.count_ones())).sum::<u64>();
        if self.counts.queries() + wanted > self.config.max_queries {
            return Err(MotionVerdict::BudgetExhausted);
        }
        Ok(())
    }

    /// Evaluates the items whose bit is set in `s.pending` at the midpoint `t` of the piece
    /// from pose `a` to pose `b` at `level`, each capped at `max(h · Λ − min(c(a), c(b)), 0) +
    /// CAP_SLACK` (what the two pieces of length `h` need, given their other ends' clearances;
    /// a capped value is a lower bound, so it stays sound deeper down). Returns the new pose's
    /// index, or the collision.
    #[inline(never)]
    fn midpoint(&mut self, t: f64, h: f64, a: usize, b: usize, level: usize) -> Result<usize, MotionVerdict> {
        self.budget()?;
        // Directions: the bisector of the ends' (half-angle identity) where the piece turns the
        // link by at most π/2, sin and cos of the angle elsewhere.
        self.end_dirs(a);
        self.end_dirs(b);
        self.half_factors(level);
        let n = self.qa.len();
        let (qa, qb, links) = (self.qa, self.qb, self.arm.links());
        let s = &mut *self.s;
        let m = s.items.len();
        let index = s.has_dirs.len();
        s.has_dirs.push(true);
        let start = s.dirs.len();
        s.dirs.resize(start + n, [0.0; 2]);
        let (before, mid) = s.dirs.split_at_mut(start);
        let (da, db) = (&before[a * n..][..n], &before[b * n..][..n]);
        let ks = &s.half_k[level * n..][..n];
        let joints = &mut s.joints[..=n];
        let mut p = self.arm.base();
        joints[0] = p;
        for i in 0..n {
            let u = mid_dir(da[i], db[i], ks[i], qa, qb, t, i);
            mid[i] = u;
            p = [p[0] + links[i] * u[0], p[1] + links[i] * u[1]];
            joints[i + 1] = p;
        }
        s.speed.resize((index + 1) * n, f64::INFINITY);
        let (known_speed, speed) = s.speed.split_at_mut(index * n);
        pose_speeds(links, &s.turn, mid, self.speed_slack, speed);
        let (va, vb) = (&known_speed[a * n..][..n], &known_speed[b * n..][..n]);
        self.counts.poses += 1;
        let start = s.clear.len();
        s.clear.resize(start + m, f64::NAN);
        let (known, clear) = s.clear.split_at_mut(start);
        let (r, margin) = (self.arm.link_radius(), self.mid_margin);
        let p = &*joints;
        for (w, &word) in s.pending.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let k = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                // The children [a, mid] and [mid, b] (length h) pass their test once
                // c(mid) ≥ h B − c(end) for each child's bound B: nothing beyond that needs to
                // be exact.
                let (ca, cb) = (known[a * m + k], known[b * m + k]);
                let need = match s.items[k] {
                    Item::Link(i) => {
                        let below = h * link_bound(s.lambda[k], va[i], speed[i], h, s.accel[i]) - ca;
                        let above = h * link_bound(s.lambda[k], speed[i], vb[i], h, s.accel[i]) - cb;
                        below.max(above)
                    }
                    Item::Pair(..) => h * s.lambda[k] - ca.min(cb),
                };
                let cap = need.max(0.0) + CAP_SLACK;
                let c = match s.items[k] {
                    Item::Link(i) => {
                        self.counts.link_queries += 1;
                        self.world.segment_distance(p[i], p[i + 1], r + margin + cap) - r - margin
                    }
                    Item::Pair(i, j) => {
                        self.counts.pair_queries += 1;
                        let v = |n: usize| DVec2::from_array(p[n]);
                        segment_segment_distance(v(i), v(i + 1), v(j), v(j + 1)) - 2.0 * r - margin
                    }
                };
                // NaN counts as a collision too.
                if c.is_nan() || c <= 0.0 {
                    return Err(MotionVerdict::Collision { t });
                }
                clear[k] = c;
            }
        }
        Ok(index)
    }

    /// Evaluates the items whose bit is set in `s.pending` at end `index` (0: `qa`, `t = 0`;
    /// 1: `qb`, `t = 1`; its clearance and direction slots already made), each capped at
    /// `Λ + CAP_SLACK`, with the pose cache. Returns the collision, if any.
    #[inline(never)]
    fn end_pose(&mut self, index: usize) -> Result<(), MotionVerdict> {
        self.budget()?;
        let h = 1.0;
        let t = if index == 0 { 0.0 } else { 1.0 };
        let m = self.s.items.len();
        let n = self.qa.len();
        // The end's angles key the cache.
        let q = if index == 0 { self.qa } else { self.qb };
        // Computed with the first query (a pose whose values are all remembered needs none).
        let mut margin = f64::NAN;
        let s = &mut *self.s;
        let r = self.arm.link_radius();
        // The ends may be known from earlier calls. (The cache is keyed by `config.margin`; the end's kinematics bound depends on the
        // pose alone, so a remembered value was computed with the same total margin.) `certify`
        // prepared the table for this arm, world and margin.
        let mut slot = s.cache.lookup(q);
        let mut kinematics = false;
        for (w, &word) in s.pending.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let k = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let cap = h * s.lambda[k] + CAP_SLACK;
                if let Some(c) = slot.serves(k, cap) {
                    if c <= 0.0 {
                        return Err(MotionVerdict::Collision { t });
                    }
                    s.clear[index * m + k] = c;
                    continue;
                }
                if !kinematics {
                    margin = self.config.margin + end_kinematics_error(self.arm, q);
                    let dirs = &mut s.dirs[index * n..][..n];
                    if !s.has_dirs[index] {
                        sincos_dirs(q, dirs);
                        let speed = &mut s.speed[index * n..][..n];
                        pose_speeds(self.arm.links(), &s.turn, dirs, self.speed_slack, speed);
                        s.has_dirs[index] = true;
                    }
                    joints_from_dirs(self.arm, dirs, &mut s.joints);
                    self.counts.poses += 1;
                    kinematics = true;
                }
                let p = &s.joints;
                let (c, capped) = match s.items[k] {
                    Item::Link(i) => {
                        self.counts.link_queries += 1;
                        let max = r + margin + cap;
                        let d = self.world.segment_distance(p[i], p[i + 1], max);
                        (d - r - margin, d >= max)
                    }
                    Item::Pair(i, j) => {
                        self.counts.pair_queries += 1;
                        let v = |n: usize| DVec2::from_array(p[n]);
                        (segment_segment_distance(v(i), v(i + 1), v(j), v(j + 1)) - 2.0 * r - margin, false)
                    }
                };
                slot.store(k, c, capped);
                // NaN counts as a collision too.
                if c.is_nan() || c <= 0.0 {
                    return Err(MotionVerdict::Collision { t });
                }
                s.clear[index * m + k] = c;
            }
        }
        Ok(())
    }
}

impl PlanarArm {
    /// Certified check of the straight joint-space motion from `qa` to `qb`: valid only when
    /// every pose along it is proven free of obstacles (and, with self-collision on, of itself)
    /// and both ends are within the joint limits. See the [module docs](self) for the bounds,
    /// the bisection and its floor.
    ///
    /// # Examples
    /// ```
    /// use pp_geometry::{CertifiedConfig, JointLimits, MotionVerdict, PlanarArm, World2};
    /// use std::f64::consts::PI;
    /// // Five 1 m links; a 1 cm post just off the tip's arc, half way through a π/100 turn.
    /// let arm = PlanarArm::new([0.0, 0.0], &[1.0; 5], JointLimits::All([-PI, PI]), 0.05, false).unwrap();
    /// let mid = PI / 200.0;
    /// let world = World2::builder([-6.0, -6.0, 6.0, 6.0])
    ///     .circle([4.99 * mid.cos(), 4.99 * mid.sin()], 0.01)
    ///     .build()
    ///     .unwrap();
    /// let (qa, qb) = ([0.0; 5], [PI / 100.0, 0.0, 0.0, 0.0, 0.0]);
    /// assert!(arm.motion_valid(&world, &qa, &qb, Some(PI / 100.0))); // both checked poses are free
    /// let check = arm.motion_certified(&world, &qa, &qb, &CertifiedConfig::default());
    /// assert!(matches!(check.verdict, MotionVerdict::Collision { .. })); // the middle one is not
    /// // Far from the post the same turn is certified from its two ends alone.
    /// let (qc, qd) = ([PI / 2.0, 0.0, 0.0, 0.0, 0.0], [PI / 2.0 + PI / 100.0, 0.0, 0.0, 0.0, 0.0]);
    /// let free = arm.motion_certified(&world, &qc, &qd, &CertifiedConfig::default());
    /// assert!(free.is_valid());
    /// assert_eq!((free.counts.poses, free.counts.link_queries), (2, 10));
    /// ```
    pub fn motion_certified(&self, world: &World2, qa: &[f64], qb: &[f64], config: &CertifiedConfig) -> MotionCheck {
        let go = |s: &mut Scratch| {
            let mut run = Run {
                arm: self,
                world,
                qa,
                qb,
                config,
                s,
                counts: ArmCheckCounts::default(),
                identity: false,
                mid_margin: config.margin,
                speed_slack: 0.0,
            };
            let verdict = certify(&mut run);
            MotionCheck { verdict, counts: run.counts }
        };
        // A nested call on the same thread cannot happen (nothing here calls back into user
        // code), but a fresh buffer keeps it correct if it ever did.
        SCRATCH.with(|cell| match cell.try_borrow_mut() {
            Ok(mut s) => go(&mut s),
            Err(_) => go(&mut Scratch::default()),
        })
    }
}

fn certify(run: &mut Run<'_>) -> MotionVerdict {
    let arm = run.arm;
    let n = arm.n_joints();
    let (qa, qb, config) = (run.qa, run.qb, run.config);
    // Finite and ≥ 0, finite and > 0 (NaN fails every comparison), without short circuits.
    let config_ok = (config.margin >= 0.0)
        & (config.margin < f64::INFINITY)
        & (config.min_step > 0.0)
        & (config.min_step < f64::INFINITY)
        & (config.max_queries > 0);
    if qa.len() != n || qb.len() != n {
        return MotionVerdict::BadInput;
    }
    // Both ends finite, and within the limits (as `PlanarArm::within_limits`), in one pass
    // without short circuits.
    let (mut finite, mut within) = (config_ok, true);
    for ((&a, &b), &[lo, hi]) in qa.iter().zip(qb).zip(arm.limits()) {
        finite &= a.is_finite() & b.is_finite();
        within &= (a >= lo) & (a <= hi) & (b >= lo) & (b <= hi);
    }
    if !finite {
        return MotionVerdict::BadInput;
    }
    if !within {
        return MotionVerdict::OutOfLimits;
    }
    match certify_by_ends(run) {
        Ends::Decided(verdict) => return verdict,
        Ends::Bisect(lambda) => return bisect_links(run, &lambda),
        Ends::General => {}
    }
    // The bisection's buffers, emptied only here (a motion decided by its ends never uses them).
    run.s.clear_all();
    let s = &mut *run.s;
    s.joints.resize(n + 1, [0.0; 2]);
    s.delta.extend(qa.iter().zip(qb).map(|(a, b)| (b - a).abs()));
    let max_delta = s.delta.iter().copied().fold(0.0, f64::max);
    let delta = &s.delta;
    // Λ_i = Λ_{i−1} + L_i Σ_{j ≤ i} Δ_j (as in `certify_by_ends`).
    let (mut swept, mut acc) = (0.0, 0.0);
    for (i, (&d, l)) in delta.iter().zip(arm.links()).enumerate() {
        swept += d;
        acc += l * swept;
        s.items.push(Item::Link(i));
        s.lambda.push(acc);
    }
    if arm.self_collision() {
        // prefix[k] = L_0 + … + L_{k−1}, so S(j, i) = prefix[i + 1] − prefix[j].
        s.prefix.push(0.0);
        for l in arm.links() {
            s.prefix.push(s.prefix[s.prefix.len() - 1] + l);
        }
        let prefix = &s.prefix;
        let span = |j: usize, i: usize| prefix[i + 1] - prefix[j];
        for i in 0..n {
            for j in i + 2..n {
                s.items.push(Item::Pair(i, j));
                s.lambda.push((i + 1..=j).map(|k| delta[k] * span(k, j).min(span(i, k - 1))).sum());
            }
        }
    }
    let m = s.items.len();
    let words = m.div_ceil(64);
    // Every item's bit: full words, then the low `m mod 64` bits of the last one.
    s.bit_arena.extend((0..words).map(|w| if m - 64 * w >= 64 { u64::MAX } else { (1u64 << (m - 64 * w)) - 1 }));
    // The bitset of all items is at offset 0 of the arena, and pending for both ends.
    s.pending.extend_from_slice(&s.bit_arena[..words]);
    // Midpoint kinematics (module docs): how far each link's direction turns, and the bound
    // of the half-angle identity's error over at most `depth` levels.
    let s = &mut *run.s;
    let mut turn = 0.0;
    for (a, b) in qa.iter().zip(qb) {
        turn += b - a;
        s.turn.push(turn);
    }
    let a_max = qa.iter().zip(qb).map(|(a, b)| a.abs().max(b.abs())).sum::<f64>();
    let sd = s.delta.iter().sum::<f64>();
    s.accel.resize(n, 0.0);
    link_accels(arm.links(), &s.turn, &mut s.accel);
    run.speed_slack = speed_slack(arm, a_max, sd);
    // Levels of bisection: a piece of level ℓ is split only while 2^−ℓ max_delta ≥ min_step,
    // so ℓ ≤ log2(max_delta / min_step) < its binary exponent + 1.
    let ratio = max_delta / config.min_step;
    // The identity is used down to level IDENTITY_LEVELS only (module docs).
    let depth = if ratio >= 1.0 { f64::from(ratio.log2_floor_bound().min(IDENTITY_LEVELS)) + 3.0 } else { 2.0 };
    if let Some(e) = mid_kinematics_error(arm, a_max, sd, depth) {
        run.identity = true;
        run.mid_margin = config.margin + e;
    } else {
        run.mid_margin = config.margin + end_kinematics_error_bound(arm, a_max);
    }
    run.s.cache.prepare(arm, run.world, config.margin, n, run.s.items.len());
    // Pose 0 is `qa`, pose 1 is `qb`. The far end first: a planner's new state is where most
    // motions collide, and the near end (a tree vertex) is usually remembered anyway.
    let s = &mut *run.s;
    s.clear.resize(2 * s.items.len(), f64::NAN);
    s.dirs.resize(2 * n, [f64::NAN; 2]);
    s.speed.resize(2 * n, f64::INFINITY);
    s.has_dirs.extend([false, false]);
    if let Err(v) = run.end_pose(1).and_then(|()| run.end_pose(0)) {
        return v;
    }
    let (a, b) = (0, 1);
    run.s.queue.push(Piece { a, b, t0: 0.0, t1: 1.0, level: 0, bits: 0 });
    let mut head = 0;
    while let Some(&piece) = run.s.queue.get(head) {
        head += 1;
        let s = &mut *run.s;
        let h = piece.t1 - piece.t0;
        let mut any = false;
        for w in 0..words {
            let mut word = s.bit_arena[piece.bits + w];
            let mut bits = word;
            while bits != 0 {
                let k = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let bound = match s.items[k] {
                    Item::Link(i) => {
                        link_bound(s.lambda[k], s.speed[piece.a * n + i], s.speed[piece.b * n + i], h, s.accel[i])
                    }
                    Item::Pair(..) => s.lambda[k],
                };
                if s.clear[piece.a * m + k] + s.clear[piece.b * m + k] > h * bound {
                    word &= !(1 << (k % 64));
                }
            }
            s.pending[w] = word;
            any |= word != 0;
        }
        if !any {
            continue;
        }
        let tm = 0.5 * (piece.t0 + piece.t1);
        if h * max_delta < config.min_step {
            return MotionVerdict::Unresolved { t: tm };
        }
        let mid = match run.midpoint(tm, 0.5 * h, piece.a, piece.b, piece.level) {
            Ok(p) => p,
            Err(v) => return v,
        };
        let s = &mut *run.s;
        let bits = s.bit_arena.len();
        for w in 0..words {
            let word = s.pending[w];
            s.bit_arena.push(word);
        }
        let level = piece.level + 1;
        s.queue.push(Piece { a: piece.a, b: mid, t0: piece.t0, t1: tm, level, bits });
        s.queue.push(Piece { a: mid, b: piece.b, t0: tm, t1: piece.t1, level, bits });
    }
    MotionVerdict::Valid
}

/// Most joints of [`certify_by_ends`].
const ENDS_JOINTS: usize = 8;

/// What [`certify_by_ends`] found.
enum Ends {
    /// The ends decide the motion.
    Decided(MotionVerdict),
    /// Both ends are free, some link is not certified on the whole segment: bisect
    /// ([`bisect_links`]) from the ends it wrote, with these link bounds `Λ`.
    Bisect([f64; ENDS_JOINTS]),
    /// Not this arm's case (too many joints, self-collision, a tiny budget).
    General,
}

/// Both ends' clearances (index 0: `qa`, 1: `qb`) and, where known, their link directions.
#[derive(Debug, Default)]
struct KnownEnds {
    clear: [[f64; ENDS_JOINTS]; 2],
    dirs: [[[f64; 2]; ENDS_JOINTS]; 2],
    has_dirs: [bool; 2],
    /// The ends' link speed bounds (infinite where the end has no directions).
    speed: [[f64; ENDS_JOINTS]; 2],
    /// For [`bisect_links`]: each link's acceleration bound and the speed slack
    /// ([`link_accels`], [`speed_slack`]).
    accel: [f64; ENDS_JOINTS],
    slack: f64,
}

/// The common case without the bisection's buffers: an arm of at most [`ENDS_JOINTS`] joints
/// without self-collision whose motion is decided by its two ends, a collision at one of them
/// or every link certified on the whole segment (`c_k(0) + c_k(1) > Λ_k`). The same queries,
/// caps, margins and pose table as `end_pose`, on stack arrays. [`Ends::Bisect`] when the
/// motion must be bisected: `certify`'s general path then starts from the ends' values in
/// `run.s.ends`. Inputs already validated by `certify`.
#[inline(never)]
fn certify_by_ends(run: &mut Run<'_>) -> Ends {
    let arm = run.arm;
    let n = arm.n_joints();
    if n > ENDS_JOINTS || arm.self_collision() || run.config.max_queries < 2 * n as u64 {
        return Ends::General;
    }
    #[cfg(test)]
    if tests::FORCE_GENERAL.with(std::cell::Cell::get) {
        return Ends::General;
    }
    let (qa, qb, links) = (run.qa, run.qb, arm.links());
    // Λ_i = Σ_{j ≤ i} Δ_j S(j, i) = Λ_{i−1} + L_i Σ_{j ≤ i} Δ_j (S(j, i) = S(j, i − 1) + L_i):
    // O(n), every term non-negative, so its rounding (a relative `2 n u`) is far inside the
    // margin, as for `certify`'s sum.
    let mut lambda = [0.0; ENDS_JOINTS];
    let (mut swept, mut acc) = (0.0, 0.0);
    for (i, lam) in lambda[..n].iter_mut().enumerate() {
        swept += (qb[i] - qa[i]).abs();
        acc += links[i] * swept;
        *lam = acc;
    }
    let r = arm.link_radius();
    let base_margin = run.config.margin;
    // The kinematics bound of an end, `end_kinematics_error`, with the arm's scale summed once.
    let (total, base) = arm_scale(arm);
    let end_error = |q: &[f64]| {
        let dir_err = sincos_direction_error(n, q.iter().map(|v| v.abs()).sum::<f64>());
        2.0 * (total * dir_err + 4.0 * (n as f64 + 1.0) * U * (base + total))
    };
    let s = &mut *run.s;
    let (cache, known) = (&mut s.cache, &mut s.ends);
    known.has_dirs = [false; 2];
    cache.prepare(arm, run.world, base_margin, n, n);
    // Joint positions of the end being evaluated (written by `joints_from_dirs` before use).
    let mut p = [[0.0; 2]; ENDS_JOINTS + 1];
    // The far end first, as in `certify`.
    for (e, q, t) in [(1, qb, 1.0), (0, qa, 0.0)] {
        let mut slot = cache.lookup(q);
        let mut kinematics = false;
        let dirs = &mut known.dirs[e];
        let mut margin = f64::NAN;
        // From the tip down: the distal links sweep the most and collide the most, so a
        // colliding end is found sooner (the order changes no verdict).
        for k in (0..n).rev() {
            // The far end's query is capped at Λ; the near end's at what the whole-segment
            // test still needs given the far end's value, `Λ − c(qb)` (a value at that cap
            // certifies the link on the whole segment, and a link left to bisect has an exact
            // value below it, as with the cap Λ).
            let cap = if e == 1 { lambda[k] } else { (lambda[k] - known.clear[1][k]).max(0.0) } + CAP_SLACK;
            let c = if let Some(remembered) = slot.serves(k, cap) {
                remembered
            } else {
                if !kinematics {
                    margin = base_margin + end_error(q);
                    sincos_dirs(q, &mut dirs[..n]);
                    joints_from_dirs(arm, &dirs[..n], &mut p[..=n]);
                    run.counts.poses += 1;
                    kinematics = true;
                    known.has_dirs[e] = true;
                }
                run.counts.link_queries += 1;
                let max = r + margin + cap;
                let d = run.world.segment_distance(p[k], p[k + 1], max);
                let c = d - r - margin;
                slot.store(k, c, d >= max);
                c
            };
            // NaN counts as a collision too.
            if c.is_nan() || c <= 0.0 {
                return Ends::Decided(MotionVerdict::Collision { t });
            }
            known.clear[e][k] = c;
        }
    }
    if (0..n).all(|k| known.clear[0][k] + known.clear[1][k] > lambda[k]) {
        return Ends::Decided(MotionVerdict::Valid);
    }
    // Some link is not certified by Λ: the speed bounds (module docs), computed only now,
    // from the directions of the ends that have them.
    let (mut turn, mut accel) = ([0.0; ENDS_JOINTS], [0.0; ENDS_JOINTS]);
    let (mut turned, mut a_max) = (0.0, 0.0);
    for i in 0..n {
        turned += qb[i] - qa[i];
        turn[i] = turned;
        a_max += qa[i].abs().max(qb[i].abs());
    }
    link_accels(links, &turn[..n], &mut accel[..n]);
    // `swept` is Σ |qb_j − qa_j|.
    let slack = speed_slack(arm, a_max, swept);
    for e in 0..2 {
        known.speed[e] = [f64::INFINITY; ENDS_JOINTS];
        if known.has_dirs[e] {
            pose_speeds(links, &turn[..n], &known.dirs[e][..n], slack, &mut known.speed[e][..n]);
        }
    }
    (known.accel, known.slack) = (accel, slack);
    let certified = |k: usize| {
        let bound = link_bound(lambda[k], known.speed[0][k], known.speed[1][k], 1.0, accel[k]);
        known.clear[0][k] + known.clear[1][k] > bound
    };
    if (0..n).all(certified) { Ends::Decided(MotionVerdict::Valid) } else { Ends::Bisect(lambda) }
}

/// A sub-segment of [`bisect_links`]: its end poses (indices into `Scratch::link_clear` and
/// `link_dirs`), its ends in `t`, its level (`t1 − t0 = 2^−level`) and the links still to
/// certify on it (bit `k`: link `k`).
#[derive(Debug, Clone, Copy)]
struct LinkPiece {
    a: usize,
    b: usize,
    level: u32,
    links: u32,
    t0: f64,
    t1: f64,
}

/// The bisection of `certify`'s general path for the case of [`certify_by_ends`] (at most
/// [`ENDS_JOINTS`] joints, links only), from the ends it wrote to `run.s.ends` and its bounds
/// `lambda`: the same pieces in the same breadth-first order, the same queries with the same
/// caps and margins, the same midpoint kinematics (the same floating-point operations in the
/// same order), so the same verdict and counts; without the general path's item list, bitsets,
/// per-level factor tables and clearance matrix. Pieces are taken level by level (breadth
/// first), so one level's half-angle factors are kept at a time, on the stack.
#[inline(never)]
fn bisect_links(run: &mut Run<'_>, lambda: &[f64; ENDS_JOINTS]) -> MotionVerdict {
    let arm = run.arm;
    let n = arm.n_joints();
    let (qa, qb, config, world) = (run.qa, run.qb, run.config, run.world);
    let links = arm.links();
    // As the general path: the largest joint change, how far each link's direction turns,
    // and the sums of the kinematics bound (the same operations in the same order).
    let (mut max_delta, mut sd, mut a_max, mut acc) = (0.0f64, 0.0, 0.0, 0.0);
    let mut turn = [0.0; ENDS_JOINTS];
    for i in 0..n {
        let d = (qb[i] - qa[i]).abs();
        max_delta = max_delta.max(d);
        sd += d;
        a_max += qa[i].abs().max(qb[i].abs());
        acc += qb[i] - qa[i];
        turn[i] = acc;
    }
    let ratio = max_delta / config.min_step;
    let depth = if ratio >= 1.0 { f64::from(ratio.log2_floor_bound().min(IDENTITY_LEVELS)) + 3.0 } else { 2.0 };
    let (identity, margin) = match mid_kinematics_error(arm, a_max, sd, depth) {
        Some(e) => (true, config.margin + e),
        None => (false, config.margin + end_kinematics_error_bound(arm, a_max)),
    };
    let r = arm.link_radius();
    let s = &mut *run.s;
    s.link_clear.clear();
    s.link_dirs.clear();
    s.link_queue.clear();
    let known = &s.ends;
    s.link_speed.clear();
    s.link_clear.extend_from_slice(&known.clear);
    s.link_dirs.extend_from_slice(&known.dirs);
    s.link_speed.extend_from_slice(&known.speed);
    let (accel, slack) = (known.accel, known.slack);
    let mut end_dirs = known.has_dirs;
    // The half-angle factors `1 / (2 cos(φ/2))` of the level being processed (NaN where the
    // link's direction is taken from sin and cos), and the cosines they came from.
    let (mut ready, mut cos, mut k) = (None::<u32>, [f64::NAN; ENDS_JOINTS], [f64::NAN; ENDS_JOINTS]);
    let all = (1u32 << n) - 1;
    s.link_queue.push(LinkPiece { a: 0, b: 1, level: 0, links: all, t0: 0.0, t1: 1.0 });
    let mut head = 0;
    while let Some(&piece) = s.link_queue.get(head) {
        head += 1;
        let h = piece.t1 - piece.t0;
        let (ia, ib) = (piece.a, piece.b);
        let (ca, cb) = (&s.link_clear[ia], &s.link_clear[ib]);
        let (va, vb) = (&s.link_speed[ia], &s.link_speed[ib]);
        let mut pending = 0u32;
        let mut bits = piece.links;
        while bits != 0 {
            let j = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            // Pending unless certified (NaN clearances are never stored; a NaN sum would stay).
            let certified = ca[j] + cb[j] > h * link_bound(lambda[j], va[j], vb[j], h, accel[j]);
            if !certified {
                pending |= 1 << j;
            }
        }
        if pending == 0 {
            continue;
        }
        let tm = 0.5 * (piece.t0 + piece.t1);
        if h * max_delta < config.min_step {
            return MotionVerdict::Unresolved { t: tm };
        }
        if run.counts.queries() + u64::from(pending.count_ones()) > config.max_queries {
            return MotionVerdict::BudgetExhausted;
        }
        // The ends' directions, from sin and cos where `certify_by_ends` did not need them.
        for e in [ia, ib] {
            if e < 2 && !end_dirs[e] {
                sincos_dirs(if e == 0 { qa } else { qb }, &mut s.link_dirs[e][..n]);
                pose_speeds(links, &turn[..n], &s.link_dirs[e][..n], slack, &mut s.link_speed[e][..n]);
                end_dirs[e] = true;
            }
        }
        // This level's factors (levels never decrease: breadth first), as `half_factors`.
        while ready != Some(piece.level) {
            let l = ready.map_or(0, |l| l + 1);
            // Exact: a power of two.
            let hl = 0.5f64.powi(i32::try_from(l).unwrap_or(i32::MAX));
            for i in 0..n {
                let half = 0.5 * hl * turn[i];
                let c = if !identity || half.abs() > FRAC_PI_4 || l > IDENTITY_LEVELS {
                    f64::NAN
                } else {
                    half_cos(if l > 0 { cos[i] } else { f64::NAN }, half)
                };
                cos[i] = c;
                k[i] = 0.5 / c;
            }
            ready = Some(l);
        }
        // The midpoint's directions and joints, up to the last pending link (the pieces below
        // it certify a subset of these links, so they read no direction past it).
        let last = (31 - pending.leading_zeros()) as usize;
        let (da, db) = (&s.link_dirs[ia], &s.link_dirs[ib]);
        let mut dirs = [[0.0; 2]; ENDS_JOINTS];
        let mut p = [[0.0; 2]; ENDS_JOINTS + 1];
        let mut at = arm.base();
        p[0] = at;
        for i in 0..=last {
            let u = mid_dir(da[i], db[i], k[i], qa, qb, tm, i);
            dirs[i] = u;
            at = [at[0] + links[i] * u[0], at[1] + links[i] * u[1]];
            p[i + 1] = at;
        }
        let mut speed = [f64::INFINITY; ENDS_JOINTS];
        pose_speeds(links, &turn[..=last], &dirs[..=last], slack, &mut speed[..=last]);
        run.counts.poses += 1;
        let half_h = 0.5 * h;
        let (ca, cb) = (&s.link_clear[ia], &s.link_clear[ib]);
        let (va, vb) = (&s.link_speed[ia], &s.link_speed[ib]);
        let mut clear = [0.0; ENDS_JOINTS];
        let mut bits = pending;
        while bits != 0 {
            let j = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            // As `midpoint`: the children pass once c(mid) ≥ h B − c(end) for each child's
            // bound B (length h, its own ends' speeds).
            let below = half_h * link_bound(lambda[j], va[j], speed[j], half_h, accel[j]) - ca[j];
            let above = half_h * link_bound(lambda[j], speed[j], vb[j], half_h, accel[j]) - cb[j];
            let cap = below.max(above).max(0.0) + CAP_SLACK;
            run.counts.link_queries += 1;
            let c = world.segment_distance(p[j], p[j + 1], r + margin + cap) - r - margin;
            // NaN counts as a collision too.
            if c.is_nan() || c <= 0.0 {
                return MotionVerdict::Collision { t: tm };
            }
            clear[j] = c;
        }
        let mid = s.link_clear.len();
        s.link_clear.push(clear);
        s.link_dirs.push(dirs);
        s.link_speed.push(speed);
        let level = piece.level + 1;
        s.link_queue.push(LinkPiece { a: piece.a, b: mid, level, links: pending, t0: piece.t0, t1: tm });
        s.link_queue.push(LinkPiece { a: mid, b: piece.b, level, links: pending, t0: tm, t1: piece.t1 });
    }
    MotionVerdict::Valid
}

#[cfg(test)]
mod tests {
    use super::*;

    thread_local! {
        /// Makes [`certify_by_ends`] leave every motion to the general path (tests only).
        pub(super) static FORCE_GENERAL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }

    /// [`certify_by_ends`] with [`bisect_links`] against the general path (ends by `end_pose`,
    /// bisection with item bitsets and factor tables), each check with a cold pose table (two
    /// worlds with the same obstacles, used in turn): random link-only arms of 1 to 8 joints,
    /// random obstacles near the arm, segments from 0.01 to 3 rad, default and tight configs
    /// (floor, budget, margin). The verdicts are equal, and so are the counts unless an end
    /// collides (the ends are then evaluated in another order).
    #[test]
    fn link_bisection_matches_the_general_path() {
        let mut next = crate::unit_stream(0x9e37_79b9_7f4a_7c15);
        let configs = [
            CertifiedConfig::default(),
            CertifiedConfig { min_step: 0.02, ..CertifiedConfig::default() },
            CertifiedConfig { max_queries: 40, ..CertifiedConfig::default() },
            CertifiedConfig { margin: 0.02, ..CertifiedConfig::default() },
        ];
        let (mut bisected, mut kinds) = (0, [0usize; 4]);
        for case in 0..800 {
            let n = 1 + case % 8;
            let links: Vec<f64> = (0..n).map(|_| 0.2 + next()).collect();
            let reach: f64 = links.iter().sum();
            let arm =
                PlanarArm::new([0.0, 0.0], &links, crate::JointLimits::All([-7.0, 7.0]), 0.08 * next(), false).unwrap();
            let mut b = World2::builder([-10.0, -10.0, 10.0, 10.0]);
            for _ in 0..1 + case % 5 {
                let (a, d) = (std::f64::consts::TAU * next(), reach * (0.3 + 0.8 * next()));
                let (x, y) = (d * a.cos(), d * a.sin());
                let w = 0.02 + 0.3 * next();
                b = match case % 3 {
                    0 => b.rect([x - w, y - w], [x + w, y + 0.5 * w]),
                    1 => b.circle([x, y], w),
                    _ => b.polygon(&[[x - w, y], [x + w, y - w], [x, y + w]]),
                };
            }
            let (fast_world, general_world) = (b.clone().build().unwrap(), b.build().unwrap());
            for seg in 0..40 {
                let size = [0.01, 0.13, 0.4, 1.0, 3.0][seg % 5];
                let qa: Vec<f64> = (0..n).map(|_| 6.0 * next() - 3.0).collect();
                let qb: Vec<f64> = qa.iter().map(|q| q + size * (2.0 * next() - 1.0)).collect();
                let config = &configs[seg % configs.len()];
                let fast = arm.motion_certified(&fast_world, &qa, &qb, config);
                FORCE_GENERAL.with(|f| f.set(true));
                let general = arm.motion_certified(&general_world, &qa, &qb, config);
                FORCE_GENERAL.with(|f| f.set(false));
                assert_eq!(fast.verdict, general.verdict, "case {case} seg {seg}: {qa:?} -> {qb:?}");
                let end_hit = matches!(fast.verdict, MotionVerdict::Collision { t } if t == 0.0 || t == 1.0);
                if !end_hit {
                    assert_eq!(fast.counts, general.counts, "case {case} seg {seg}: {:?}", fast.verdict);
                }
                bisected += usize::from(fast.counts.poses > 2);
                kinds[match fast.verdict {
                    MotionVerdict::Valid => 0,
                    MotionVerdict::Collision { .. } => 1,
                    MotionVerdict::Unresolved { .. } => 2,
                    _ => 3,
                }] += 1;
            }
        }
        // Not vacuous: many bisections, and every kind of verdict.
        assert!(bisected > 1000 && kinds.iter().all(|&k| k > 20), "{bisected} bisected, verdicts {kinds:?}");
    }

    /// Walks bisection chains the way the check does (half-angle factors per level, each
    /// midpoint the bisector of its piece's ends) down to level 40, and compares every direction
    /// with sin and cos of its angle: within the proven bound `E_mid`, which is itself tiny.
    #[test]
    fn midpoint_directions_stay_within_the_bound() {
        let mut next = crate::unit_stream(0x2545_f491_4f6c_dd1d);
        let mut worst = 0.0f64;
        for _ in 0..200 {
            // One link whose angle runs from θ0 to θ0 + D, |D| ≤ π/2 (the identity's range at
            // level 0), |θ| up to 20 (seven joints near ±π).
            let theta0 = 40.0 * next() - 20.0;
            let turn = (next() - 0.5) * std::f64::consts::PI;
            let (a, sd, n, depth) = (theta0.abs() + (theta0 + turn).abs(), turn.abs(), 1usize, 42.0);
            let e_mid =
                2.0 * FRAC_PI_2 * (sincos_direction_error(n, a) + depth * ((n as f64 + 4.0) * U * sd + 19.0 * U));
            assert!(e_mid < 1e-12, "{e_mid}");
            let dir = |t: f64| {
                let (s, c) = (theta0 + t * turn).sin_cos();
                [c, s]
            };
            let (mut t0, mut t1, mut u0, mut u1) = (0.0, 1.0, dir(0.0), dir(1.0));
            let mut prev = f64::NAN;
            for level in 0..40 {
                let h = 0.5f64.powi(level);
                let c = half_cos(prev, 0.5 * h * turn);
                prev = c;
                let tm = 0.5 * (t0 + t1);
                let um = bisect_dir(u0, u1, 0.5 / c);
                let exact = dir(tm);
                let err = (um[0] - exact[0]).hypot(um[1] - exact[1]);
                // `exact` carries its own sin/cos rounding (E0), hence the bound plus E0.
                assert!(err <= e_mid + sincos_direction_error(n, a), "level {level}: {err} > {e_mid}");
                worst = worst.max(err);
                if next() < 0.5 {
                    (t1, u1) = (tm, um);
                } else {
                    (t0, u0) = (tm, um);
                }
            }
        }
        assert!(worst > 0.0 && worst < 1e-13, "{worst}");
    }

    /// The pose table grows from 64 to its most slots as poses are stored, keeping them: a found
    /// pose always carries its own values (never another pose's), the poses of the last
    /// stores are all found, and a new world starts small and empty again.
    #[test]
    fn pose_cache_grows_and_keeps_its_poses() {
        let arm =
            PlanarArm::new([0.0, 0.0], &[1.0, 1.0, 1.0], crate::JointLimits::All([-4.0, 4.0]), 0.05, false).unwrap();
        let world = World2::builder([-5.0, -5.0, 5.0, 5.0]).build().unwrap();
        let mut cache = PoseCache::default();
        let pose = |k: usize| [k as f64 * 1e-3, 0.5, -(k as f64) * 7e-4];
        let m = 3;
        for k in 0..3000 {
            let slot = cache.slot(&arm, &world, 1e-9, &pose(k), m);
            assert!(slot.value[0].is_nan(), "pose {k} is new");
            slot.value[0] = k as f64;
            slot.value[2] = -(k as f64);
        }
        assert_eq!(cache.size, CACHE_MAX_POSES);
        let mut found = 0;
        for k in 0..3000 {
            if let Some(v) = cache.peek(&pose(k)) {
                assert_eq!((v[0], v[1].is_nan(), v[2]), (k as f64, true, -(k as f64)));
                found += 1;
            }
        }
        assert!(cache.peek(&pose(2999)).is_some());
        assert!(found >= CACHE_MAX_POSES / 2, "{found}");
        // Growth moves poses: the poses held at 64 slots are all held after a growth,
        // unless a later pose took the slot.
        let mut small = PoseCache::default();
        for k in 0..128 {
            small.slot(&arm, &world, 1e-9, &pose(k), m).value[0] = k as f64;
        }
        assert_eq!(small.size, CACHE_MIN_POSES);
        let kept: Vec<usize> = (0..128).filter(|&k| small.peek(&pose(k)).is_some()).collect();
        assert!(kept.len() > 30, "{}", kept.len());
        // 128 stored: the next store grows the table to 256.
        for k in 128..140 {
            small.slot(&arm, &world, 1e-9, &pose(k), m).value[0] = k as f64;
        }
        assert_eq!(small.size, 4 * CACHE_MIN_POSES);
        let later: Vec<usize> = (128..140).collect();
        for &k in &kept {
            let taken = later.iter().any(|&l| cache_hash(&pose(l)) % 256 == cache_hash(&pose(k)) % 256);
            assert_eq!(small.peek(&pose(k)).map(|v| v[0]), if taken { None } else { Some(k as f64) }, "pose {k}");
        }
        let other = World2::builder([-5.0, -5.0, 5.0, 5.0]).build().unwrap();
        assert!(small.slot(&arm, &other, 1e-9, &pose(kept[0]), m).value[0].is_nan());
        assert_eq!(small.size, CACHE_MIN_POSES);
    }

    /// The speed bounds (module docs, "Speed bounds") against the motion itself: random arms
    /// of 1 to 8 links and segments of 0.01 to 3 rad; on pieces `[t0, t1]` of lengths 1 to
    /// 1e-4, every point of every link (nine per link) moves from `t0` to `t` (a third of the
    /// way, and `t1`) by at most `(t − t0) B`, `B` the piece's bound from its two ends' speeds
    /// (exact kinematics of the pieces' ends, as `f64` sin and cos give them). And the bound is
    /// tight: some displacement reaches 99.9 % of it, so a bound 0.1 % smaller fails.
    #[test]
    fn link_speed_bounds_hold_along_segments() {
        let mut next = crate::unit_stream(0x5851_f42d_4c95_7f2d);
        let mut tightest = 0.0f64;
        for case in 0..400 {
            let n = 1 + case % 8;
            let links: Vec<f64> = (0..n).map(|_| 0.2 + next()).collect();
            let arm = PlanarArm::new([0.3, -0.2], &links, crate::JointLimits::All([-7.0, 7.0]), 0.05, false).unwrap();
            let size = [0.01, 0.1, 0.5, 1.0, 3.0][case % 5];
            let qa: Vec<f64> = (0..n).map(|_| 6.0 * next() - 3.0).collect();
            // Some segments move one joint only (a rigid turn of the links beyond it).
            let only = (case % 3 == 0).then(|| case / 3 % n);
            let qb: Vec<f64> = qa
                .iter()
                .enumerate()
                .map(|(j, q)| q + if only.is_none_or(|o| o == j) { size * (2.0 * next() - 1.0) } else { 0.0 })
                .collect();
            let (mut turn, mut acc, mut a_max, mut lambda, mut swept) = (vec![0.0; n], 0.0, 0.0, vec![0.0; n], 0.0);
            for j in 0..n {
                acc += qb[j] - qa[j];
                turn[j] = acc;
                a_max += qa[j].abs().max(qb[j].abs());
                swept += (qb[j] - qa[j]).abs();
                lambda[j] = if j == 0 { 0.0 } else { lambda[j - 1] } + links[j] * swept;
            }
            let mut accel = vec![0.0; n];
            link_accels(&links, &turn, &mut accel);
            let slack = speed_slack(&arm, a_max, swept);
            let pose = |t: f64| -> Vec<f64> { qa.iter().zip(&qb).map(|(a, b)| a + t * (b - a)).collect() };
            let points = |q: &[f64]| {
                let mut dirs = vec![[0.0; 2]; n];
                sincos_dirs(q, &mut dirs);
                let mut joints = vec![[0.0; 2]; n + 1];
                joints_from_dirs(&arm, &dirs, &mut joints);
                let pts: Vec<Vec<[f64; 2]>> = (0..n)
                    .map(|i| {
                        let (a, b) = (joints[i], joints[i + 1]);
                        (0..9)
                            .map(|k| f64::from(k) / 8.0)
                            .map(|f| [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])])
                            .collect()
                    })
                    .collect();
                (dirs, pts)
            };
            for h in [1.0, 0.5, 0.1, 1e-2, 1e-3, 1e-4] {
                let t0 = (1.0 - h) * next();
                let t1 = t0 + h;
                let ((d0, p0), (d1, _)) = (points(&pose(t0)), points(&pose(t1)));
                let (mut v0, mut v1) = (vec![0.0; n], vec![0.0; n]);
                pose_speeds(&links, &turn, &d0, slack, &mut v0);
                pose_speeds(&links, &turn, &d1, slack, &mut v1);
                for t in [t0 + h / 3.0, t1] {
                    let (_, pt) = points(&pose(t));
                    for i in 0..n {
                        let bound = link_bound(lambda[i], v0[i], v1[i], h, accel[i]);
                        for (x, y) in p0[i].iter().zip(&pt[i]) {
                            let moved = (y[0] - x[0]).hypot(y[1] - x[1]);
                            let allowed = (t - t0) * bound;
                            assert!(
                                moved <= allowed * (1.0 + 1e-9) + 1e-12,
                                "case {case} h {h} link {i}: {moved} > {allowed}"
                            );
                            if allowed > 1e-9 {
                                tightest = tightest.max(moved / allowed);
                            }
                        }
                    }
                }
            }
        }
        assert!(tightest > 0.999, "the bound is never approached: {tightest}");
    }

    #[test]
    fn log2_floor_bound_brackets_log2() {
        for x in [1.0, 1.5, 2.0, 3.99, 4.0, 1e6, 1e300] {
            let f = f64::from(x.log2_floor_bound());
            assert!(f <= x.log2() && x.log2() < f + 1.0, "{x}");
        }
        assert_eq!(f64::INFINITY.log2_floor_bound(), 1024);
    }
}
