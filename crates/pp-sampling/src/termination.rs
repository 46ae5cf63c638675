//! When a planner stops: one termination condition for every planner, as OMPL's
//! `PlannerTerminationCondition`.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// A user callback polled by the planners: returning `true` asks the planner to stop.
///
/// Polled together with the clock (every 32nd loop step), so it should be cheap. Two callbacks
/// compare equal when they are the same `Arc`.
///
/// # Examples
/// ```
/// use pp_sampling::StopCallback;
/// let never = StopCallback::new(|| false);
/// assert!(!never.should_stop());
/// assert_eq!(never, never.clone());
/// ```
#[derive(Clone)]
pub struct StopCallback(Arc<dyn Fn() -> bool + Send + Sync>);

impl StopCallback {
    /// Wraps `f`; the planner stops once `f()` returns `true`.
    pub fn new(f: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        Self(Arc::new(f))
    }

    /// Calls the callback.
    pub fn should_stop(&self) -> bool {
        (self.0)()
    }
}

impl fmt::Debug for StopCallback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("StopCallback(..)")
    }
}

impl PartialEq for StopCallback {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// When a planner stops, whichever condition comes first:
///
/// - `max_iterations` iterations ran (what an iteration is depends on the planner: a sample
///   drawn, or an edge taken from BIT*'s queue); this is also the memory cap, since every
///   planner adds at most a bounded number of vertices per iteration;
/// - `max_time` of wall-clock time passed;
/// - the best solution costs at most `cost_threshold` (as OMPL's optimisation objective's
///   cost threshold; a path is "good enough");
/// - the `cancel` flag was set (from another thread);
/// - the `callback` returned `true`.
///
/// The iteration count and the cost are compared on every step; the clock, the flag and the
/// callback are read on every 32nd step, so a run overshoots `max_time` by at most 32 steps.
/// The anytime planners (RRT*, Informed RRT*, BIT*, ABIT*) run until one of these holds and
/// return their best path; RRT and RRT-Connect also stop at their first solution.
///
/// Only an iteration cap makes a run reproducible: a time budget depends on the machine.
///
/// # Examples
/// ```
/// use pp_sampling::Termination;
/// use std::sync::{Arc, atomic::AtomicBool};
/// use std::time::Duration;
/// let flag = Arc::new(AtomicBool::new(false));
/// let t = Termination::iterations(5_000)
///     .with_time(Duration::from_millis(100))
///     .with_cost_threshold(12.5)
///     .with_cancel(flag.clone());
/// assert_eq!(t.max_iterations, 5_000);
/// assert_eq!(t.max_time, Some(Duration::from_millis(100)));
/// assert_eq!(t.cost_threshold, Some(12.5));
/// assert!(t.cancel.is_some() && t.callback.is_none());
/// ```
#[derive(Debug, Clone)]
pub struct Termination {
    /// Most iterations (a sample drawn; for BIT* and ABIT*, an edge taken from the queue).
    pub max_iterations: u64,
    /// Wall-clock budget (`None`: no limit).
    pub max_time: Option<Duration>,
    /// Stop once the best solution costs at most this much (`None`: never good enough).
    pub cost_threshold: Option<f64>,
    /// Stop once this flag is `true` (`None`: no flag).
    pub cancel: Option<Arc<AtomicBool>>,
    /// Stop once this callback returns `true` (`None`: no callback).
    pub callback: Option<StopCallback>,
}

/// Equal when the limits are equal and the flag and callback are the same objects.
impl PartialEq for Termination {
    fn eq(&self, other: &Self) -> bool {
        let same_flag = match (&self.cancel, &other.cancel) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        self.max_iterations == other.max_iterations
            && self.max_time == other.max_time
            && self.cost_threshold == other.cost_threshold
            && same_flag
            && self.callback == other.callback
    }
}

impl Termination {
    /// Only an iteration cap (reproducible runs).
    pub fn iterations(max_iterations: u64) -> Self {
        Self { max_iterations, max_time: None, cost_threshold: None, cancel: None, callback: None }
    }

    /// A time budget with the iteration cap `u64::MAX`.
    ///
    /// # Examples
    /// ```
    /// let t = pp_sampling::Termination::time(std::time::Duration::from_secs(1));
    /// assert_eq!(t.max_iterations, u64::MAX);
    /// ```
    pub fn time(max_time: Duration) -> Self {
        Self { max_time: Some(max_time), ..Self::iterations(u64::MAX) }
    }

    /// The same condition with a time budget.
    #[must_use]
    pub fn with_time(mut self, max_time: Duration) -> Self {
        self.max_time = Some(max_time);
        self
    }

