//! The prior's evenly spaced node grid along `x_c`, and which interval a point falls in.

use super::storage::NodeSlot;

/// `x_k = first + k h` for `k = 0 .. n-1` (the last node exactly at `last`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Grid {
    pub first_m: f64,
    pub last_m: f64,
    pub spacing_m: f64,
    pub n: usize,
}

impl Grid {
    /// The grid of an idle map: no nodes.
    pub const EMPTY: Self = Self {
        first_m: 0.0,
        last_m: 0.0,
        spacing_m: 0.0,
        n: 0,
    };

    /// The interval `i` in `0 ..= n-2` with `x_i <= along < x_{i+1}` (the last interval is
    /// closed); points before the first node give 0, beyond the last `n - 2`. NaN gives 0.
    ///
    /// The guess `floor((along - first) / h)` is corrected against the stored node positions,
    /// so that rounding in the division never puts a point in the wrong interval.
    pub fn cell(&self, nodes: &[NodeSlot], along_m: f64) -> usize {
        let last_cell = self.n.saturating_sub(2);
        let guess = (along_m - self.first_m) / self.spacing_m;
        // Finite and clamped before the cast: no saturation surprises.
        let mut i = if guess.is_finite() && guess > 0.0 {
            (guess as usize).min(last_cell)
        } else {
            0
        };
        while i < last_cell && nodes.get(i + 1).is_some_and(|s| along_m >= s.prior.along_m) {
            i += 1;
        }
        while i > 0 && nodes.get(i).is_some_and(|s| along_m < s.prior.along_m) {
            i -= 1;
        }
        i
    }

    /// The node nearest to `along_m` (clamped to the route).
    pub fn nearest_node(&self, nodes: &[NodeSlot], along_m: f64) -> usize {
        let i = self.cell(nodes, along_m);
        match (nodes.get(i), nodes.get(i + 1)) {
            (Some(a), Some(b)) if (b.prior.along_m - along_m) < (along_m - a.prior.along_m) => {
                i + 1
            }
            _ => i,
        }
    }

    /// `along_m` clamped onto `[first, last]`; NaN gives `first`. Bit for bit
    /// `along_m.max(first).min(last)`.
    pub fn clamp(&self, along_m: f64) -> f64 {
        // Not `f64::clamp`, which asserts `min <= max` (true here by construction, but not
        // provable by the compiler): the per-frame paths must be panic-free. Nor `f64::max` /
        // `f64::min`: library calls (`fmax`, `fmin`) on a target without a double-precision
        // FPU, where their two comparisons (the same ones, `first` and `last` not NaN) do.
        let above_first = if along_m >= self.first_m {
            along_m
        } else {
            self.first_m
        };
        if above_first < self.last_m {
            above_first
        } else {
            self.last_m
        }
    }
}
