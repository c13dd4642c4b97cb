//! Classifier faults: a re-delivered frame, and a frame whose image pose is not where the
//! vehicle was.
//!
//! # The rules
//!
//! 1. A frame whose [`FrameResult::image_time_s`](super::FrameResult::image_time_s) equals
//!    the last used frame's is a re-delivery: it is ignored
//!    ([`FrameRefusal::Duplicate`]) and counted ([`FrameCounts::duplicates`]). One whose
//!    image time is earlier arrived out of order (a newer image's result came first): it is
//!    ignored too ([`FrameRefusal::OutOfOrder`], [`FrameCounts::out_of_order`]), as the route
//!    map's filter and the follow have already moved on past it (its line would steer the
//!    vehicle back to where it was).
//! 2. Its [`pose_at_image`](super::FrameResult::pose_at_image) must lie where the vehicle
//!    was when the image was taken: the tracker keeps the last [`POSE_HISTORY`] trusted
//!    poses (a ring, one per trusted step, 64 x 24 bytes; 12.8 s at a 5 Hz control rate, well
//!    beyond a classifier's latency) and checks the image pose against the one nearest in
//!    time with the speed bound of the navigation check,
//!    `|p_image - p_k| <= v_max |t_image - t_k| + m`
//!    ([`NavigationSettings`](super::NavigationSettings)); an image older than the ring is
//!    checked against its oldest pose, which the bound covers. A frame without an image time
//!    must lie within the margin `m` of some pose in the ring. A frame that fails is ignored
//!    ([`FrameRefusal::ImagePoseFar`]) and counted ([`FrameCounts::far_image_poses`]).
//!
//! An ignored frame is as if none had arrived: it reaches neither guidance nor the route map
//! nor the follow's miss budget.

use super::nav_guard::{Fix, NavigationSettings, within_reach};

/// How many trusted poses the tracker keeps to check image poses against.
pub const POSE_HISTORY: usize = 64;

/// Why a step's frame result was ignored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum FrameRefusal {
    /// The same image time as the last frame used: a re-delivery.
    Duplicate,
    /// An image time earlier than the last frame used: a result that arrived after a newer
    /// one.
    OutOfOrder,
    /// The image pose is farther from where the vehicle was at the image time than it can
    /// have moved (a latency or buffering fault, or a navigation outlier at the image).
    ImagePoseFar,
}

/// The frames the tracker ignored so far, by reason.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrameCounts {
    /// Re-delivered frames ([`FrameRefusal::Duplicate`]).
    pub duplicates: u32,
    /// Frames taken at a pose the vehicle was not near ([`FrameRefusal::ImagePoseFar`]).
    pub far_image_poses: u32,
    /// Frames older than the last one used ([`FrameRefusal::OutOfOrder`]).
    pub out_of_order: u32,
}

/// The ring of trusted poses, the last image time and the counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct FrameGuard {
    ring: [Fix; POSE_HISTORY],
    len: usize,
    /// Where the next pose goes.
    next: usize,
    last_image_time_s: Option<f64>,
    pub(super) counts: FrameCounts,
}

impl FrameGuard {
    /// No poses, no frames.
    pub(super) const NEW: Self = Self {
        ring: [Fix {
            position: cable_frame::nalgebra::Point2::new(0.0, 0.0),
            time_s: 0.0,
        }; POSE_HISTORY],
        len: 0,
        next: 0,
        last_image_time_s: None,
        counts: FrameCounts {
            duplicates: 0,
            far_image_poses: 0,
            out_of_order: 0,
        },
    };

    /// The poses kept, in no particular order, and `now` (this step's trusted pose).
    fn poses<'s>(&'s self, now: &'s Fix) -> impl Iterator<Item = &'s Fix> {
        self.ring.iter().take(self.len).chain(core::iter::once(now))
    }

    /// Why a frame taken at `image` (its time, if known) must be ignored, if it must, with the
    /// vehicle trusted at `now`. Changes nothing.
    pub(super) fn check(
        &self,
        settings: &NavigationSettings,
        image: Fix,
        image_time_known: bool,
        now: &Fix,
    ) -> Option<FrameRefusal> {
        if let Some(last) = self.last_image_time_s.filter(|_| image_time_known) {
            if image.time_s == last {
                return Some(FrameRefusal::Duplicate);
            }
            if image.time_s < last {
                return Some(FrameRefusal::OutOfOrder);
            }
        }
        let near = if image_time_known {
            // The pose nearest in time: the speed bound from it is the tightest.
            self.poses(now)
                .min_by(|a, b| {
                    libm::fabs(a.time_s - image.time_s)
                        .total_cmp(&libm::fabs(b.time_s - image.time_s))
                })
                .is_some_and(|k| within_reach(settings, k, &image))
        } else {
            self.poses(now)
                .any(|k| (k.position - image.position).norm() <= settings.jump_margin_m)
        };
        (!near).then_some(FrameRefusal::ImagePoseFar)
    }

