//! The `jaclab` command line: `robots`, `jacobian`, `analyze`.
//!
//! Every subcommand builds its whole output before printing, so bad input prints one line on
//! stderr, nothing on stdout, and exits with status 1.

mod parse;

use std::io::Write;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::kinematics::jacobian::GeometricReference;
use crate::kinematics::{
    AnalysisOptions, DEFAULT_GEOMETRY_TOLERANCE, DEFAULT_RANK_TOLERANCE, DEFAULT_REPRESENTATION_TOLERANCE,
    JacobianKind, KinematicsError, ReferenceFrame, RowSet,
};
use crate::robots::{self, RobotError};

pub use parse::{parse_number, parse_params, parse_vector};

/// Errors of the command line (each printed as one line).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Choosing or loading the robot failed.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// The kinematics refused the input.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A number list could not be parsed.
    #[error("{what}: cannot read '{text}' as a number (use decimals such as -0.5, or pi/2, 2*pi/3, 90deg)")]
    BadNumber {
        /// Which option.
        what: &'static str,
        /// The token.
        text: String,
    },
    /// A vector option has the wrong number of entries.
    #[error("{what}: expected {expected} comma-separated numbers, got {got}")]
    WrongLength {
        /// Which option.
        what: &'static str,
        /// Expected count.
        expected: usize,
        /// Given count.
        got: usize,
    },
    /// A `--param` entry is not `name=value`.
    #[error("--param: expected name=value[,name=value...], got '{text}'")]
    BadParam {
        /// The entry.
        text: String,
    },
    /// Drawing failed.
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    /// The native window could not be opened.
    #[error("cannot open the app window: {reason}")]
    Gui {
        /// eframe's reason.
        reason: String,
    },
    /// `--show twist` without `--qdot`.
    #[error("--show twist needs joint rates: add --qdot D1,D2,...")]
    MissingQdot,
    /// An output file could not be written.
    #[error("cannot write '{path}': {source}")]
    WriteFile {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Writing the output failed.
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
}

#[derive(Parser, Debug)]
#[command(
    name = "jaclab",
    version,
    about = "Jacobian Lab: manipulator Jacobians, singularities and resolved-rate motion",
    long_about = "Jacobian Lab: manipulator Jacobians, singularities and resolved-rate motion.\n\
                  Rows are [v; w] (linear first); radians and metres."
)]
struct Cli {
    /// Without a subcommand, opens the interactive app (as `jaclab gui`).
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// List the built-in robots and their parameters.
    Robots {
        /// Output format.
        #[arg(long, value_enum, default_value_t = ListFormat::Table)]
        format: ListFormat,
    },
    /// Print a Jacobian at a configuration.
    Jacobian(JacobianArgs),
    /// Singularity analysis of the geometric Jacobian at a configuration.
    Analyze(AnalyzeArgs),
    /// Render the robot to a PNG (headless GPU).
    Render(RenderArgs),
    /// Open the interactive app in a native window.
    Gui,
}

#[derive(Args, Debug)]
struct RenderArgs {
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
    /// Overlays: arm, axes, frames, link-frames, screws, ellipsoids, force-ellipsoid, twist.
    #[arg(long, default_value = "arm,axes")]
    show: String,
    /// Joint rates for the twist arrows, comma separated.
    #[arg(long, allow_hyphen_values = true)]
    qdot: Option<String>,
    /// Glow the joint axis and screw of this Jacobian column (0-based).
    #[arg(long)]
    highlight_column: Option<usize>,
    /// Multisampling: 1 (exact pixels, for snapshots) or 4.
    #[arg(long, default_value_t = 4)]
    msaa: u32,
}

#[derive(Args, Debug)]
struct RobotArgs {
    /// A built-in robot (see `jaclab robots`), a .urdf file, a folder or .zip holding URDFs and
    /// meshes, or a robot definition .json (DH table or screw list).
    #[arg(long)]
    robot: String,
    /// Built-in parameter overrides, name=value[,name=value...] (repeatable).
    #[arg(long, allow_hyphen_values = true)]
    param: Vec<String>,
    /// Folder or .zip: the URDF inside it, e.g. urdf/ur5_robot.urdf (default: the one nearest
    /// the top, then by name).
    #[arg(long)]
    urdf: Option<String>,
    /// URDF: the base link of the chain (default: the root link).
    #[arg(long)]
    base: Option<String>,
    /// URDF: the tip link (default: the end of the longest movable chain).
    #[arg(long)]
    tip: Option<String>,
    /// Joint values, comma separated (radians / metres; pi/2, 30deg also accepted).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
}

