//! The wheelset and track the Contact tab puts together from two standard profiles.

use crate::contact::{ContactError, Profile, Standard, Track, TrackOptions, Wheelset, WheelsetOptions};

/// The wheelset of `wheel` profiles at nominal radius `radius` (m) on the track of `rail` profiles, both
/// at their default placement.
pub fn pair(wheel: Standard, rail: Standard, radius: f64) -> Result<(Wheelset, Track), ContactError> {
    let wheelset = Wheelset::new(
        Profile::standard(wheel),
        WheelsetOptions {
            radius,
            ..WheelsetOptions::default()
        },
    )?;
    let track = Track::new(Profile::standard(rail), TrackOptions::default())?;
    Ok((wheelset, track))
}
