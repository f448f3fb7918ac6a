//! The workspace cloud as draw data: tool positions of sampled joint values
//! ([`Chain::workspace_cloud`]) coloured by their measure on the maps' viridis scale, so the view
//! shows where in space the arm is dexterous (yellow) and where it is nearly singular (purple).

use nalgebra::Point3;

use super::colormap::ColourScale;
use super::teaching::srgb;
use crate::kinematics::workspace::CloudSpec;
use crate::kinematics::{Chain, KinematicsError};

/// Samples the overlay draws unless told otherwise (one instanced cube each).
pub const DEFAULT_SAMPLES: usize = 3000;

/// One dot of the cloud: where, and its linear RGBA colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dot {
    /// The tool origin in the base frame.
    pub position: Point3<f64>,
    /// Linear RGBA.
    pub colour: [f32; 4],
}

/// The overlay's cloud: [`DEFAULT_SAMPLES`] samples (seed 1), coloured by the manipulability of
/// `rows` (the app, `jaclab render --show workspace` and a scene without dots all draw this).
pub fn overlay_dots(chain: &Chain, rows: crate::kinematics::RowSet) -> Result<Vec<Dot>, KinematicsError> {
    cloud_dots(chain, &CloudSpec { samples: DEFAULT_SAMPLES, rows, ..Default::default() })
}

/// The dots of `spec`'s cloud.
pub fn cloud_dots(chain: &Chain, spec: &CloudSpec) -> Result<Vec<Dot>, KinematicsError> {
    let cloud = chain.workspace_cloud(spec)?;
    let values: Vec<f64> = cloud.iter().map(|p| p.value).collect();
    let scale = ColourScale::spanning(spec.measure, &values);
    Ok(cloud
        .iter()
        .map(|p| {
            let [r, g, b] = scale.colour(p.value);
            Dot { position: Point3::from(p.position), colour: srgb(r, g, b, 1.0) }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dots_sit_at_the_tool_and_the_most_dexterous_is_yellow() {
        let Ok(arm) = crate::robots::builtin::planar2r(1.0, 1.0) else { panic!() };
        let spec = CloudSpec { samples: 200, rows: crate::kinematics::RowSet::Linear, ..Default::default() };
        let Ok(dots) = cloud_dots(&arm, &spec) else { panic!() };
        let Ok(cloud) = arm.workspace_cloud(&spec) else { panic!() };
        assert_eq!(dots.len(), 200);
        for (d, p) in dots.iter().zip(&cloud) {
            assert_eq!(d.position.coords, p.position);
        }
        let best = cloud.iter().enumerate().max_by(|a, b| a.1.value.total_cmp(&b.1.value)).map(|(i, _)| i);
        assert_eq!(best.map(|i| dots[i].colour), Some(srgb(0xfd, 0xe7, 0x25, 1.0)));
    }
}
