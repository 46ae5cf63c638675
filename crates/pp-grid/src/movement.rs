//! Movement models: which neighbours a cell has and what a step costs.
//!
//! ```text
//! 2D, Eight, no corner cutting (the Moving AI / GPPC rule):
//!   a diagonal step (x,y) → (x+dx,y+dy) needs (x+dx,y) and (x,y+dy) free.
//! 3D, no cutting (the Moving AI voxel rule):
//!   a step s → t needs every voxel of the bounding box of s and t free.
//! cost(s → t) = |t − s|₂ · cost(t)      (cost(t) ∈ 1..=255, 1 when the grid has no costs)
//! ```

use std::f64::consts::SQRT_2;

/// √3, the length of a corner step in 3D.
pub const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// Neighbourhoods of a 2D cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Connectivity2 {
    /// Up, down, left, right.
    Four,
    /// The four orthogonal neighbours and the four diagonal ones (the default).
    #[default]
    Eight,
}

/// How an agent moves on a [`crate::Grid2`].
///
/// The default is the Moving AI benchmark rule: 8-connected, diagonal length √2,
/// no corner cutting.
///
/// ```
/// use pp_grid::{Connectivity2, Movement2};
/// let m = Movement2::default();
/// assert_eq!(m.connectivity, Connectivity2::Eight);
/// assert!(!m.corner_cutting);
/// assert_eq!(Movement2::FOUR.connectivity, Connectivity2::Four);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Movement2 {
    /// Which neighbours a cell has. Default: [`Connectivity2::Eight`].
    pub connectivity: Connectivity2,
    /// Whether a diagonal step may pass a blocked orthogonal neighbour. Default: `false`
    /// (a diagonal needs both orthogonal neighbours free, as Moving AI and GPPC).
    /// With `true` a diagonal needs at least one of them free (never squeezes between two
    /// blocked cells).
    pub corner_cutting: bool,
}

impl Movement2 {
    /// 4-connected unit steps.
    pub const FOUR: Movement2 = Movement2 { connectivity: Connectivity2::Four, corner_cutting: false };
    /// 8-connected without corner cutting (the default, Moving AI's rule).
    pub const EIGHT: Movement2 = Movement2 { connectivity: Connectivity2::Eight, corner_cutting: false };
    /// 8-connected, corners may be cut past one blocked orthogonal neighbour.
    pub const EIGHT_CUTTING: Movement2 = Movement2 { connectivity: Connectivity2::Eight, corner_cutting: true };

    /// The steps `(dx, dy, length)` this model allows, orthogonal ones first.
    ///
    /// ```
    /// use pp_grid::Movement2;
    /// assert_eq!(Movement2::FOUR.steps().len(), 4);
    /// assert_eq!(Movement2::EIGHT.steps().len(), 8);
    /// ```
    #[must_use]
    pub fn steps(&self) -> &'static [(i32, i32, f64)] {
        const STEPS: [(i32, i32, f64); 8] = [
            (1, 0, 1.0),
            (-1, 0, 1.0),
            (0, 1, 1.0),
            (0, -1, 1.0),
            (1, 1, SQRT_2),
            (-1, 1, SQRT_2),
            (1, -1, SQRT_2),
            (-1, -1, SQRT_2),
        ];
        match self.connectivity {
            Connectivity2::Four => &STEPS[..4],
            Connectivity2::Eight => &STEPS,
        }
    }
}

/// Neighbourhoods of a voxel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Connectivity3 {
    /// The six face neighbours.
    Six,
    /// Face and edge neighbours.
    Eighteen,
    /// Face, edge and corner neighbours (the default, as the Moving AI voxel benchmarks).
    #[default]
    TwentySix,
}

/// How an agent moves on a [`crate::Grid3`].
///
/// ```
/// use pp_grid::{Connectivity3, Movement3};
/// let m = Movement3::default();
/// assert_eq!(m.connectivity, Connectivity3::TwentySix);
/// assert_eq!(m.steps().len(), 26);
/// assert_eq!(Movement3::SIX.steps().len(), 6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Movement3 {
    /// Which neighbours a voxel has. Default: [`Connectivity3::TwentySix`].
    pub connectivity: Connectivity3,
    /// Whether a step may pass blocked voxels of its bounding box. Default: `false`
    /// (every voxel of the bounding box of the two endpoints must be free, as Moving AI).
    pub corner_cutting: bool,
}

impl Movement3 {
    /// 6-connected unit steps.
    pub const SIX: Movement3 = Movement3 { connectivity: Connectivity3::Six, corner_cutting: false };
    /// 18-connected without cutting.
    pub const EIGHTEEN: Movement3 = Movement3 { connectivity: Connectivity3::Eighteen, corner_cutting: false };
    /// 26-connected without cutting (the default, Moving AI's voxel rule).
    pub const TWENTY_SIX: Movement3 = Movement3 { connectivity: Connectivity3::TwentySix, corner_cutting: false };

    /// The steps `(dx, dy, dz, length)` this model allows, face steps first, then edges,
    /// then corners.
    ///
    /// ```
    /// use pp_grid::Movement3;
    /// assert_eq!(Movement3::EIGHTEEN.steps().len(), 18);
    /// ```
    #[must_use]
    pub fn steps(&self) -> &'static [(i32, i32, i32, f64)] {
        let all = &*STEPS3;
        match self.connectivity {
            Connectivity3::Six => &all[..6],
            Connectivity3::Eighteen => &all[..18],
            Connectivity3::TwentySix => &all[..],
        }
    }
}

static STEPS3: std::sync::LazyLock<Vec<(i32, i32, i32, f64)>> = std::sync::LazyLock::new(|| {
    let mut steps = Vec::with_capacity(26);
    for order in 1..=3 {
        for dz in -1..=1i32 {
            for dy in -1..=1i32 {
                for dx in -1..=1i32 {
                    let nonzero = (dx != 0) as i32 + (dy != 0) as i32 + (dz != 0) as i32;
                    if nonzero == order {
                        let len = match order {
                            1 => 1.0,
                            2 => SQRT_2,
                            _ => SQRT_3,
                        };
                        steps.push((dx, dy, dz, len));
                    }
                }
            }
        }
    }
    steps
});
