//! Which overlays a picture shows (the arm, joint axes, frames, screws, ellipsoids, twists, the
//! workspace cloud): the CLI's `--show arm,axes,…`, the app's toggles and the link's `show=`
//! field, by the same names.

use super::RenderError;

/// What to draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Show {
    /// The arm itself (URDF visuals or generated links).
    pub arm: bool,
    /// Joint axes as arrows.
    pub axes: bool,
    /// Base and tool frames as RGB triads.
    pub frames: bool,
    /// A triad at every link frame too.
    pub link_frames: bool,
    /// Screw axes of the spatial Jacobian's columns.
    pub screws: bool,
    /// Linear and angular velocity ellipsoids.
    pub ellipsoids: bool,
    /// The force ellipsoid.
    pub force_ellipsoid: bool,
    /// Twist arrows for `q̇`.
    pub twist: bool,
    /// The reference point attached to the tool and its velocity `v_p = v + ω × r` for `q̇`.
    pub point_velocity: bool,
    /// The one twist of `q̇` seen in the base frame (at the base origin) and in the tool frame.
    pub frame_twists: bool,
    /// Finite-difference columns beside the matrix (the app's matrix view; nothing in 3-D).
    pub finite_differences: bool,
    /// The workspace cloud: tool positions of sampled joint values, coloured by manipulability.
    pub workspace: bool,
}

impl Show {
    /// The overlay names accepted by [`Show::parse`].
    pub const NAMES: [&'static str; 12] = [
        "arm",
        "axes",
        "frames",
        "link-frames",
        "screws",
        "ellipsoids",
        "force-ellipsoid",
        "twist",
        "point-velocity",
        "frame-twists",
        "finite-differences",
        "workspace",
    ];

    /// The names of the overlays that are on, in [`Show::NAMES`] order (the inverse of
    /// [`Show::parse`]).
    pub fn names(&self) -> Vec<&'static str> {
        let on = [
            self.arm,
            self.axes,
            self.frames,
            self.link_frames,
            self.screws,
            self.ellipsoids,
            self.force_ellipsoid,
            self.twist,
            self.point_velocity,
            self.frame_twists,
            self.finite_differences,
            self.workspace,
        ];
        Self::NAMES.iter().zip(on).filter(|(_, on)| *on).map(|(name, _)| *name).collect()
    }

    /// Parses `arm,axes,...`.
    pub fn parse(text: &str) -> Result<Self, RenderError> {
        let mut show = Self::default();
        for name in text.split(',').map(str::trim).filter(|n| !n.is_empty()) {
            match name {
                "arm" => show.arm = true,
                "axes" => show.axes = true,
                "frames" => show.frames = true,
                "link-frames" => show.link_frames = true,
                "screws" => show.screws = true,
                "ellipsoids" => show.ellipsoids = true,
                "force-ellipsoid" => show.force_ellipsoid = true,
                "twist" => show.twist = true,
                "point-velocity" => show.point_velocity = true,
                "frame-twists" => show.frame_twists = true,
                "finite-differences" => show.finite_differences = true,
                "workspace" => show.workspace = true,
                other => {
                    return Err(RenderError::UnknownOverlay { name: other.to_owned(), known: Self::NAMES.join(", ") });
                }
            }
        }
        Ok(show)
    }
}
