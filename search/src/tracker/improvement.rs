//! The named switches of this workspace's changes to the paper's method: one
//! [`Improvement`] per change, and an [`ImprovementSet`] of those in force (the tracker's
//! module docs say what each does).

/// One change to the paper's method, by name (the tracker's module docs describe each).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Improvement {
    /// Change 1: a vehicle just outside the corridor's along range plans its zig-zag leg
    /// from the nearest point of the range instead of first flying `L_wp` along the route.
    ZigzagAtOnce,
    /// Change 2: the followed bearing fuses the line's bearing with the route's tangent
    /// ([`Improvements::route_bearing_sigma_rad`](super::Improvements)).
    BearingFusion,
    /// Change 3: a lost follow first searches a narrow band about the last confirmed
    /// observation ([`Improvements::local_search_m`](super::Improvements)).
    LocalSearch,
    /// Change 4: a follow is also given up after a run of frames without a line
    /// ([`Improvements::follow_miss_frames`](super::Improvements)).
    MissBudget,
    /// Change 5: integral LOS ([`LosSettings::kappa_mps`](super::LosSettings)) instead of
    /// plain LOS.
    IntegralLos,
    /// Change 6: the acquisition sweep ([`Improvements::acquisition`](super::Improvements)).
    AcquisitionSweep,
    /// Change 7: the route graph's anchors towards the prior
    /// ([`RouteMapSettings::anchor_sigma_m`](cable_graph::route::RouteMapSettings), shared
    /// over a catenary length) instead of only the anchor that keeps the problem well posed.
    RouteAnchor,
    /// Change 8: the robust kernel on observation factors
    /// ([`RouteMapSettings::kernel`](cable_graph::route::RouteMapSettings)) instead of least
    /// squares.
    RobustKernel,
    /// Change 9: the line detector's checks (every tile, isotropic scatter, residual and
    /// eigenvalue ratio: [`DetectorConfig::with_line_checks`](cable_detect_tiles::DetectorConfig::with_line_checks))
    /// on top of the paper's "at least two tiles".
    LineChecks,
    /// Change 10: the follow-up survey keeps the first survey's observation factors and
    /// prior ([`RouteMap::continue_follow_up`](cable_graph::RouteMap::continue_follow_up))
    /// instead of making the estimate its prior and dropping them
    /// ([`RouteMap::start_follow_up`](cable_graph::RouteMap::start_follow_up)).
    KeptEvidence,
    /// Change 11: a run of observations is accepted only once it also spans
    /// [`Improvements::MIN_RUN_SPAN_M`](super::Improvements::MIN_RUN_SPAN_M) along the route
    /// ([`RouteMapSettings::min_run_span_m`](cable_graph::route::RouteMapSettings)), not on
    /// `N_obs` observations alone.
    RunSpan,
    /// Change 12: the searched corridor does not close below `sigma_max` until the accepted
    /// observations span
    /// [`Improvements::CONFIRMED_SPAN_M`](super::Improvements::CONFIRMED_SPAN_M) along the
    /// route (the route map's envelope is unchanged).
    ConfirmedSpan,
    /// Change 13: the route graph's shape factors leave the cable's heading relative to the
    /// prior free up to the catenary's heading allowance
    /// ([`RouteMapSettings::free_heading`](cable_graph::route::RouteMapSettings)) instead of
    /// holding it parallel to the prior next to every observation.
    FreeHeading,
    /// Change 14: an observation continues a run when it lies within `d_obs` of the last one
    /// across the route and within [`Improvements::RUN_GAP_M`](super::Improvements::RUN_GAP_M)
    /// along it, with at most
    /// [`Improvements::RUN_GAP_FRAMES`](super::Improvements::RUN_GAP_FRAMES) classified
    /// frames without a line between them
    /// ([`RouteMapSettings::run_gap_m`](cable_graph::route::RouteMapSettings)), instead of
    /// within `d_obs` in distance.
    LateralRuns,
    /// Change 15: the route graph's shape prior is the cable's curvature: a bend factor on
    /// every three consecutive nodes, of standard deviation
    /// [`Improvements::CURVATURE_SCALE`](super::Improvements::CURVATURE_SCALE) lay
    /// curvatures ([`RouteMapSettings::curvature_scale`](cable_graph::route::RouteMapSettings)),
    /// instead of the first difference alone, so that the estimate takes the shape the
    /// observations show and carries it on past the last one.
    Curvature,
}

impl Improvement {
    /// Every improvement, in the order of the tracker's module docs.
    pub const ALL: [Self; 15] = [
        Self::ZigzagAtOnce,
        Self::BearingFusion,
        Self::LocalSearch,
        Self::MissBudget,
        Self::IntegralLos,
        Self::AcquisitionSweep,
        Self::RouteAnchor,
        Self::RobustKernel,
        Self::LineChecks,
        Self::KeptEvidence,
        Self::RunSpan,
        Self::ConfirmedSpan,
        Self::FreeHeading,
        Self::LateralRuns,
        Self::Curvature,
    ];