    /// Keeps the step's trusted pose and what became of its frame (`image_time_s` of a
    /// frame that arrived, the refusal if it was ignored). The image time of a frame used is
    /// the one later frames are checked against; an ignored frame's is not kept.
    pub(super) fn commit(
        &mut self,
        now: Fix,
        image_time_s: Option<f64>,
        refusal: Option<FrameRefusal>,
    ) {
        if let Some(slot) = self.ring.get_mut(self.next) {
            *slot = now;
        }
        self.next = (self.next + 1) % POSE_HISTORY;
        self.len = (self.len + 1).min(POSE_HISTORY);
        if image_time_s.is_some() && refusal.is_none() {
            self.last_image_time_s = image_time_s;
        }
        match refusal {
            Some(FrameRefusal::Duplicate) => {
                self.counts.duplicates = self.counts.duplicates.saturating_add(1);
            }
            Some(FrameRefusal::ImagePoseFar) => {
                self.counts.far_image_poses = self.counts.far_image_poses.saturating_add(1);
            }
            Some(FrameRefusal::OutOfOrder) => {
                self.counts.out_of_order = self.counts.out_of_order.saturating_add(1);
            }
            None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cable_frame::nalgebra::Point2;

    fn fix(x: f64, t: f64) -> Fix {
        Fix {
            position: Point2::new(x, 0.0),
            time_s: t,
        }
    }

    #[test]
    fn image_poses_are_checked_against_the_pose_nearest_in_time() {
        let s = NavigationSettings::DEFAULT;
        let mut g = FrameGuard::NEW;
        for k in 0..100 {
            let t = 0.2 * f64::from(k);
            g.commit(fix(t, t), None, None);
        }
        let now = fix(20.0, 20.0);
        assert_eq!(g.check(&s, fix(15.0, 15.0), true, &now), None);
        assert_eq!(
            g.check(&s, fix(15.0 + 40.0, 15.0), true, &now),
            Some(FrameRefusal::ImagePoseFar)
        );
        // Older than the ring: the oldest pose and the time since bound it.
        assert_eq!(g.check(&s, fix(0.0, 0.0), true, &now), None);
        assert_eq!(g.check(&s, fix(15.0, 0.0), true, &now), None);
        assert_eq!(g.check(&s, fix(15.0, f64::NAN), false, &now), None);
        assert_eq!(
            g.check(&s, fix(-40.0, 0.0), false, &now),
            Some(FrameRefusal::ImagePoseFar)
        );
    }

    #[test]
    fn a_redelivered_frame_is_refused_and_counted() {
        let s = NavigationSettings::DEFAULT;
        let mut g = FrameGuard::NEW;
        let now = fix(0.0, 1.0);
        assert_eq!(g.check(&s, fix(0.0, 0.5), true, &now), None);
        g.commit(now, Some(0.5), None);
        let refusal = g.check(&s, fix(0.0, 0.5), true, &now);
        assert_eq!(refusal, Some(FrameRefusal::Duplicate));
        g.commit(now, Some(0.5), refusal);
        assert_eq!(g.counts.duplicates, 1);
    }

    #[test]
    fn an_older_frame_is_refused_and_does_not_move_the_last_time_back() {
        let s = NavigationSettings::DEFAULT;
        let mut g = FrameGuard::NEW;
        let now = fix(0.0, 2.0);
        g.commit(now, Some(1.5), None);
        let refusal = g.check(&s, fix(0.0, 1.0), true, &now);
        assert_eq!(refusal, Some(FrameRefusal::OutOfOrder));
        g.commit(now, Some(1.0), refusal);
        assert_eq!(g.counts.out_of_order, 1);
        // Still checked against 1.5: 1.2 is out of order too, 1.5 a re-delivery, 1.7 new.
        assert_eq!(
            g.check(&s, fix(0.0, 1.2), true, &now),
            Some(FrameRefusal::OutOfOrder)
        );
        assert_eq!(
            g.check(&s, fix(0.0, 1.5), true, &now),
            Some(FrameRefusal::Duplicate)
        );
        assert_eq!(g.check(&s, fix(0.0, 1.7), true, &now), None);
    }
}
