//! How far along the route the accepted evidence reaches (change 12, `confirmed_span`): the
//! envelope the tracker searches in does not close below the full band until the accepted
//! observations span [`Improvements::CONFIRMED_SPAN_M`](super::Improvements::CONFIRMED_SPAN_M)
//! along the route.
//!
//! A run that passes the consecutive filter closes the route map's envelope about itself to
//! `sigma_min` and lets it grow back only with the along-route distance from it. One run of
//! a few frames is not yet a line: at a fast image rate a patch of texture near the prior
//! yields three or four observations over two or three metres (seeds 99 and 55 of
//! `field-trial-gpu`), and the search then zig-zags in a +/-3 m band about a place where no
//! cable is, for both surveys. A cable, followed, soon gives accepted observations over many
//! metres. Until the evidence spans that far, the corridor's half width is kept at least
//! `sigma_max` (the band before any evidence); the route map itself, its estimate and its
//! envelope, are unchanged.
//!
//! Cost: two `f64` of tracker state (16 bytes), two comparisons per accepted observation and
//! one per corridor half width.

/// The along-route extent `[first, last]` of the accepted observations seen by the tracker
/// (both surveys), `x_c`; empty before the first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct EvidenceSpan {
    first_m: f64,
    last_m: f64,
}

impl EvidenceSpan {
    /// No accepted observation yet.
    pub(super) const EMPTY: Self = Self {
        first_m: f64::INFINITY,
        last_m: f64::NEG_INFINITY,
    };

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

    /// The least half width of the corridor: `band_m` until the evidence spans `confirm_m`
    /// (and only once there is evidence: before it the route map's envelope is the band
    /// already), 0 after.
    pub(super) fn floor_m(&self, confirm_m: f64, band_m: f64) -> f64 {
        if self.last_m >= self.first_m && self.span_m() < confirm_m {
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
}
