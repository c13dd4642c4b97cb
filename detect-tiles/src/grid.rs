//! The classifier's per-tile result for one image: an `N x N` grid of booleans.
//!
//! The grid is stored in image order: row 0 is the top of the image, column 0 its left
//! edge. It is canonical: however it was built (from booleans, from scores, from a list of
//! tiles in any order), the same set of detected tiles is the same value, and everything
//! downstream iterates it in one fixed row-major order, so the result never depends on the
//! order in which the classifier reported its tiles.

use crate::error::Error;

/// Which of the `N x N` tiles of one image show cable.
///
/// `N = 0` is rejected at compile time by every constructor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TileGrid<const N: usize> {
    detected: [[bool; N]; N],
}

impl<const N: usize> Default for TileGrid<N> {
    fn default() -> Self {
        Self::empty()
    }
}

impl<const N: usize> TileGrid<N> {
    /// A grid with no tile detected.
    ///
    /// ```
    /// use cable_detect_tiles::TileGrid;
    /// assert_eq!(TileGrid::<3>::empty().count(), 0);
    /// ```
    #[must_use]
    pub const fn empty() -> Self {
        const { assert!(N > 0, "a tile grid needs at least one tile") };
        Self {
            detected: [[false; N]; N],
        }
    }

    /// A grid from per-tile booleans, `detected[row][col]`, row 0 at the top of the image.
    ///
    /// ```
    /// use cable_detect_tiles::TileGrid;
    /// let grid = TileGrid::from_bools([
    ///     [true, false, false],
    ///     [false, true, false],
    ///     [false, false, true],
    /// ]);
    /// assert_eq!(grid.count(), 3);
    /// assert_eq!(grid.get(1, 1), Some(true));
    /// ```
    #[must_use]
    pub const fn from_bools(detected: [[bool; N]; N]) -> Self {
        const { assert!(N > 0, "a tile grid needs at least one tile") };
        Self { detected }
    }

    /// A grid from classifier scores, `scores[row][col]`: a tile is detected when its score
    /// is at or above `threshold`.
    ///
    /// A NaN or infinite score is an error rather than "not detected": such a score means
    /// the classifier is broken, and silently reading it as "no cable" would hide the fault
    /// (and a `+inf` read as "cable" could fake a detection).
    ///
    /// ```
    /// use cable_detect_tiles::TileGrid;
    /// let grid = TileGrid::from_scores(
    ///     &[[0.9, 0.1], [0.2, 0.5]],
    ///     0.5,
    /// )?;
    /// assert_eq!(grid.get(0, 0), Some(true));
    /// assert_eq!(grid.get(1, 1), Some(true)); // at the threshold counts as detected
    /// assert_eq!(grid.count(), 2);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite threshold, [`Error::NonFiniteScore`] (with
    /// the first such tile in row-major order) for a NaN or infinite score.
    #[cfg_attr(feature = "no-panic", no_panic::no_panic)]
    pub fn from_scores(scores: &[[f32; N]; N], threshold: f32) -> Result<Self, Error> {
        const { assert!(N > 0, "a tile grid needs at least one tile") };
        if !threshold.is_finite() {
            return Err(Error::NonFinite);
        }
        let mut detected = [[false; N]; N];
        for (row, (out_row, score_row)) in detected.iter_mut().zip(scores.iter()).enumerate() {
            for (col, (out, &score)) in out_row.iter_mut().zip(score_row.iter()).enumerate() {
                if !score.is_finite() {
                    return Err(Error::NonFiniteScore { row, col });
                }
                *out = score >= threshold;
            }
        }
        Ok(Self { detected })
    }

    /// A grid from a list of detected tiles `(row, col)`, in any order; repeats are harmless.
    ///
    /// ```
    /// use cable_detect_tiles::TileGrid;
    /// let a = TileGrid::<3>::from_tiles(&[(0, 0), (2, 2), (1, 1)])?;
    /// let b = TileGrid::<3>::from_tiles(&[(1, 1), (0, 0), (2, 2)])?;
    /// assert_eq!(a, b);
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TileOutOfRange`] for the first tile outside the grid.
    pub fn from_tiles(tiles: &[(usize, usize)]) -> Result<Self, Error> {
        let mut grid = Self::empty();
        for &(row, col) in tiles {
            grid.set(row, col, true)?;
        }
        Ok(grid)
    }

    /// Marks tile `(row, col)` as detected or not.
    ///
    /// ```
    /// use cable_detect_tiles::TileGrid;
    /// let mut grid = TileGrid::<3>::empty();
    /// grid.set(0, 2, true)?;
    /// assert_eq!(grid.get(0, 2), Some(true));
    /// assert!(grid.set(3, 0, true).is_err());
    /// # Ok::<(), cable_detect_tiles::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::TileOutOfRange`] when `row` or `col` is not below `N`; the grid is unchanged.
    pub fn set(&mut self, row: usize, col: usize, detected: bool) -> Result<(), Error> {
        let cell = self
            .detected
            .get_mut(row)
            .and_then(|r| r.get_mut(col))
            .ok_or(Error::TileOutOfRange { row, col })?;
        *cell = detected;
        Ok(())
    }

    /// Whether tile `(row, col)` is detected, or `None` outside the grid.
    #[must_use]
    pub fn get(&self, row: usize, col: usize) -> Option<bool> {
        self.detected.get(row).and_then(|r| r.get(col)).copied()
    }

    /// The number of detected tiles.
    #[must_use]
    pub fn count(&self) -> usize {
        self.detected
            .iter()
            .map(|r| r.iter().filter(|&&d| d).count())
            .sum()
    }

    /// True when every tile is detected.
    #[must_use]
    pub fn is_full(&self) -> bool {
        self.detected.iter().all(|r| r.iter().all(|&d| d))
    }

    /// The detected tiles as `(row, col)`, in row-major order.
    pub fn detected_tiles(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.detected.iter().enumerate().flat_map(|(row, r)| {
            r.iter()
                .enumerate()
                .filter(|&(_, &d)| d)
                .map(move |(col, _)| (row, col))
        })
    }

    /// The per-tile booleans, `[row][col]`.
    #[must_use]
    pub const fn as_bools(&self) -> &[[bool; N]; N] {
        &self.detected
    }
}