    /// The same condition with an iteration cap.
    #[must_use]
    pub fn with_iterations(mut self, max_iterations: u64) -> Self {
        self.max_iterations = max_iterations;
        self
    }

    /// The same condition with a cost threshold.
    #[must_use]
    pub fn with_cost_threshold(mut self, cost: f64) -> Self {
        self.cost_threshold = Some(cost);
        self
    }

    /// The same condition with a cancel flag.
    #[must_use]
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The same condition with a stop callback.
    #[must_use]
    pub fn with_callback(mut self, callback: StopCallback) -> Self {
        self.callback = Some(callback);
        self
    }

    /// The default of the planners that stop at their first solution (RRT, RRT-Connect):
    /// 1 000 000 iterations or 10 s.
    pub fn default_first_solution() -> Self {
        Self::iterations(1_000_000).with_time(Duration::from_secs(10))
    }

    /// The default of the anytime planners (RRT*, Informed RRT*, BIT*, ABIT*): 1 000 000
    /// iterations or 1 s, whichever comes first.
    pub fn default_anytime() -> Self {
        Self::iterations(1_000_000).with_time(Duration::from_secs(1))
    }

    pub(crate) fn validate(&self) -> Result<(), crate::SamplingError> {
        if let Some(c) = self.cost_threshold
            && c.is_nan()
        {
            return Err(crate::SamplingError::InvalidParameter {
                name: "cost_threshold",
                value: c,
                expected: "not NaN",
            });
        }
        Ok(())
    }
}

/// A running [`Termination`]: the clock started at the planner's call.
pub(crate) struct Budget<'t> {
    started: Instant,
    termination: &'t Termination,
    calls: std::cell::Cell<u32>,
    stopped: std::cell::Cell<bool>,
}

impl<'t> Budget<'t> {
    pub(crate) fn new(termination: &'t Termination) -> Self {
        Self {
            started: Instant::now(),
            termination,
            calls: std::cell::Cell::new(0),
            stopped: std::cell::Cell::new(false),
        }
    }

    /// Whether iteration `it` (0-based) may run. The clock, the flag and the callback are read
    /// on every 32nd call (not every 32nd iteration: BIT* may loop over batches without
    /// counting an iteration). Once false, stays false.
    #[inline]
    pub(crate) fn allows(&self, it: u64) -> bool {
        if self.stopped.get() {
            return false;
        }
        if it >= self.termination.max_iterations {
            self.stopped.set(true);
            return false;
        }
        let calls = self.calls.get();
        self.calls.set(calls.wrapping_add(1));
        if calls.is_multiple_of(32) && self.external_stop() {
            self.stopped.set(true);
            return false;
        }
        true
    }

    fn external_stop(&self) -> bool {
        let t = self.termination;
        t.max_time.is_some_and(|m| self.started.elapsed() >= m)
            || t.cancel.as_ref().is_some_and(|f| f.load(Ordering::Relaxed))
            || t.callback.as_ref().is_some_and(StopCallback::should_stop)
    }

    /// Whether a solution of cost `cost` is good enough to stop.
    #[inline]
    pub(crate) fn cost_reached(&self, cost: f64) -> bool {
        self.termination.cost_threshold.is_some_and(|c| cost <= c)
    }

    pub(crate) fn elapsed_us(&self) -> u64 {
        self.started.elapsed().as_micros() as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_condition_stops_the_budget() {
        let t = Termination::iterations(3);
        let b = Budget::new(&t);
        assert!(b.allows(0) && b.allows(2) && !b.allows(3));
        assert!(!b.allows(0), "once stopped, stays stopped");

        let flag = Arc::new(AtomicBool::new(false));
        let t = Termination::iterations(u64::MAX).with_cancel(flag.clone());
        let b = Budget::new(&t);
        assert!(b.allows(0));
        flag.store(true, Ordering::Relaxed);
        assert!((1..40).any(|i| !b.allows(i)), "the flag is read within 32 calls");

        let t = Termination::iterations(u64::MAX).with_callback(StopCallback::new(|| true));
        assert!(!Budget::new(&t).allows(0));

        let t = Termination::time(Duration::ZERO);
        assert!(!Budget::new(&t).allows(0));

        let t = Termination::iterations(10).with_cost_threshold(5.0);
        let b = Budget::new(&t);
        assert!(b.cost_reached(5.0) && !b.cost_reached(5.1));
        assert!(!Budget::new(&Termination::iterations(1)).cost_reached(0.0));
        assert!(Termination::iterations(1).with_cost_threshold(f64::NAN).validate().is_err());
    }
}
