//! Path shortcutting with the planner's own checker, on pp-geometry's generic shortcutter.

use crate::{Checker, SamplingError, StatePath, StateSpace, certify};
use pp_geometry::{ShortcutConfig, ShortcutStats, shortcut_random};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Shortens `path` by random shortcutting (Geraerts & Overmars 2007, via
/// [`pp_geometry::shortcut_random`]): every new edge is re-validated with
/// [`StateSpace::motion_valid`], so the result is as valid as the planner's own edges. Seeded:
/// the same inputs give the same path. The ends are kept; the cost never increases. Before it
/// is returned, the result is re-checked state by state (bounds included) and edge by edge,
/// in release builds too; those checks are added to the returned
/// [`ShortcutStats::validity_checks`].
///
/// # Errors
/// [`SamplingError::UncertifiedPath`] if the result fails that re-check: either the input path
/// was not valid in `space` to begin with, or a bug.
///
/// # Complexity
/// `config.iterations` attempts, each at most 3 motion checks and O(path length) work.
///
/// # Examples
/// ```
/// use pp_geometry::{ShortcutConfig, World2};
/// use pp_sampling::{DiscSpace, StatePath, shortcut};
/// let world = World2::builder([0.0, 0.0, 10.0, 10.0]).rect([4.0, 0.0], [6.0, 6.0]).build().unwrap();
/// let space = DiscSpace::new(&world, 0.2).unwrap();
/// let zigzag = vec![[1.0, 1.0], [1.0, 9.0], [3.0, 7.5], [5.0, 9.0], [7.0, 7.5], [9.0, 9.0], [9.0, 1.0]];
/// let path = StatePath::from_states(&space, zigzag);
/// let (short, _stats) = shortcut(&space, &path, &ShortcutConfig::default(), 7).unwrap();
/// assert!(short.cost < path.cost);
/// assert!(short.states.windows(2).all(|e| world.segment_valid(e[0], e[1], 0.2)));
/// ```
pub fn shortcut<const D: usize, S: StateSpace<D> + ?Sized>(
    space: &S,
    path: &StatePath<D>,
    config: &ShortcutConfig,
    seed: u64,
) -> Result<(StatePath<D>, ShortcutStats), SamplingError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (states, mut stats) = shortcut_random(&path.states, |a, b| space.motion_valid(a, b), &mut rng, config);
    let short = StatePath::from_states(space, states);
    if let (Some(first), Some(last)) = (path.states.first(), path.states.last()) {
        let mut check = Checker::new(space);
        certify("shortcut", &mut check, &short, first, last)?;
        stats.validity_checks += check.checks as usize;
    }
    Ok((short, stats))
}