#[derive(Args, Debug)]
struct JacobianArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Which Jacobian.
    #[arg(long, value_enum)]
    kind: KindArg,
    /// Axes of the rows (geometric kind).
    #[arg(long, value_enum, default_value_t = FrameArg::Base)]
    frame: FrameArg,
    /// A point attached to the tool, in tool coordinates: x,y,z (geometric and analytical).
    #[arg(long, allow_hyphen_values = true)]
    point: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = MatrixFormat::Table)]
    format: MatrixFormat,
    /// Analytical kinds: refuse where |det B(α)| is at most this.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_REPRESENTATION_TOLERANCE)]
    tol: f64,
}

#[derive(Args, Debug)]
struct AnalyzeArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// Rows of the geometric Jacobian to analyse.
    #[arg(long, value_enum, default_value_t = RowsArg::All)]
    rows: RowsArg,
    /// Rank tolerance: singular values at most this count as zero.
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_RANK_TOLERANCE)]
    tol: f64,
    /// Tolerance of the geometric pattern tests (axis parallelism, distances in metres).
    #[arg(long, allow_hyphen_values = true, default_value_t = DEFAULT_GEOMETRY_TOLERANCE)]
    geometry_tol: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ListFormat::Table)]
    format: ListFormat,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum KindArg {
    Spatial,
    Body,
    Geometric,
    AnalyticalZyz,
    AnalyticalRpy,
}

impl From<KindArg> for JacobianKind {
    fn from(k: KindArg) -> Self {
        match k {
            KindArg::Spatial => JacobianKind::Spatial,
            KindArg::Body => JacobianKind::Body,
            KindArg::Geometric => JacobianKind::Geometric,
            KindArg::AnalyticalZyz => JacobianKind::AnalyticalZyz,
            KindArg::AnalyticalRpy => JacobianKind::AnalyticalRpy,
        }
    }
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum FrameArg {
    Base,
    Tool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum RowsArg {
    All,
    Linear,
    Angular,
}

/// Output formats of `jacobian`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatrixFormat {
    /// Aligned, labelled text for people.
    Table,
    /// One JSON object.
    Json,
    /// Comma-separated values with a header row.
    Csv,
    /// A LaTeX `bmatrix`.
    Latex,
}

/// Output formats of `robots` and `analyze`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ListFormat {
    /// Aligned text for people.
    Table,
    /// One JSON object.
    Json,
}

/// A loaded robot with its validated configuration.
struct Loaded {
    robot: robots::Robot,
    q: Vec<f64>,
}

/// What a subcommand prints: its output on stdout, and warnings (what was tolerated or
/// chosen while loading the robot) on stderr.
struct Printed {
    text: String,
    warnings: Vec<String>,
}

