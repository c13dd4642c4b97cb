//! Whether the accepted evidence is confirmed (change 12, `confirmed_span`): the envelope the
//! tracker searches in does not close below the full band until a dense run was accepted or
//! the accepted observations span
//! [`Improvements::CONFIRMED_SPAN_M`](super::Improvements::CONFIRMED_SPAN_M) along the route.
//!
//! A run that passes the consecutive filter closes the route map's envelope about itself to
//! `sigma_min` and lets it grow back only with the along-route distance from it. One run of
//! a few frames is not yet a line: at a fast image rate a patch of texture near the prior
//! yields three or four observations over two or three metres (seeds 99 and 55 of
//! `field-trial-gpu`), and the search then zig-zags in a +/-3 m band about a place where no
//! cable is, for both surveys. A cable, followed, soon gives accepted observations over many
//! metres. What tells the two apart is the density of the run: the false one is `N_obs`
//! lines among some forty classified frames (isolated false positives that happen to fall
//! within `d_obs` of each other), a cable's run is `N_obs` lines among a few frames. A run
//! accepted with at least one line per [`DENSE_RUN_FRAMES`] classified frames since its
//! first observation confirms the evidence; otherwise, until the accepted observations span
//! the confirmation length, the corridor's half width is kept at least `sigma_max` (the
//! band before any evidence). At the CPU rate (4.5 s) every accepted run is dense and
//! nothing changes; the route map itself, its estimate and its envelope, are unchanged. The
//! local search's band about the last line (change 3) lies inside the corridor and still
//! applies over its own distance from that line; the floor widens the search beyond it.
//!
//! Cost: 24 bytes of tracker state (two `f64`, a frame count, a flag), a few comparisons
//! per classified frame and one per corridor half width.

/// A run is dense when it has at least one line per this many classified frames since its
/// first observation (a run of `N_obs = 3` within 12 frames).
pub(super) const DENSE_RUN_FRAMES: u32 = 4;

/// The along-route extent `[first, last]` of the accepted observations seen by the tracker
/// (both surveys), `x_c`; empty before the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct EvidenceSpan {
    first_m: f64,
    last_m: f64,
    /// Classified frames since the current run's first observation (that one included).
    run_frames: u32,
    /// A dense run was accepted.
    confirmed: bool,
    /// Classified frames without a line since the last observation.
    since_line: u32,
}

impl EvidenceSpan {
    /// No accepted observation yet.
    pub(super) const EMPTY: Self = Self {
        first_m: f64::INFINITY,
        last_m: f64::NEG_INFINITY,
        run_frames: 0,
        confirmed: false,
        since_line: 0,
    };

    /// Counts a classified frame; `new_run` when its observation started a run.
    pub(super) fn count_frame(&mut self, new_run: bool) {
        self.run_frames = if new_run {
            1
        } else {
            self.run_frames.saturating_add(1)
        };
    }

    /// Counts a classified frame without a line.
    pub(super) fn count_miss(&mut self) {
        self.since_line = self.since_line.saturating_add(1);
    }

    /// Takes the count of classified frames without a line since the last observation (the
    /// frame with the next one resets it).
    pub(super) fn take_misses(&mut self) -> u32 {
        core::mem::take(&mut self.since_line)
    }

    /// An accepted observation at `along_m`, in a run of `run_len` observations.
    pub(super) fn accept(&mut self, along_m: f64, run_len: usize) {
        let lines = u32::try_from(run_len).unwrap_or(u32::MAX);
        if lines.saturating_mul(DENSE_RUN_FRAMES) >= self.run_frames {
            self.confirmed = true;
        }
        self.extend(along_m);
    }

    /// The extent with one more accepted observation at `along_m` (a non-finite one is
    /// ignored).
    pub(super) fn extend(&mut self, along_m: f64) {
        if along_m.is_finite() {
            self.first_m = self.first_m.min(along_m);
            self.last_m = self.last_m.max(along_m);
        }
    }

    /// The extent's length, m (0 when empty).
    pub(super) fn span_m(&self) -> f64 {
        if self.last_m >= self.first_m {
            self.last_m - self.first_m
        } else {
            0.0
        }
    }

    /// The least half width of the corridor: `band_m` while there is evidence (before it the
    /// route map's envelope is the band already) but no dense run and a span below
    /// `confirm_m`; 0 otherwise.
    pub(super) fn floor_m(&self, confirm_m: f64, band_m: f64) -> f64 {
        if !self.confirmed && self.last_m >= self.first_m && self.span_m() < confirm_m {
            band_m
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_floor_holds_until_the_evidence_spans_the_confirmation_length() {
        let mut span = EvidenceSpan::EMPTY;
        assert_eq!(span.span_m(), 0.0);
        assert_eq!(span.floor_m(10.0, 14.0), 0.0);
        span.extend(5.0);
        span.extend(f64::NAN);
        span.extend(7.5);
        assert_eq!(span.span_m(), 2.5);
        assert_eq!(span.floor_m(10.0, 14.0), 14.0);
        span.extend(-5.0);
        assert_eq!(span.span_m(), 12.5);
        assert_eq!(span.floor_m(10.0, 14.0), 0.0);
    }

    #[test]
    fn a_dense_run_confirms_a_sparse_one_does_not() {
        let mut sparse = EvidenceSpan::EMPTY;
        sparse.count_frame(true);
        for _ in 0..39 {
            sparse.count_frame(false);
        }
        sparse.accept(1.0, 3);
        assert_eq!(sparse.floor_m(5.0, 14.0), 14.0);
        let mut dense = EvidenceSpan::EMPTY;
        dense.count_frame(true);
        for _ in 0..3 {
            dense.count_frame(false);
        }
        dense.accept(1.0, 3);
        assert_eq!(dense.floor_m(5.0, 14.0), 0.0);
        // A new run starts the count afresh.
        sparse.count_frame(true);
        sparse.count_frame(false);
        sparse.accept(1.5, 3);
        assert_eq!(sparse.floor_m(5.0, 14.0), 0.0);
    }
}
