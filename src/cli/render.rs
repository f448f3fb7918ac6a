//! `jaclab render`: the robot (and any overlay, or a construction step) to a PNG, headless.

use clap::Args;

use super::{CliError, FrameArg, KindArg, Loaded, Printed, RobotArgs, load, parse_vector, point_arg};
use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::{AnalysisOptions, JacobianKind};
use crate::robots;

#[derive(Args, Debug)]
pub(super) struct RenderArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// The PNG file to write.
    #[arg(long)]
    out: std::path::PathBuf,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1024)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 768)]
    height: u32,
    /// Camera yaw,pitch,distance (radians, metres; default: frame the robot).
    #[arg(long, allow_hyphen_values = true)]
    camera: Option<String>,
    /// Overlays: arm, axes, frames, link-frames, screws, ellipsoids, force-ellipsoid, twist,
    /// point-velocity, frame-twists, workspace.
    #[arg(long, default_value = "arm,axes")]
    show: String,
    /// Joint rates for the twist, point-velocity and frame-twists arrows, comma separated.
    #[arg(long, allow_hyphen_values = true)]
    qdot: Option<String>,
    /// Glow the joint axis and screw of this Jacobian column (0-based).
    #[arg(long)]
    highlight_column: Option<usize>,
    /// Construction mode: draw step I (from 1) of building the Jacobian of --kind, as the
    /// app's construction mode does.
    #[arg(long)]
    build_step: Option<usize>,
    /// The Jacobian built by --build-step.
    #[arg(long, value_enum, default_value_t = KindArg::Spatial)]
    kind: KindArg,
    /// Axes of the geometric Jacobian built (--build-step).
    #[arg(long, value_enum, default_value_t = FrameArg::Base)]
    frame: FrameArg,
    /// A point attached to the tool, tool coordinates x,y,z: the reference point of a
    /// geometric construction and the point of the point-velocity overlay.
    #[arg(long, allow_hyphen_values = true)]
    point: Option<String>,
    /// Multisampling: 1 (exact pixels, for snapshots) or 4.
    #[arg(long, default_value_t = 4)]
    msaa: u32,
}

pub(super) fn run_render(args: &RenderArgs) -> Result<Printed, CliError> {
    use crate::render::{HeadlessRenderer, ImageRequest, scene::SceneOptions, show::Show};
    let Loaded { robot, q } = load(&args.robot, robots::load_robot)?;
    let camera = match &args.camera {
        Some(text) => {
            let c = parse_vector("--camera", text, Some(3))?;
            if c[2] <= 0.0 {
                return Err(CliError::BadNumber { what: "--camera distance", text: text.clone() });
            }
            Some((c[0], c[1], c[2]))
        }
        None => None,
    };
    let qdot = match &args.qdot {
        Some(text) => Some(parse_vector("--qdot", text, Some(robot.chain.dof_count()))?),
        None => None,
    };
    let show = Show::parse(&args.show)?;
    if (show.twist || show.point_velocity || show.frame_twists) && qdot.is_none() {
        return Err(CliError::MissingQdot);
    }
    // Joints of detected singularity patterns glow.
    let analysis = robot.chain.analyze(&q, &AnalysisOptions::default())?;
    let highlight_joints = analysis.patterns.iter().flat_map(|p| p.joints.iter().copied()).collect();
    if let Some(column) = args.highlight_column
        && column >= robot.chain.dof_count()
    {
        return Err(CliError::WrongLength {
            what: "--highlight-column",
            expected: robot.chain.dof_count(),
            got: column,
        });
    }
    let point_in_tool = point_arg(args.point.as_deref())?;
    let kind = JacobianKind::from(args.kind);
    let construction = match args.build_step {
        None => None,
        Some(step) => {
            let reference = match kind {
                JacobianKind::Spatial | JacobianKind::Body => GeometricReference::default(),
                _ => GeometricReference { frame: args.frame.into(), point_in_tool },
            };
            let steps = robot.chain.joints().len() + usize::from(kind.euler_convention().is_some());
            if step == 0 || step > steps {
                return Err(CliError::BuildStep { step, steps, kind: kind.name() });
            }
            Some((kind, reference, step))
        }
    };
    let options = SceneOptions {
        show,
        qdot,
        highlight_joints,
        highlight_column: args.highlight_column,
        construction,
        point_in_tool,
        cloud: cloud(&args.robot.source.robot, &robot.chain, show)?,
        ..Default::default()
    };
    let request = ImageRequest { width: args.width, height: args.height, camera, sample_count: args.msaa };
    let mut renderer = HeadlessRenderer::new()?;
    let image = renderer.render(&robot, &q, &options, &request)?;
    let png = image.png()?;
    std::fs::write(&args.out, png).map_err(|source| CliError::WriteFile { path: args.out.clone(), source })?;
    let mut warnings = robot.notes;
    warnings
        .extend(image.missing_meshes.iter().map(|m| format!("mesh not found or unreadable, drawn as primitives: {m}")));
    Ok(Printed { text: String::new(), warnings })
}

/// The workspace overlay's dots over the robot's task rows (a built-in planar arm's linear
/// rows, all six otherwise), as the app draws them.
fn cloud(
    name: &str,
    chain: &crate::kinematics::Chain,
    show: crate::render::show::Show,
) -> Result<Option<std::sync::Arc<Vec<crate::render::cloud::Dot>>>, CliError> {
    if !show.workspace {
        return Ok(None);
    }
    let rows = robots::builtin::find(name).map_or(crate::kinematics::RowSet::All, |r| r.task_rows);
    Ok(Some(std::sync::Arc::new(crate::render::cloud::overlay_dots(chain, rows)?)))
}
