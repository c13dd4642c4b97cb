//! The tracker's phase (its mode with the data that only that mode has), and the rule table
//! of the [module docs](super) that decides the next one, as one `match`.

use cable_frame::CablePoint;

use super::types::Mode;
use crate::{PathSegment, ReturnCommand};

/// The tracker's mode with the data that only that mode has.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Phase {
    /// Zig-zag inside the envelope.
    Search {
        /// The leg being flown (a zig-zag leg or the approach to the route); `None` plans
        /// one at the next step.
        segment: Option<PathSegment>,
        /// Whether `segment` is an acquisition leg (change 6; it counts once completed).
        acquisition_leg: bool,
    },
    /// Follow the follow segment from the last observation.
    Follow {
        /// The follow segment, from the observation to the waypoint `L_wp` ahead.
        segment: PathSegment,
        /// Classified frames without a line since the last line (change 4).
        misses: u32,
    },
    /// Head back normal to the route.
    Return {
        /// This step's return-to-route command.
        command: ReturnCommand,
    },
    /// Past the end of the interval: hold until a follow-up survey is started.
    Done,
}

impl Phase {
    /// A search from scratch: no leg yet.
    pub(super) const SEARCH: Self = Self::Search {
        segment: None,
        acquisition_leg: false,
    };

    /// The public mode.
    pub(super) fn mode(&self) -> Mode {
        match self {
            Self::Search { .. } => Mode::Search,
            Self::Follow { .. } => Mode::Follow,
            Self::Return { .. } => Mode::Return,
            Self::Done => Mode::Done,
        }
    }

    /// The segment being flown: the follow segment (Follow), the leg (Search).
    pub(super) fn segment(&self) -> Option<PathSegment> {
        match self {
            Self::Search { segment, .. } => *segment,
            Self::Follow { segment, .. } => Some(*segment),
            Self::Return { .. } | Self::Done => None,
        }
    }
}

/// What a step found out before deciding (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Facts {
    /// A line detection's follow segment, from the observation to its waypoint.
    pub detection: Option<PathSegment>,
    /// The detection's observation when it continues a run (the local search's anchor).
    pub confirmed: Option<CablePoint>,
    /// The vehicle is past the end of the interval in the survey direction.
    pub passed_end: bool,
    /// The return-to-route command, while beyond the envelope (hysteresis included).
    pub back: Option<ReturnCommand>,
    /// Whether the follow (the detection's segment, else the current one) still holds.
    pub follow_holds: bool,
}

/// The decision: the phase to go to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Next {
    /// Keep the phase (and its data).
    Stay,
    /// The final solve, then hold.
    Done,
    /// Return to the route with this command.
    Return(ReturnCommand),
    /// Follow this new follow segment.
    Follow(PathSegment),
    /// (Re)start the search from scratch.
    Search,
}