/// How a subcommand loads its robot: [`robots::load_kinematics`] (numbers only) or
/// [`robots::load_robot`] (with the visuals, to draw it).
type Loader = fn(&str, &robots::LoadOptions<'_>) -> Result<robots::Robot, RobotError>;

/// Loads the robot of `args` with `loader` and checks the joint values.
fn load(args: &RobotArgs, loader: Loader) -> Result<Loaded, CliError> {
    let params = parse_params(&args.param)?;
    let options = robots::LoadOptions {
        params: &params,
        urdf: args.urdf.as_deref(),
        base: args.base.as_deref(),
        tip: args.tip.as_deref(),
    };
    let robot = loader(&args.robot, &options)?;
    let q = parse_vector("--q", &args.q, None)?;
    robot.chain.check_q(&q)?;
    Ok(Loaded { robot, q })
}

fn run_jacobian(args: &JacobianArgs) -> Result<Printed, CliError> {
    let Loaded { robot, q } = load(&args.robot, robots::load_kinematics)?;
    let chain = &robot.chain;
    let kind = JacobianKind::from(args.kind);
    let point = match &args.point {
        Some(text) => {
            let p = parse_vector("--point", text, Some(3))?;
            nalgebra::Vector3::new(p[0], p[1], p[2])
        }
        None => nalgebra::Vector3::zeros(),
    };
    let frame = match args.frame {
        FrameArg::Base => ReferenceFrame::Base,
        FrameArg::Tool => ReferenceFrame::Tool,
    };
    let reference = GeometricReference { frame, point_in_tool: point };
    let jacobian = chain.jacobian(kind, &q, &reference, args.tol)?;
    let base_from_tool = chain.base_from_tool(&q)?;
    let report = crate::report::JacobianReport { chain, q: &q, kind, reference, jacobian: &jacobian, base_from_tool };
    let text = match args.format {
        MatrixFormat::Table => report.table(),
        MatrixFormat::Json => report.json(),
        MatrixFormat::Csv => report.csv(),
        MatrixFormat::Latex => report.latex(),
    };
    Ok(Printed { text, warnings: robot.notes })
}

fn run_analyze(args: &AnalyzeArgs) -> Result<Printed, CliError> {
    let Loaded { robot, q } = load(&args.robot, robots::load_kinematics)?;
    let chain = &robot.chain;
    let rows = match args.rows {
        RowsArg::All => RowSet::All,
        RowsArg::Linear => RowSet::Linear,
        RowsArg::Angular => RowSet::Angular,
    };
    let options = AnalysisOptions { rows, rank_tolerance: args.tol, geometry_tolerance: args.geometry_tol };
    let analysis = chain.analyze(&q, &options)?;
    let report = crate::report::AnalysisReport { chain, q: &q, analysis: &analysis };
    let text = match args.format {
        ListFormat::Table => report.table(),
        ListFormat::Json => report.json(),
    };
    Ok(Printed { text, warnings: robot.notes })
}

fn run_gui() -> Result<Printed, CliError> {
    #[cfg(not(target_arch = "wasm32"))]
    crate::app::run_native().map_err(|e| CliError::Gui { reason: e.to_string() })?;
    #[cfg(target_arch = "wasm32")]
    return Err(CliError::Gui { reason: "the web build runs from web/index.html".to_owned() });
    #[cfg(not(target_arch = "wasm32"))]
    Ok(Printed { text: String::new(), warnings: Vec::new() })
}

fn run_render(args: &RenderArgs) -> Result<Printed, CliError> {
    use crate::render::{HeadlessRenderer, ImageRequest, scene::SceneOptions, scene::Show};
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
    if show.twist && qdot.is_none() {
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
    let options =
        SceneOptions { show, qdot, highlight_joints, highlight_column: args.highlight_column, ..Default::default() };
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

fn run(cli: &Cli) -> Result<Printed, CliError> {
    let Some(command) = &cli.command else {
        return run_gui();
    };
    match command {
        Command::Gui => run_gui(),
        Command::Robots { format } => Ok(Printed {
            text: match format {
                ListFormat::Table => crate::report::robots_table(),
                ListFormat::Json => crate::report::robots_json(),
            },
            warnings: Vec::new(),
        }),
        Command::Jacobian(args) => run_jacobian(args),
        Command::Analyze(args) => run_analyze(args),
        Command::Render(args) => run_render(args),
    }
}

/// Runs the command line with the process arguments; the binary's whole `main`.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with status 0; usage errors to stderr with 2.
            let _ = e.print();
            return if e.use_stderr() { ExitCode::from(2) } else { ExitCode::SUCCESS };
        }
    };
    match run(&cli) {
        Ok(Printed { text, warnings }) => {
            for warning in warnings {
                eprintln!("warning: {warning}");
            }
            let mut out = std::io::stdout().lock();
            match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: {}", CliError::Output(e));
                    ExitCode::FAILURE
                }
            }
        }
        Err(e) => {
            // One line, even when a parser's message spans several.
            let message = e.to_string().split_whitespace().collect::<Vec<_>>().join(" ");
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