    /// The name of a mission file or a scenario (`"bearing_fusion"`, ...).
    ///
    /// ```
    /// use cable_search::Improvement;
    /// assert_eq!(Improvement::BearingFusion.name(), "bearing_fusion");
    /// assert_eq!(Improvement::from_name("bearing_fusion"), Some(Improvement::BearingFusion));
    /// assert_eq!(Improvement::from_name("bearing"), None);
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::ZigzagAtOnce => "zigzag_at_once",
            Self::BearingFusion => "bearing_fusion",
            Self::LocalSearch => "local_search",
            Self::MissBudget => "miss_budget",
            Self::IntegralLos => "integral_los",
            Self::AcquisitionSweep => "acquisition_sweep",
            Self::RouteAnchor => "route_anchor",
            Self::RobustKernel => "robust_kernel",
            Self::LineChecks => "line_checks",
            Self::KeptEvidence => "kept_evidence",
            Self::RunSpan => "run_span",
            Self::ConfirmedSpan => "confirmed_span",
            Self::FreeHeading => "free_heading",
            Self::LateralRuns => "lateral_runs",
            Self::Curvature => "curvature",
        }
    }

    /// The improvement of a [`Self::name`], if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|i| i.name() == name)
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// A set of [`Improvement`]s: those in force. [`Self::DEFAULT`] is this workspace's tracker,
/// [`Self::ALL`] every improvement, [`Self::NONE`] the paper's method.
///
/// ```
/// use cable_search::{Improvement, ImprovementSet};
/// let set = ImprovementSet::DEFAULT.without(Improvement::LocalSearch);
/// assert!(!set.contains(Improvement::LocalSearch));
/// assert!(set.contains(Improvement::BearingFusion));
/// assert!(!set.contains(Improvement::Curvature));
/// assert_eq!(set.iter().count(), 13);
/// assert_eq!(ImprovementSet::NONE.with(Improvement::LocalSearch).iter().count(), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ImprovementSet(u16);

impl ImprovementSet {
    /// No improvement: the paper's method.
    pub const NONE: Self = Self(0);
    /// Every improvement.
    pub const ALL: Self = Self((1 << Improvement::ALL.len()) - 1);
    /// This workspace's tracker: every improvement but those that are not yet the default
    /// ([`Improvement::Curvature`], which needs bend storage the owned tracker and the C ABI
    /// do not provide, and solves the whole route at every re-solve).
    pub const DEFAULT: Self = Self(Self::ALL.0 & !(1 << Improvement::Curvature as u16));

    /// Whether `improvement` is in the set.
    #[must_use]
    pub fn contains(self, improvement: Improvement) -> bool {
        self.0 & improvement.bit() != 0
    }

    /// The set with `improvement` added.
    #[must_use]
    pub fn with(self, improvement: Improvement) -> Self {
        Self(self.0 | improvement.bit())
    }

    /// The set with `improvement` removed.
    #[must_use]
    pub fn without(self, improvement: Improvement) -> Self {
        Self(self.0 & !improvement.bit())
    }

    /// The set as bits, bit `k` for `Improvement::ALL[k]` (the C ABI's form).
    ///
    /// ```
    /// use cable_search::{Improvement, ImprovementSet};
    /// let set = ImprovementSet::NONE.with(Improvement::BearingFusion);
    /// assert_eq!(set.bits(), 0b10);
    /// assert_eq!(ImprovementSet::from_bits(set.bits()), Some(set));
    /// assert_eq!(ImprovementSet::from_bits(1 << 15), None);
    /// ```
    #[must_use]
    pub fn bits(self) -> u16 {
        self.0
    }

    /// The set of `bits` ([`Self::bits`]); `None` when a bit names no improvement.
    #[must_use]
    pub fn from_bits(bits: u16) -> Option<Self> {
        (bits & !Self::ALL.0 == 0).then_some(Self(bits))
    }

    /// The improvements in the set, in the order of [`Improvement::ALL`].
    pub fn iter(self) -> impl Iterator<Item = Improvement> {
        Improvement::ALL
            .into_iter()
            .filter(move |i| self.contains(*i))
    }
}

impl Default for ImprovementSet {
    /// [`Self::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl FromIterator<Improvement> for ImprovementSet {
    fn from_iter<I: IntoIterator<Item = Improvement>>(iter: I) -> Self {
        iter.into_iter().fold(Self::NONE, Self::with)
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    //! An improvement is written as its name, a set as the list of names; an unknown name is
    //! refused.
    use super::{Improvement, ImprovementSet};
    use serde::de::{SeqAccess, Visitor};
    use serde::ser::SerializeSeq as _;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    impl Serialize for Improvement {
        fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            serializer.serialize_str(self.name())
        }
    }

    struct Name;

    const NAMES: [&str; 12] = [
        "zigzag_at_once",
        "bearing_fusion",
        "local_search",
        "miss_budget",
        "integral_los",
        "acquisition_sweep",
        "route_anchor",
        "robust_kernel",
        "line_checks",
        "kept_evidence",
        "run_span",
        "confirmed_span",
    ];

    impl Visitor<'_> for Name {
        type Value = Improvement;

        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("an improvement name (the tracker's module docs)")
        }

        fn visit_str<E: serde::de::Error>(self, name: &str) -> Result<Improvement, E> {
            Improvement::from_name(name).ok_or_else(|| E::unknown_variant(name, &NAMES))
        }
    }

    impl<'de> Deserialize<'de> for Improvement {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_str(Name)
        }
    }

    impl Serialize for ImprovementSet {
        fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            let mut seq = serializer.serialize_seq(Some(self.iter().count()))?;
            for i in self.iter() {
                seq.serialize_element(&i)?;
            }
            seq.end()
        }
    }

    struct Names;

    impl<'de> Visitor<'de> for Names {
        type Value = ImprovementSet;

        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("a list of improvement names")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ImprovementSet, A::Error> {
            let mut set = ImprovementSet::NONE;
            while let Some(i) = seq.next_element::<Improvement>()? {
                set = set.with(i);
            }
            Ok(set)
        }
    }

    impl<'de> Deserialize<'de> for ImprovementSet {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_seq(Names)
        }
    }
}