/// The rule table of the module docs: one arm per rule, in priority order.
pub(super) fn decide(phase: &Phase, facts: &Facts) -> Next {
    match (phase, facts) {
        // 1. Done holds until `start_follow_up` (item 6).
        (Phase::Done, _) => Next::Stay,
        // 2. Past the end of the interval in the survey direction: a final solve, then Done.
        (
            _,
            Facts {
                passed_end: true, ..
            },
        ) => Next::Done,
        // 3. Beyond the envelope by more than the threshold, in any mode but Done: return
        //    normal to the route (paper; item 5). A detection does not steer here.
        (
            _,
            Facts {
                back: Some(back), ..
            },
        ) => Next::Return(*back),
        // 4. A line detection switches to Follow along its follow segment (paper; item 2).
        (
            _,
            Facts {
                detection: Some(segment),
                follow_holds: true,
                ..
            },
        ) => Next::Follow(*segment),
        // 5. A detection whose follow segment is already used up (the vehicle is past its
        //    waypoint): tracking is lost at once, as in rule 8.
        (
            _,
            Facts {
                detection: Some(_), ..
            },
        ) => Next::Search,
        // 6. Back inside the envelope: search again, first leg across the route (item 5).
        (Phase::Return { .. }, _) => Next::Search,
        // 7. The follow segment still ahead, the miss budget not spent: keep following.
        (
            Phase::Follow { .. },
            Facts {
                follow_holds: true, ..
            },
        ) => Next::Stay,
        // 8. Segment used up without a new detection (paper), or the miss budget spent
        //    (change 4): tracking is lost, search.
        (Phase::Follow { .. }, _) => Next::Search,
        // 9. Searching: fly the leg, the next when it is used up (paper's zig-zag).
        (Phase::Search { .. }, _) => Next::Stay,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segment() -> PathSegment {
        PathSegment::try_new(CablePoint::new(0.0, 0.0), CablePoint::new(12.0, 0.0)).unwrap()
    }

    fn back() -> ReturnCommand {
        ReturnCommand {
            heading_rad: -1.5,
            offset_m: 30.0,
            excess_m: 16.0,
            route_angle_rad: 0.0,
            target: CablePoint::new(5.0, 0.0),
        }
    }

    fn phases() -> [Phase; 4] {
        [
            Phase::SEARCH,
            Phase::Follow {
                segment: segment(),
                misses: 3,
            },
            Phase::Return { command: back() },
            Phase::Done,
        ]
    }

    #[test]
    fn done_holds_whatever_happens() {
        let everything = Facts {
            detection: Some(segment()),
            confirmed: Some(CablePoint::new(0.0, 0.0)),
            passed_end: true,
            back: Some(back()),
            follow_holds: true,
        };
        assert_eq!(decide(&Phase::Done, &everything), Next::Stay);
        assert_eq!(decide(&Phase::Done, &Facts::default()), Next::Stay);
    }

    #[test]
    fn the_end_of_the_interval_comes_before_a_return_and_a_detection() {
        let facts = Facts {
            detection: Some(segment()),
            passed_end: true,
            back: Some(back()),
            follow_holds: true,
            ..Facts::default()
        };
        for phase in &phases()[..3] {
            assert_eq!(decide(phase, &facts), Next::Done, "{phase:?}");
        }
    }

    #[test]
    fn a_detection_beyond_the_envelope_returns_instead_of_following() {
        let facts = Facts {
            detection: Some(segment()),
            back: Some(back()),
            follow_holds: true,
            ..Facts::default()
        };
        for phase in &phases()[..3] {
            assert_eq!(decide(phase, &facts), Next::Return(back()), "{phase:?}");
        }
    }

    #[test]
    fn a_detection_follows_if_its_segment_holds_and_restarts_the_search_if_not() {
        for phase in &phases()[..3] {
            let holds = Facts {
                detection: Some(segment()),
                follow_holds: true,
                ..Facts::default()
            };
            assert_eq!(decide(phase, &holds), Next::Follow(segment()), "{phase:?}");
            let lost = Facts {
                follow_holds: false,
                ..holds
            };
            assert_eq!(decide(phase, &lost), Next::Search, "{phase:?}");
        }
    }

    #[test]
    fn without_a_detection_each_phase_keeps_to_its_own_rule() {
        let [search, follow, ret, _] = phases();
        let holds = Facts {
            follow_holds: true,
            ..Facts::default()
        };
        let none = Facts::default();
        assert_eq!(decide(&ret, &none), Next::Search);
        assert_eq!(decide(&follow, &holds), Next::Stay);
        assert_eq!(decide(&follow, &none), Next::Search);
        assert_eq!(decide(&search, &none), Next::Stay);
        assert_eq!(decide(&search, &holds), Next::Stay);
    }

    #[test]
    fn the_mode_and_the_segment_follow_the_phase() {
        let [search, follow, ret, done] = phases();
        assert_eq!(search.mode(), Mode::Search);
        assert_eq!(follow.mode(), Mode::Follow);
        assert_eq!(ret.mode(), Mode::Return);
        assert_eq!(done.mode(), Mode::Done);
        assert_eq!(search.segment(), None);
        assert_eq!(follow.segment(), Some(segment()));
        assert_eq!((ret.segment(), done.segment()), (None, None));
    }
}
